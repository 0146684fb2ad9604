"""The registry of report sections.

A section is a :class:`Section`: a key, a title, a position (``order``), a Jinja2 partial under
``report/``, a function from the configuration to the files it needs (``inputs``), and a function
that turns those files into template variables (``build``). Sections are discovered automatically:
every module in :mod:`sim.reporting.sections` that defines ``SECTION`` (or ``SECTIONS``) is part
of the report, ordered by ``order``. The Snakemake rule ``report`` declares the union of all
sections' inputs, so adding a section module adds its files to the DAG as well.

Reserved positions (:data:`RESERVED_ORDERS`, enforced), so that sections added later land in
the right place: 10 ``data`` (real flights), 20 ``methods``, 30 ``exp1_validation`` (Experiment 1,
validation against the real flights), 40 ``paper_equations`` (the paper's equations against the
paper's numbers), 50 ``exp2_optimal_speed``, 60 ``exp3_environment``, 80 ``discussion``,
90 ``provenance``, 99 ``references``.
"""

from __future__ import annotations

import importlib
import pkgutil
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from sim.reporting.figures import Figure
from sim.reporting.formatting import Column, Table
from sim.reporting.inputs import ReportInputError, read_csv, read_json

#: Positions in the document reserved for sections: order -> key. A section that takes one of
#: these positions must use its key (so that, e.g., Experiment 1 cannot land where Experiment 2
#: belongs); other orders are free for additional sections.
RESERVED_ORDERS: dict[int, str] = {
    10: "data",
    20: "methods",
    30: "exp1_validation",
    40: "paper_equations",
    50: "exp2_optimal_speed",
    60: "exp3_environment",
    80: "discussion",
    90: "provenance",
    99: "references",
}


class RegistryError(RuntimeError):
    """The section registry is inconsistent (duplicate key or order, bad declaration)."""


InputsFn = Callable[[Mapping[str, Any]], Mapping[str, str]]
BuildFn = Callable[["BuildContext"], dict[str, Any]]


@dataclass(frozen=True)
class Section:
    """One section of the report.

    ``inputs(config)`` returns ``{name: path}`` with paths relative to the project root; only these
    files may be read by ``build`` (through the :class:`BuildContext` readers), and the ``report``
    rule declares exactly these files as its inputs.
    """

    key: str
    title: str
    order: int
    template: str
    build: BuildFn
    inputs: InputsFn = field(default=lambda config: {})
    numbered: bool = True

    def input_paths(self, config: Mapping[str, Any]) -> dict[str, str]:
        """The declared inputs, checked to be a mapping of names to path strings."""
        paths = dict(self.inputs(config))
        for name, path in paths.items():
            if not isinstance(name, str) or not isinstance(path, str | Path):
                raise RegistryError(
                    f"section {self.key!r}: bad input declaration {name!r}: {path!r}"
                )
        return {name: str(path) for name, path in paths.items()}


#: Kinds of numbered items the paper has (its Tables 1-4, Figures 1-3, Eqs. 1-9).
PAPER_ITEM_KINDS = ("Table", "Tables", "Figure", "Figures", "Eq.", "Eqs.")


def paper_ref(kind: str, number: int | str, *, cap: bool = False) -> str:
    """``"the paper's Table 2"`` (``cap``: ``"The paper's ..."``): a table, figure or equation of
    Choi (2026), worded so that it cannot be mistaken for one of ours (:meth:`Numbering.ref`)."""
    if kind not in PAPER_ITEM_KINDS:
        raise RegistryError(f"paper_ref: kind must be one of {PAPER_ITEM_KINDS}, got {kind!r}")
    return f"{'The' if cap else 'the'} paper's {kind}\u00a0{number}"


def figure_inputs(name: str, stem: str) -> dict[str, str]:
    """Inputs of a figure saved as ``<stem>.svg`` and ``<stem>.png`` (names ``<name>.svg|png``)."""
    return {f"{name}.svg": f"{stem}.svg", f"{name}.png": f"{stem}.png"}


@dataclass
class Numbering:
    """Document-wide numbering of figures and tables, and the abstract's sentences."""

    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    labels: dict[str, Figure | Table] = field(default_factory=dict)
    summary: list[tuple[str, str]] = field(default_factory=list)
    meta: dict[str, Any] = field(default_factory=dict)

    def add(self, item: Figure | Table) -> None:
        """Register a figure or table under its label and give it the next number."""
        if item.label in self.labels:
            raise RegistryError(f"duplicate figure/table label {item.label!r}")
        target = self.figures if isinstance(item, Figure) else self.tables
        target.append(item)
        item.number = len(target)
        self.labels[item.label] = item

    def ref(self, label: str, *, cap: bool = False) -> str:
        """``"our Figure 2"`` / ``"our Table 1"`` (``cap``: ``"Our ..."``, to open a sentence)
        for a registered label; raises for an unknown one. Our numbers collide with the paper's
        (its Tables 2-4, Figures 1-3), so every reference says whose it is: ours through this
        function, the paper's through :func:`paper_ref`."""
        try:
            item = self.labels[label]
        except KeyError as exc:
            raise RegistryError(f"reference to unknown figure/table label {label!r}") from exc
        kind = "Figure" if isinstance(item, Figure) else "Table"
        return f"{'Our' if cap else 'our'} {kind}\u00a0{item.number}"

    def ref_cap(self, label: str) -> str:
        """:meth:`ref` capitalised (``"Our Table 9"``), for the start of a sentence."""
        return self.ref(label, cap=True)


