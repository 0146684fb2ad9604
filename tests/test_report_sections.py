"""Tests of the report's sections on the real smoke-run result files (tests/fixtures/report):
tables from those files, the claims with their evidence, the causes marked once each, every
reference worded as ours or the paper's, the quotations verbatim, every table inside the printed
page, and every bad input a clear error naming the file.
"""

from __future__ import annotations

import html as html_lib
import re
from pathlib import Path
from typing import Any

import pandas as pd
import pytest
import yaml
from test_report import CONFIG, FIXTURE, REPO, make_tree

from sim.reporting.inputs import ReportInputError
from sim.reporting.labels import Labels
from sim.reporting.registry import RegistryError, discover_sections, paper_ref
from sim.reporting.render import (
    RenderState,
    build_sections,
    render_html,
    render_report,
    report_settings,
)

EXP = FIXTURE / "results"
PAPER_TEXT = Path("/work/shared/paper/choi-2026-optimal-cruise-speeds.txt")


def _render(root: Path, templates: Path) -> dict[str, str]:
    out = root / "out"
    render_report(
        CONFIG,
        root=root,
        html_out=out / "r.html",
        pdf_out=None,
        supplement_html_out=out / "s.html",
        supplement_pdf_out=None,
        templates=templates,
        sections=discover_sections(),
    )
    return {"main": (out / "r.html").read_text(), "supplement": (out / "s.html").read_text()}


def _text(html: str) -> str:
    body = html.split("<main>")[1]
    body = re.sub(r"<img[^>]*>", " ", body)
    body = html_lib.unescape(re.sub(r"<[^>]+>", " ", body))
    return re.sub(r"\s+", " ", body)


def _table(html: str, label: str) -> str:
    return re.search(rf'<div class="table-wrap[^"]*" id="{re.escape(label)}">.*?</div>', html,
                     re.S).group()  # fmt: skip


def _cells(html: str) -> list[str]:
    return [html_lib.unescape(re.sub(r"<[^>]+>", "", c)).strip()
            for c in re.findall(r"<td[^>]*>(.*?)</td>", html, re.S)]  # fmt: skip


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("sections_tree")
    templates, _ = make_tree(root)
    return {"root": root, "templates": templates, **_render(root, templates)}


@pytest.fixture
def tree(tmp_path: Path) -> tuple[Path, Path]:
    templates, _ = make_tree(tmp_path)
    return tmp_path, templates


def test_accuracy_table_from_the_result_files(built: dict[str, Any]) -> None:
    t2p = pd.read_csv(EXP / "exp1" / "table2_planning.csv")
    plan_all = t2p[(t2p["mode"] == "plan") & (t2p["payload_g"].astype(str) == "all")]
    cells = _cells(_table(built["main"], "tab:exp1-accuracy"))
    assert f"{plan_all['mape_pct'].iloc[0]:.2f}" in cells
    peers = pd.read_csv(EXP / "exp1" / "peer_models.csv")
    eq = peers[peers["kind"] == "paper"]
    # Eqs. (3)-(9) at both masses, each with its MAPE
    assert len(eq) == 2 and set(eq["paper_mass_kg"]) == {2.4, 3.71}
    for v in eq["mape_all_pct"]:
        assert f"{v:.2f}" in cells


def test_optima_table_has_evidence_and_the_not_bracketed_mark(built: dict[str, Any]) -> None:
    t4 = pd.read_csv(EXP / "exp2" / "table4.csv")
    sim = t4[(t4["model"] == "sim") & (t4["parameter_set"] == "realistic")].iloc[0]
    table = _table(built["main"], "tab:exp2-optima")
    assert str(sim["evidence_short"]).split(";")[0] in table
    mark = Labels(REPO / "report" / "labels.yaml").mark("not_bracketed")
    marked = any(c.endswith(mark) for c in _cells(table))
    assert marked == (str(sim["interior_closed_loop"]).lower() != "true")


def test_penalties_not_to_quote_are_marked_with_their_cause(built: dict[str, Any]) -> None:
    t3 = pd.read_csv(EXP / "exp3" / "table3.csv")
    sim = t3[(t3["model"] == "sim") & (t3["scenario"] != "baseline")]
    table = _table(built["main"], "tab:exp3-penalties")
    cells = _cells(table)
    n_nc = sum(c.startswith("n.c.") for c in cells)
    shown = sim[sim["scenario"].isin(["head_5", "tail_5", "cross_5", "head_10",
                                      "cold_dry_head_5", "hot_humid_head_5"])]  # fmt: skip
    assert n_nc == int((shown["change_status"] != "ok").sum())
    for r in shown[shown["change_status"] == "ok"].itertuples():
        assert f"{r.change_pct:+.1f}".replace("-", "−") in cells
    # every mark used is explained in the notes, one mark per cause
    labels = Labels(REPO / "report" / "labels.yaml")
    for cause in ("not_bracketed", "failed_run", "infeasible_pack"):
        mark = labels.mark(cause)
        if any(c.endswith(mark) for c in cells):
            assert mark in table.split("table-notes")[1]


