"""The registry of report sections, for the two documents: the report and its supplement.

A section is a :class:`Section`: a key, a title, the document it belongs to (``main`` or
``supplement``), a position (``order``), a Jinja2 partial under ``report/``, a function from the
configuration to the files it needs (``inputs``), and a function that turns those files into
template variables (``build``). Sections are discovered automatically: every module in
:mod:`sim.reporting.sections` that defines ``SECTION`` (or ``SECTIONS``) is part of a document,
ordered by ``order``. The Snakemake rule ``report`` declares the union of all sections' inputs,
so adding a section module adds its files to the DAG as well.

``build`` selects and shapes: it reads its declared inputs, registers numbered tables (rows of
result files formatted by columns) and figures, and returns the variables its partial needs.
It computes no statistics and builds no sentences: numbers quoted in the text come from the
quoted-numbers files (:mod:`sim.reporting.quoted`, ``q("key")`` in templates), and every caption,
note and sentence is written in the partial (``report/main/*.html.j2``,
``report/supplement/*.html.j2``).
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

#: The two documents: the report (at most ~20 pages) and its supplement (tables "S1", ...).
DOCUMENTS: tuple[str, ...] = ("main", "supplement")
#: Tables with more rows than this may break across pages (shorter ones move to the next page).
LONG_TABLE_ROWS = 12
#: Number prefix of each document's figures and tables.
PREFIX = {"main": "", "supplement": "S"}


class RegistryError(RuntimeError):
    """The section registry is inconsistent (duplicate key or order, bad declaration)."""


InputsFn = Callable[[Mapping[str, Any]], Mapping[str, str]]
BuildFn = Callable[["BuildContext"], dict[str, Any]]


@dataclass(frozen=True)
class Section:
    """One section of a document.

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
    document: str = "main"

    def __post_init__(self) -> None:
        if self.document not in DOCUMENTS:
            raise RegistryError(f"section {self.key!r}: document must be one of {DOCUMENTS}")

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
    """Numbering of figures and tables of both documents (``Table 3``, ``Table S3``)."""

    figures: dict[str, list[Figure]] = field(default_factory=lambda: {d: [] for d in DOCUMENTS})
    tables: dict[str, list[Table]] = field(default_factory=lambda: {d: [] for d in DOCUMENTS})
    labels: dict[str, tuple[str, Figure | Table]] = field(default_factory=dict)
    meta: dict[str, Any] = field(default_factory=dict)

    def add(self, item: Figure | Table, document: str = "main") -> None:
        """Register a figure or table of ``document`` under its label; give it the next number."""
        if item.label in self.labels:
            raise RegistryError(f"duplicate figure/table label {item.label!r}")
        target = (self.figures if isinstance(item, Figure) else self.tables)[document]
        target.append(item)
        item.number = f"{PREFIX[document]}{len(target)}"
        self.labels[item.label] = (document, item)

    def ref(self, label: str, *, cap: bool = False) -> str:
        """``"our Figure 2"`` / ``"our Table S4"`` (``cap``: ``"Our ..."``, to open a sentence)
        for a registered label; raises for an unknown one. Our numbers collide with the paper's
        (its Tables 2-4, Figures 1-3), so every reference says whose it is: ours through this
        function, the paper's through :func:`paper_ref`."""
        try:
            doc, item = self.labels[label]
        except KeyError as exc:
            raise RegistryError(f"reference to unknown figure/table label {label!r}") from exc
        kind = "Figure" if isinstance(item, Figure) else "Table"
        if doc != "main":  # "Table S3": the S says whose it is
            return f"{kind}\u00a0{item.number}"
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
    labels: Any = None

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

    def figure(self, label: str, name: str, alt: str = "") -> Figure:
        """A numbered figure from declared inputs ``<name>.svg`` and ``<name>.png`` (its caption
        is written in the section's partial)."""
        fig = Figure(
            label=label,
            caption="",
            svg=self.path(f"{name}.svg"),
            png=self.path(f"{name}.png"),
            alt=alt or label,
        )
        fig.check(self.text_width_cm, self.min_png_dpi)
        self.numbering.add(fig, self.section.document)
        return fig

    def table(
        self,
        label: str,
        columns: Iterable[Column],
        rows: Iterable[Mapping[str, Any]],
        *,
        css_class: str = "",
        mono_notes: Iterable[str] = (),
        source: str = "",
    ) -> Table:
        """A numbered table; cells are formatted by the columns' formatters (caption and notes
        are written in the section's partial). ``css_class``: ``"small"`` for a wide table,
        ``"tiny"`` for the widest; ``mono_notes``: monospace lines under the notes (e.g. full
        hashes); ``source``: the result file(s) the rows come from (printed under the table)."""
        rows = list(rows)
        if len(rows) > LONG_TABLE_ROWS and "long" not in css_class.split():
            css_class = f"{css_class} long".strip()  # may break across pages
        tab = Table(
            label=label,
            caption="",
            columns=list(columns),
            rows=rows,
            css_class=css_class,
            mono_notes=tuple(mono_notes),
            source=source,
        )
        self.numbering.add(tab, self.section.document)
        return tab

    def ref(self, label: str, *, cap: bool = False) -> str:
        """``"our Table 2"`` for a figure or table created earlier."""
        return self.numbering.ref(label, cap=cap)

    def set_meta(self, key: str, value: Any) -> None:
        """Document-level metadata shown in the title block (e.g. ``git``, ``generated_utc``)."""
        self.numbering.meta[key] = value


def discover_sections(package: str = "sim.reporting.sections") -> list[Section]:
    """All sections defined in the modules of ``package``, sorted by document and ``order``."""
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
    dupes = sorted({k for k in keys if keys.count(k) > 1})
    if dupes:
        raise RegistryError(f"duplicate section key(s): {dupes}")
    for doc in DOCUMENTS:
        orders = [s.order for s in found if s.document == doc]
        dupes = sorted({o for o in orders if orders.count(o) > 1})
        if dupes:
            raise RegistryError(f"duplicate section order(s) in the {doc} document: {dupes}")
    return sorted(found, key=lambda s: (DOCUMENTS.index(s.document), s.order))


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