@dataclass
class BuildContext:
    """What a section's ``build`` function gets: the configuration, its declared input files and
    checked readers for them, and constructors for numbered figures and tables."""

    section: Section
    config: Mapping[str, Any]
    root: Path
    paths: dict[str, Path]
    numbering: Numbering
    text_width_cm: float
    min_png_dpi: float

    def path(self, name: str) -> Path:
        """The path of declared input ``name``; raises if the section did not declare it."""
        try:
            return self.paths[name]
        except KeyError as exc:
            raise RegistryError(
                f"section {self.section.key!r} reads undeclared input {name!r}; "
                f"declared: {sorted(self.paths)}"
            ) from exc

    def csv(
        self, name: str, required_columns: Iterable[str] = (), min_rows: int = 1
    ) -> pd.DataFrame:
        """Read declared CSV input ``name`` (checked: non-empty, parseable, columns present)."""
        return read_csv(self.path(name), required_columns, min_rows=min_rows)

    def json(self, name: str, required_keys: Iterable[str] = ()) -> Any:
        """Read declared JSON input ``name`` (checked: non-empty, parseable, keys present)."""
        return read_json(self.path(name), required_keys)

    def figure(self, label: str, name: str, caption: str, alt: str = "") -> Figure:
        """A numbered figure from declared inputs ``<name>.svg`` and ``<name>.png``."""
        fig = Figure(
            label=label,
            caption=caption,
            svg=self.path(f"{name}.svg"),
            png=self.path(f"{name}.png"),
            alt=alt or caption.split(".")[0],
        )
        fig.check(self.text_width_cm, self.min_png_dpi)
        self.numbering.add(fig)
        return fig

    def table(
        self,
        label: str,
        caption: str,
        columns: Iterable[Column],
        rows: Iterable[Mapping[str, Any]],
        notes: str = "",
        *,
        css_class: str = "",
        mono_notes: Iterable[str] = (),
    ) -> Table:
        """A numbered table; cells are formatted by the columns' formatters. ``css_class``:
        ``"small"`` for a wide table (smaller type); ``mono_notes``: monospace lines under the
        notes (e.g. full hashes shown truncated in the cells)."""
        tab = Table(
            label=label,
            caption=caption,
            columns=list(columns),
            rows=list(rows),
            notes=notes,
            css_class=css_class,
            mono_notes=tuple(mono_notes),
        )
        self.numbering.add(tab)
        return tab

    def ref(self, label: str, *, cap: bool = False) -> str:
        """``"our Table 2"`` for a figure or table created earlier (for captions and sentences)."""
        return self.numbering.ref(label, cap=cap)

    def paper_ref(self, kind: str, number: int | str, *, cap: bool = False) -> str:
        """``"the paper's Table 2"`` (:func:`paper_ref`)."""
        return paper_ref(kind, number, cap=cap)

    def set_meta(self, key: str, value: Any) -> None:
        """Document-level metadata shown in the title block (e.g. ``git``, ``generated_utc``)."""
        self.numbering.meta[key] = value

    def summarise(self, sentence: str) -> None:
        """Add a sentence (generated from numbers) to the abstract."""
        self.numbering.summary.append((self.section.key, sentence))


def discover_sections(package: str = "sim.reporting.sections") -> list[Section]:
    """All sections defined in the modules of ``package``, sorted by ``order``."""
    pkg = importlib.import_module(package)
    found: list[Section] = []
    for info in sorted(pkgutil.iter_modules(pkg.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{package}.{info.name}")
        declared = list(getattr(module, "SECTIONS", ()))
        if hasattr(module, "SECTION"):
            declared.append(module.SECTION)
        for s in declared:
            if not isinstance(s, Section):
                raise RegistryError(f"{module.__name__}: SECTION(S) must hold Section objects")
        found.extend(declared)
    keys = [s.key for s in found]
    orders = [s.order for s in found]
    for what, values in (("key", keys), ("order", orders)):
        dupes = sorted({v for v in values if values.count(v) > 1})
        if dupes:
            raise RegistryError(f"duplicate section {what}(s): {dupes}")
    for s in found:
        reserved = RESERVED_ORDERS.get(s.order)
        if reserved is not None and reserved != s.key:
            raise RegistryError(
                f"section {s.key!r} takes order {s.order}, which is reserved for {reserved!r}"
            )
    return sorted(found, key=lambda s: s.order)


def report_inputs(
    config: Mapping[str, Any], sections: Iterable[Section] | None = None
) -> dict[str, str]:
    """The union of all sections' declared inputs as ``{"<section>__<name>": path}`` (the keyword
    inputs of the Snakemake rule ``report``)."""
    out: dict[str, str] = {}
    for s in discover_sections() if sections is None else sections:
        for name, path in s.input_paths(config).items():
            key = f"{s.key}__{name}".replace(".", "_").replace("-", "_")
            out[key] = path
    return out


def resolve_inputs(section: Section, config: Mapping[str, Any], root: Path) -> dict[str, Path]:
    """Absolute paths of a section's inputs; raises naming every missing file at once."""
    paths = {n: (root / p) for n, p in section.input_paths(config).items()}
    missing = [str(p) for p in paths.values() if not p.is_file()]
    if missing:
        raise ReportInputError(
            f"section {section.key!r} ({section.title}) is missing input file(s): "
            + ", ".join(missing)
        )
    return paths
