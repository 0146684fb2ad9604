"""Render the report and its supplement: sections -> HTML (screen, SVG figures) and PDF
(weasyprint, PNG figures).

The HTML is self-contained (CSS inline, figures as data URIs) so that it can be published as a CI
artefact on its own. Both outputs are written atomically (temporary file + ``os.replace``).
"""

from __future__ import annotations

import logging
import os
import re
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jinja2
import yaml
from markupsafe import Markup, escape

from sim.reporting.formatting import FILTERS
from sim.reporting.inputs import ReportInputError
from sim.reporting.labels import Labels
from sim.reporting.quoted import QuotedStore
from sim.reporting.registry import (
    DOCUMENTS,
    BuildContext,
    Numbering,
    RegistryError,
    Section,
    discover_sections,
    paper_ref,
    resolve_inputs,
)

A4_WIDTH_MM = 210.0  # ISO 216 A4 paper width
MM_PER_CM = 10.0
MEDIA = ("screen", "print")
FILE_MODE = 0o666  # before the umask, as open() would create the file


@dataclass
class RenderedReport:
    """What :func:`render_report` produced (for logging and tests)."""

    html: Path
    pdf: Path | None
    sections: list[str]
    n_figures: int
    n_tables: int
    quoted_used: list[str] = field(default_factory=list)
    supplement_html: Path | None = None
    supplement_pdf: Path | None = None


class Bibliography:
    """Numbered citations in order of first use; entries from ``report/bibliography.yaml``."""

    def __init__(self, entries: Mapping[str, str]) -> None:
        self.entries = dict(entries)
        self.order: list[str] = []

    def cite(self, *keys: str) -> Markup:
        """``[1]`` / ``[1, 3]`` for the given keys, numbering new keys; unknown keys raise."""
        numbers = []
        for key in keys:
            if key not in self.entries:
                raise RegistryError(f"citation of unknown key {key!r} (report/bibliography.yaml)")
            if key not in self.order:
                self.order.append(key)
            numbers.append(self.order.index(key) + 1)
        links = ", ".join(f'<a href="#ref-{k}">{n}</a>' for k, n in zip(keys, numbers, strict=True))
        return Markup(f'<span class="cite">[{links}]</span>')

    def cited(self) -> list[tuple[int, str, str]]:
        """``(number, key, text)`` of every cited entry, in citation order."""
        return [(i + 1, k, self.entries[k]) for i, k in enumerate(self.order)]


def _write_atomic(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, FILE_MODE & ~umask)  # mkstemp creates 0600; outputs are for sharing
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def report_settings(config: Mapping[str, Any]) -> dict[str, Any]:
    """The ``report`` block of the configuration, with the derived printed text width."""
    try:
        rep = dict(config["report"])
        margin_mm = float(rep["margin_mm"])
        min_dpi = float(rep["min_png_dpi"])
        rep["title"], rep["author"]
    except KeyError as exc:
        raise ReportInputError(f"configuration lacks report setting {exc.args[0]!r}") from exc
    text_width_mm = A4_WIDTH_MM - 2.0 * margin_mm
    if text_width_mm <= 0:
        raise ReportInputError(f"report.margin_mm={margin_mm} leaves no text width on A4")
    rep["text_width_cm"] = text_width_mm / MM_PER_CM
    rep["min_png_dpi"] = min_dpi
    return rep


#: The quoted-numbers files the text draws on (``q("key")``), relative to ``paths.results``.
QUOTED_FILES: tuple[str, ...] = (
    "data/quoted.csv",
    "exp1/quoted.csv",
    "exp2/quoted.csv",
    "exp3/quoted.csv",
    "discussion/quoted.csv",
)
LABELS_FILE = "report/labels.yaml"


def quoted_paths(config: Mapping[str, Any]) -> dict[str, str]:
    """The quoted-numbers files as report inputs (``{name: path}``)."""
    res = config["paths"]["results"]
    return {f"quoted_{Path(f).parent.name}": f"{res}/{f}" for f in QUOTED_FILES}


def build_sections(
    config: Mapping[str, Any],
    root: Path,
    sections: Sequence[Section],
    settings: Mapping[str, Any],
    labels: Labels | None = None,
) -> tuple[list[tuple[Section, dict[str, Any]]], Numbering]:
    """Check every section's inputs (all missing files reported at once), then build each, the
    report's sections first and the supplement's after (both numberings are known before any
    text is rendered, so either document can refer to the other's tables)."""
    problems = []
    resolved: dict[str, dict[str, Path]] = {}
    for s in sections:
        try:
            resolved[s.key] = resolve_inputs(s, config, root)
        except ReportInputError as exc:
            problems.append(str(exc))
    if problems:
        raise ReportInputError("; ".join(problems))
    numbering = Numbering()
    built = []
    for s in sections:
        ctx = BuildContext(
            section=s,
            config=config,
            root=root,
            paths=resolved[s.key],
            numbering=numbering,
            text_width_cm=settings["text_width_cm"],
            min_png_dpi=settings["min_png_dpi"],
            labels=labels,
        )
        built.append((s, s.build(ctx)))
    return built, numbering


