"""The report's text: every number of a sentence is a quoted number of a result file.

The report is rendered from the fixture tree (tests/fixtures/report, a smoke run's results); the
tests walk what the templates quoted (the keys ``q()`` read) and the rendered prose: a number in a
paragraph must be a quoted number (``<span class="q">``), a label (``<span class="lbl">``), a
marked literal (``lit()``: a literature value or a definition), a citation, or a reference to a
table, figure or equation. The abstract has at most 200 words; sim/reporting computes nothing.
"""

from __future__ import annotations

import html as htmllib
import re
import subprocess
from pathlib import Path
from typing import Any

import pytest
from test_report import CONFIG, REPO, make_tree

from sim.reporting.inputs import ReportInputError
from sim.reporting.render import QUOTED_FILES, render_report
from sim.reporting.sections import _shared

#: number-like tokens of prose allowed without a mark: names with digits and our/paper refs
ALLOWED = re.compile(
    r"(Eqs?\.\s*\(\d+\)(–\(\d+\))?|\(M\d\)|Tables?\s*S?\d+|Figures?\s*S?\d+|"
    r"Experiments?\s*\d(\s*(and|–)\s*\d)?|Matrice 100|"
    r"M100|H480|3DR|PX4|MIL-F-8785C|SE\(3\)|Re\b|\bS\d+\b|[A-Za-z]+\d+[A-Za-z]*|"
    r"\bsec\.\s*\d+(\.\d+)*|sha256|SHA-256|UTF-8)"
)


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("report_text")
    templates, sections = make_tree(root)
    sections = [s for s in sections if s.key != "zz_test"]
    out = root / "results" / "report"
    res = render_report(
        CONFIG,
        root=root,
        html_out=out / "report.html",
        pdf_out=None,
        supplement_html_out=out / "supplement.html",
        supplement_pdf_out=None,
        templates=templates,
        sections=sections,
    )
    return {
        "root": root,
        "templates": templates,
        "sections": sections,
        "result": res,
        "main": res.html.read_text(encoding="utf-8"),
        "supplement": res.supplement_html.read_text(encoding="utf-8"),
    }


def _prose(page: str) -> list[str]:
    """The paragraphs of ``<main>`` with quoted numbers, labels, literals, citations, code and
    tables removed (what remains was typed in a template)."""
    body = page.split("<main>", 1)[1]
    body = re.sub(r"<div class=\"table-wrap.*?</div>", " ", body, flags=re.S)
    body = re.sub(r"<figure.*?</figure>", " ", body, flags=re.S)
    for cls in ("q", "lbl", "lit", "cite"):
        body = re.sub(rf'<span class="{cls}"[^>]*>.*?</span>', " ", body, flags=re.S)
    body = re.sub(r"<code.*?</code>", " ", body, flags=re.S)
    body = re.sub(r"<pre.*?</pre>", " ", body, flags=re.S)
    paras = re.findall(r"<p[^>]*>(.*?)</p>", body, flags=re.S)
    return [htmllib.unescape(re.sub(r"<[^>]+>", " ", p)) for p in paras]


@pytest.mark.parametrize("document", ["main", "supplement"])
def test_no_number_typed_in_the_prose(report: dict[str, Any], document: str) -> None:
    typed = []
    for para in _prose(report[document]):
        text = ALLOWED.sub(" ", para)
        for m in re.finditer(r"[−+-]?\d+(?:[.,]\d+)?", text):
            typed.append((m.group(), text[max(0, m.start() - 40) : m.end() + 40]))
    assert not typed, f"numbers typed in the {document}'s prose: {typed[:10]}"


def test_every_quoted_key_exists_in_a_result_file(report: dict[str, Any]) -> None:
    used = report["result"].quoted_used
    assert len(used) > 50
    keys = set()
    for f in QUOTED_FILES:
        path = report["root"] / CONFIG["paths"]["results"] / f
        keys |= {line.split(",", 1)[0] for line in path.read_text().splitlines()[1:]}
    assert set(used) <= keys
    # and every quoted number in the HTML carries its key
    marked = {k for m in re.findall(r'<span class="q" data-q="([^"]+)"', report["main"])
              for k in m.split()}  # fmt: skip
    assert marked <= keys and marked


def test_a_missing_quoted_key_stops_the_report_naming_it(report: dict[str, Any]) -> None:
    root, templates = report["root"], report["templates"]
    intro = templates / "main" / "introduction.html.j2"
    original = intro.read_text()
    intro.write_text(original + '{{ q("exp9.not.there") }}')
    try:
        with pytest.raises(ReportInputError, match=r"exp9\.not\.there"):
            render_report(CONFIG, root=root, html_out=root / "x.html", pdf_out=None,
                          templates=templates, sections=report["sections"])  # fmt: skip
    finally:
        intro.write_text(original)


def test_abstract_has_at_most_200_words(report: dict[str, Any]) -> None:
    block = re.search(r'<section class="abstract".*?</section>', report["main"], re.S).group()
    text = htmllib.unescape(re.sub(r"<[^>]+>", " ", block))
    words = [w for w in text.split() if re.search(r"\w", w) and w != "Abstract"]
    assert len(words) <= 200, len(words)


def test_reporting_computes_no_statistics() -> None:
    out = subprocess.run(
        ["grep", "-rE", r"import (scipy|statsmodels)|from (scipy|statsmodels)|polyfit|linregress",
         str(REPO / "sim" / "reporting")],
        capture_output=True, text=True,
    )  # fmt: skip
    assert out.stdout == "", out.stdout


def test_one_labels_file_no_vocabulary_in_the_sections() -> None:
    sections = REPO / "sim" / "reporting" / "sections"
    for py in sections.glob("*.py"):
        text = py.read_text()
        assert '"Typhoon H480"' not in text and '"Octocopter"' not in text, py.name
        assert "NAMES = {" not in text and "_WORDS = {" not in text, py.name
    assert (REPO / "report" / "labels.yaml").is_file()
    assert _shared.PAPER_PLATFORMS


def _literal_chars(path: Path) -> int:
    """Characters of the string literals of a module (the measure of prose kept in Python)."""
    import ast

    tree = ast.parse(path.read_text())
    docs = {
        id(n.body[0].value)
        for n in ast.walk(tree)
        if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef))
        and n.body
        and isinstance(n.body[0], ast.Expr)
        and isinstance(n.body[0].value, ast.Constant)
    }
    return sum(
        len(n.value)
        for n in ast.walk(tree)
        if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docs
    )


def test_sections_hold_no_prose() -> None:
    """The section builders' string literals (docstrings aside) are short labels and keys: far
    below the ~46k characters (sentences included) they held before the templates took the
    prose."""
    total = sum(_literal_chars(p) for p in (REPO / "sim" / "reporting" / "sections").glob("*.py"))
    assert total < 16000, total