def test_every_claim_names_its_evidence(built: dict[str, Any]) -> None:
    claims = pd.read_csv(EXP / "discussion" / "claims.csv")
    assert set(claims["kind"]) <= {"arithmetic", "inside", "extrapolated", "method"}
    allowed = {
        "holds",
        "does not hold",
        "partly",
        "not comparable",
        "not a valid inference",
        "not reproducible",
        "holds (another model)",
        "does not hold (another model)",
    }
    assert set(claims["verdict"]) <= allowed
    cells = _cells(_table(built["main"], "tab:claims"))
    for kind in set(claims["kind"]):
        assert kind in cells
    # the validation claim: the paper's equations at both masses
    val = claims[(claims["claim"] == "validation") & (claims["kind"] == "arithmetic")]
    assert set(val["mass_kg"]) == {2.4, 3.71}


def test_every_table_and_figure_reference_says_whose(built: dict[str, Any]) -> None:
    for doc in ("main", "supplement"):
        body = built[doc].split("<main>")[1]
        body = re.sub(r'<span class="label">(Table|Figure) S?\d+\.</span>', "", body)
        text = _text("<main>" + body)
        bad = [
            text[max(0, m.start() - 40) : m.end()]
            for m in re.finditer(r"\b(Tables?|Figures?)\s+\d+", text)
            if not re.search(r"(our|Our|paper's)\s*$", text[max(0, m.start() - 10) : m.start()])
        ]
        assert not bad, (doc, bad)
    assert paper_ref("Table", 2) == "the paper's Table\u00a02"
    with pytest.raises(RegistryError, match="kind"):
        paper_ref("Chart", 1)


def test_quotes_are_verbatim() -> None:
    quotes = yaml.safe_load((REPO / "report" / "paper_quotes.yaml").read_text())
    items = [q for v in quotes.values() for q in (v if isinstance(v, list) else [v])]
    assert len(items) >= 10
    if not PAPER_TEXT.is_file():
        pytest.skip(f"paper text not present at {PAPER_TEXT}")
    paper = PAPER_TEXT.read_text(encoding="utf-8")
    for q in items:
        assert q["quote"] in paper, q["quote"]


def test_tables_fit_inside_the_printed_page(built: dict[str, Any]) -> None:
    import weasyprint

    root, templates = built["root"], built["templates"]
    from sim.reporting.quoted import QuotedStore
    from sim.reporting.render import Bibliography, quoted_paths

    settings = report_settings(CONFIG)
    labels = Labels(templates / "labels.yaml")
    done, numbering = build_sections(CONFIG, root, discover_sections(), settings, labels)
    bib = yaml.safe_load((templates / "bibliography.yaml").read_text())
    state = RenderState(numbering, QuotedStore([root / p for p in quoted_paths(CONFIG).values()]),
                        labels, {d: Bibliography(bib) for d in ("main", "supplement")})  # fmt: skip
    css_px_per_mm = 96 / 25.4
    for doc in ("main", "supplement"):
        printed = render_html(CONFIG, done, state, settings, templates, "print", doc)
        pdf = weasyprint.HTML(string=printed, base_url=str(root)).render()
        right = pdf.pages[0].width - float(CONFIG["report"]["margin_mm"]) * css_px_per_mm
        over = []

        def walk(box: Any, wrap: str, right: float = right, over: list = over) -> None:
            element = getattr(box, "element", None)
            if element is not None and "table-wrap" in (element.get("class") or ""):
                wrap = element.get("id") or wrap
            if type(box).__name__ == "TableBox":
                edge = box.position_x + box.margin_width()
                if edge > right + 0.5:
                    over.append((round(edge - right, 1), wrap))
            for child in getattr(box, "children", ()):
                walk(child, wrap)

        for page in pdf.pages:
            walk(page._page_box, "")
        assert not over, f"{doc}: tables past the right margin (CSS px, id): {over}"


def test_an_unknown_label_is_named(tmp_path: Path) -> None:
    labels = Labels(REPO / "report" / "labels.yaml")
    assert labels.name("platform", "typhoon_h480") == "Typhoon H480"
    assert "lbl" in labels("platform", "iris")
    with pytest.raises(ReportInputError, match=r"platform 'zeppelin' has no label"):
        labels.name("platform", "zeppelin")
    with pytest.raises(ReportInputError, match=r"no label kind 'colour'"):
        labels.name("colour", "red")


@pytest.mark.parametrize(
    ("rel", "change", "needle"),
    [
        ("exp2/table4.csv", lambda d: d.drop(columns="v_opt_ms"), "v_opt_ms"),
        ("exp3/table3.csv", lambda d: d.iloc[:0], "at least 1"),
        ("discussion/claims.csv", lambda d: d.drop(columns="verdict"), "verdict"),
    ],
)
def test_bad_result_file_is_named(tree: tuple[Path, Path], rel: str, change, needle: str) -> None:
    root, templates = tree
    p = root / CONFIG["paths"]["results"] / rel
    change(pd.read_csv(p)).to_csv(p, index=False)
    with pytest.raises(ReportInputError, match=needle) as err:
        _render(root, templates)
    assert str(p) in str(err.value)