def _check_numbering_order(html: str, numbering: Numbering, document: str) -> None:
    """Figures and tables are numbered when a section creates them; check that this is also
    the order in which they appear in the document, and that each appears exactly once."""
    for kind, items, pattern in (
        ("figure", numbering.figures[document], r'<figure id="([^"]+)"'),
        ("table", numbering.tables[document], r'<div class="table-wrap[^"]*" id="([^"]+)"'),
    ):
        placed = re.findall(pattern, html)
        expected = [item.label for item in items]
        if placed != expected:
            raise RegistryError(
                f"{document}: {kind}s must appear once each, in the order they were created; "
                f"created {expected}, placed {placed}"
            )


def _environment(templates: Path) -> jinja2.Environment:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(templates)),
        autoescape=jinja2.select_autoescape(["html", "j2"], default_for_string=True),
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
    )
    env.filters.update(FILTERS)
    return env


def literal(text: str) -> Markup:
    """``lit("0.7–2.1")``: a number of the text that is not a result (a literature value, a
    definition), marked as such so that the tests can tell it from a result typed by hand."""
    return Markup(f'<span class="lit">{escape(str(text))}</span>')


@dataclass
class RenderState:
    """What the templates share across both documents: numbering, citations, quoted numbers."""

    numbering: Numbering
    quoted: QuotedStore
    labels: Labels
    bibliography: dict[str, Bibliography]


def render_html(
    config: Mapping[str, Any],
    built: Iterable[tuple[Section, dict[str, Any]]],
    state: RenderState,
    settings: Mapping[str, Any],
    templates: Path,
    medium: str,
    document: str = "main",
) -> str:
    """Render one document for ``medium`` ("screen": SVG figures; "print": PNG figures)."""
    if medium not in MEDIA:
        raise ValueError(f"medium must be one of {MEDIA}, got {medium!r}")
    env = _environment(templates)
    bib = state.bibliography[document]
    bib.order.clear()
    numbering = state.numbering
    common = {
        "config": config,
        "settings": settings,
        "medium": medium,
        "document": document,
        "ref": numbering.ref,
        "Ref": numbering.ref_cap,
        "paper_ref": paper_ref,
        "cite": bib.cite,
        "bibliography": bib,
        "q": state.quoted,
        "qv": state.quoted.value,
        "qt": state.quoted.text,
        "qhas": state.quoted.has,
        "qr": state.quoted.range,
        "label": state.labels,
        "mark": state.labels.mark,
        "lit": literal,
    }
    parts = []
    for s, variables in built:
        if s.document != document:
            continue
        clash = set(variables) & set(common)
        if clash:
            raise RegistryError(f"section {s.key!r} overrides reserved template names {clash}")
        html = env.get_template(s.template).render(**common, **variables, section=s)
        parts.append((s, Markup(html)))
    _check_numbering_order("".join(html for _s, html in parts), numbering, document)
    css = env.get_template("style.css.j2").render(settings=settings, document=document)
    return env.get_template("base.html.j2").render(
        **common, css=Markup(css), sections=parts, meta=numbering.meta
    )


def render_report(
    config: Mapping[str, Any],
    *,
    root: str | Path,
    html_out: str | Path,
    pdf_out: str | Path | None,
    supplement_html_out: str | Path | None = None,
    supplement_pdf_out: str | Path | None = None,
    templates: str | Path | None = None,
    sections: Sequence[Section] | None = None,
) -> RenderedReport:
    """Build every section from its declared inputs and write the report's HTML and PDF (and,
    when given, the supplement's).

    ``root`` is the project root that input paths are relative to. Raises
    :class:`ReportInputError` naming the file when an input is missing or unreadable.
    """
    root = Path(root).resolve()
    templates = Path(templates) if templates else root / "report"
    sections = list(discover_sections() if sections is None else sections)
    settings = report_settings(config)
    labels = Labels(templates / "labels.yaml")
    built, numbering = build_sections(config, root, sections, settings, labels)
    quoted = QuotedStore([root / p for p in quoted_paths(config).values()])
    bib_entries = yaml.safe_load((templates / "bibliography.yaml").read_text(encoding="utf-8"))
    state = RenderState(
        numbering, quoted, labels, {d: Bibliography(bib_entries or {}) for d in DOCUMENTS}
    )
    outputs = [("main", html_out, pdf_out)]
    if supplement_html_out is not None:
        outputs.append(("supplement", supplement_html_out, supplement_pdf_out))
    written: dict[str, Path] = {}
    for document, h_out, p_out in outputs:
        screen = render_html(config, built, state, settings, templates, "screen", document)
        _write_atomic(Path(h_out), screen.encode("utf-8"))
        written[f"{document}_html"] = Path(h_out)
        if p_out is not None:
            import weasyprint  # imported lazily: needs pango, only for the PDF

            logging.getLogger("weasyprint").setLevel(logging.WARNING)
            logging.getLogger("fontTools").setLevel(logging.WARNING)

            printed = render_html(config, built, state, settings, templates, "print", document)
            pdf_bytes = weasyprint.HTML(string=printed, base_url=str(root)).write_pdf()
            _write_atomic(Path(p_out), pdf_bytes)
            written[f"{document}_pdf"] = Path(p_out)
    return RenderedReport(
        html=written["main_html"],
        pdf=written.get("main_pdf"),
        sections=[s.key for s in sections],
        n_figures=sum(len(v) for v in numbering.figures.values()),
        n_tables=sum(len(v) for v in numbering.tables.values()),
        quoted_used=sorted(quoted.used),
        supplement_html=written.get("supplement_html"),
        supplement_pdf=written.get("supplement_pdf"),
    )
