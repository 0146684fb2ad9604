"""Render the report: sections -> HTML (screen, SVG figures) and PDF (weasyprint, PNG figures).

The HTML is self-contained (CSS inline, figures as data URIs) so that it can be published as a CI
artefact on its own. Both outputs are written atomically (temporary file + ``os.replace``).
"""

from __future__ import annotations

import logging
import os
import re
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jinja2
import yaml
from markupsafe import Markup

from sim.reporting.formatting import FILTERS
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import (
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


def build_sections(
    config: Mapping[str, Any], root: Path, sections: Sequence[Section], settings: Mapping[str, Any]
) -> tuple[list[tuple[Section, dict[str, Any]]], Numbering]:
    """Check every section's inputs (all missing files reported at once), then build each."""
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
        )
        built.append((s, s.build(ctx)))
    return built, numbering


def _check_numbering_order(html: str, numbering: Numbering) -> None:
    """Figures and tables are numbered when a section creates them; check that this is also
    the order in which they appear in the document, and that each appears exactly once."""
    for kind, items, pattern in (
        ("figure", numbering.figures, r'<figure id="([^"]+)"'),
        ("table", numbering.tables, r'<div class="table-wrap[^"]*" id="([^"]+)"'),
    ):
        placed = re.findall(pattern, html)
        expected = [item.label for item in items]
        if placed != expected:
            raise RegistryError(
                f"{kind}s must appear once each, in the order they were created; created "
                f"{expected}, placed {placed}"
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


def render_html(
    config: Mapping[str, Any],
    root: Path,
    built: Iterable[tuple[Section, dict[str, Any]]],
    numbering: Numbering,
    settings: Mapping[str, Any],
    templates: Path,
    medium: str,
) -> str:
    """Render the whole document for ``medium`` ("screen": SVG figures; "print": PNG figures)."""
    if medium not in MEDIA:
        raise ValueError(f"medium must be one of {MEDIA}, got {medium!r}")
    env = _environment(templates)
    bib_path = templates / "bibliography.yaml"
    bib = Bibliography(yaml.safe_load(bib_path.read_text(encoding="utf-8")) or {})
    common = {
        "config": config,
        "settings": settings,
        "medium": medium,
        "ref": numbering.ref,
        "Ref": numbering.ref_cap,
        "paper_ref": paper_ref,
        "cite": bib.cite,
        "bibliography": bib,
        "figures": numbering.figures,
        "tables": numbering.tables,
    }
    parts = []
    for s, variables in built:
        clash = set(variables) & set(common)
        if clash:
            raise RegistryError(f"section {s.key!r} overrides reserved template names {clash}")
        html = env.get_template(s.template).render(**common, **variables, section=s)
        parts.append((s, Markup(html)))
    _check_numbering_order("".join(html for _s, html in parts), numbering)
    css = env.get_template("style.css.j2").render(settings=settings)
    return env.get_template("base.html.j2").render(
        **common,
        css=Markup(css),
        sections=parts,
        abstract=[sentence for _key, sentence in numbering.summary],
        meta=numbering.meta,
    )


def render_report(
    config: Mapping[str, Any],
    *,
    root: str | Path,
    html_out: str | Path,
    pdf_out: str | Path | None,
    templates: str | Path | None = None,
    sections: Sequence[Section] | None = None,
) -> RenderedReport:
    """Build every section from its declared inputs and write the HTML and (optionally) the PDF.

    ``root`` is the project root that input paths are relative to. Raises
    :class:`ReportInputError` naming the file when an input is missing or unreadable.
    """
    root = Path(root).resolve()
    templates = Path(templates) if templates else root / "report"
    sections = sorted(discover_sections() if sections is None else sections, key=lambda s: s.order)
    settings = report_settings(config)
    built, numbering = build_sections(config, root, sections, settings)
    screen = render_html(config, root, built, numbering, settings, templates, "screen")
    html_path = Path(html_out)
    _write_atomic(html_path, screen.encode("utf-8"))
    pdf_path = None
    if pdf_out is not None:
        import weasyprint  # imported lazily: needs pango, only for the PDF

        logging.getLogger("weasyprint").setLevel(logging.WARNING)
        logging.getLogger("fontTools").setLevel(logging.WARNING)

        printed = render_html(config, root, built, numbering, settings, templates, "print")
        pdf_bytes = weasyprint.HTML(string=printed, base_url=str(root)).write_pdf()
        pdf_path = Path(pdf_out)
        _write_atomic(pdf_path, pdf_bytes)
    return RenderedReport(
        html=html_path,
        pdf=pdf_path,
        sections=[s.key for s in sections],
        n_figures=len(numbering.figures),
        n_tables=len(numbering.tables),
    )
