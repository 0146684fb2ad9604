"""The report's names of the pipeline's keys, from one file: ``report/labels.yaml``.

Every vocabulary (platforms, parameter sets, models, scenarios, physics variants, validation
modes, baselines, peers, evidence classes, footnote marks) lives there once; templates call
``label("platform", "iris")`` and context builders ``ctx.labels.name("platform", "iris")``.
An unknown kind or key raises naming the file, so a new key cannot silently print raw.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from markupsafe import Markup, escape

from sim.reporting.inputs import ReportInputError, check_file

__all__ = ["Labels"]


class Labels:
    """Names, short names, definitions and footnote marks of ``labels.yaml``."""

    def __init__(self, path: str | Path) -> None:
        from sim.yamlio import YamlFileError, read_yaml

        self.path = check_file(path, "labels file")
        try:
            data = read_yaml(self.path, "labels file")
        except YamlFileError as exc:
            raise ReportInputError(str(exc)) from exc
        if not isinstance(data, Mapping):
            raise ReportInputError(f"{self.path}: expected a mapping of kinds")
        self.data: dict[str, dict[str, Any]] = {str(k): dict(v) for k, v in data.items()}

    def entry(self, kind: str, key: Any) -> Mapping[str, Any]:
        """The entry of ``key`` in ``kind``; raises naming the file."""
        try:
            group = self.data[kind]
        except KeyError:
            raise ReportInputError(f"{self.path}: no label kind {kind!r}") from None
        k = str(key)
        if k not in group:
            raise ReportInputError(f"{self.path}: {kind} {k!r} has no label (add it there)")
        e = group[k]
        return e if isinstance(e, Mapping) else {"name": str(e)}

    def name(self, kind: str, key: Any) -> str:
        """The name of ``key`` (``label("platform", "iris") == "Iris"``)."""
        return str(self.entry(kind, key)["name"])

    def short(self, kind: str, key: Any) -> str:
        """The short name (table cells), else the name."""
        e = self.entry(kind, key)
        return str(e.get("short", e["name"]))

    def definition(self, kind: str, key: Any) -> str:
        """The definition (glossary), empty when none."""
        return str(self.entry(kind, key).get("definition", ""))

    def mark(self, cause: str) -> str:
        """The footnote mark of a cause (one mark per cause)."""
        return str(self.entry("footnote", cause)["mark"])

    def keys(self, kind: str) -> list[str]:
        """The keys of a kind, in file order."""
        if kind not in self.data:
            raise ReportInputError(f"{self.path}: no label kind {kind!r}")
        return list(self.data[kind])

    def __call__(self, kind: str, key: Any, form: str = "name") -> Markup:
        """``label(kind, key[, "short"|"definition"])`` in templates, marked as a label
        (``<span class="lbl">``): its words and digits are names, not results."""
        if form == "short":
            text = self.short(kind, key)
        elif form == "definition":
            text = self.definition(kind, key)
        else:
            text = self.name(kind, key)
        return Markup(f'<span class="lbl">{escape(text)}</span>')
