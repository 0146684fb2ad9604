"""Tests of the report's experiment sections on the real smoke-run result files
(tests/fixtures/report/results/exp1|exp2|exp3): every number in the text from those files, every
builder's statistic against a closed form or an independent computation, every bad input a
clear ReportInputError naming the file, the references worded as ours or the paper's, the
quotations verbatim, and every table inside the printed page.
"""

from __future__ import annotations

import html as html_lib
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pytest
import yaml
from scipy import stats as sps
from test_report import CONFIG, FIXTURE, REPO, make_tree

from sim.reporting import formatting as f
from sim.reporting.inputs import ReportInputError
from sim.reporting.registry import RegistryError, discover_sections, paper_ref
from sim.reporting.render import build_sections, render_html, render_report, report_settings
from sim.reporting.sections import _exp1_parts as parts
from sim.reporting.sections.exp2_optimal_speed import infeasible_reason
from sim.reporting.sections.exp3_environment import (
    INFEASIBLE_MARK,
    _speed_list,
    min_power_airspeed,
)

EXP = FIXTURE / "results"
PAPER_TEXT = Path("/work/shared/paper/choi-2026-optimal-cruise-speeds.txt")


def _render(root: Path, templates: Path, pdf: bool = False) -> str:
    """Render the real sections (no test section) and return the HTML's body text."""
    out = root / "out"
    render_report(
        CONFIG,
        root=root,
        html_out=out / "r.html",
        pdf_out=(out / "r.pdf") if pdf else None,
        templates=templates,
        sections=discover_sections(),
    )
    return (out / "r.html").read_text()


def _text(html: str) -> str:
    """Visible text of the report's main part, whitespace collapsed."""
    body = html.split("<main>")[1]
    body = re.sub(r"<img[^>]*>", " ", body)
    body = html_lib.unescape(re.sub(r"<[^>]+>", " ", body))
    return re.sub(r"\s+", " ", body)


def _cells(html: str) -> list[str]:
    return [html_lib.unescape(c).strip() for c in re.findall(r"<td[^>]*>(.*?)</td>", html, re.S)]


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("sections_tree")
    templates, _ = make_tree(root)
    html = _render(root, templates, pdf=True)
    return {"root": root, "templates": templates, "html": html, "text": _text(html)}


@pytest.fixture
def tree(tmp_path: Path) -> tuple[Path, Path]:
    templates, _ = make_tree(tmp_path)
    return tmp_path, templates


def _csv(root: Path, rel: str) -> tuple[Path, pd.DataFrame]:
    p = root / CONFIG["paths"]["results"] / rel
    return p, pd.read_csv(p)


# ---------------------------------------------------------------------------------------------
# numbers from the result files


def test_accuracy_tables_of_every_mode_from_the_csvs(built: dict[str, Any]) -> None:
    cells = _cells(built["html"])
    t2 = pd.read_csv(EXP / "exp1" / "table2.csv")
    t2p = pd.read_csv(EXP / "exp1" / "table2_planning.csv")
    for _, r in pd.concat([t2, t2p]).iterrows():
        lo, hi = f.num(r["mape_ci_lo"], 2), f.num(r["mape_ci_hi"], 2)
        cell = f"{f.num(r['mape_pct'], 2)} ({lo}–{hi})"
        assert cell in cells, cell
    paper = yaml.safe_load((REPO / "workflow" / "resources" / "paper_values.yaml").read_text())
    for v in paper["table2"].values():
        assert f.num(v["mape_pct"], 2) in cells
    base = pd.read_csv(EXP / "exp1" / "baselines.csv")
    for v in base["mape_pct"]:
        assert f.num(v, 2) in cells
    shape = pd.read_csv(EXP / "exp1" / "cruise_shape.csv")
    for v in shape["error_pct"]:
        assert f.num(v, 1, signed=True) in cells
    man = pd.read_csv(EXP / "exp1" / "manufacturer_check.csv")
    for v in man["error_cutoff_pct"]:
        assert f.num(v, 1, signed=True) in cells
    ps = pd.read_csv(EXP / "exp1" / "table2_paper_set.csv")
    for v in ps["mape_pct"]:
        assert f.num(v, 2) in cells
    n0 = int(ps.loc[(ps["payload_g"].astype(str) == "0"), "n"].iloc[0])
    assert n0 < 80 and f"Fewer flights than the paper's n: {80 - n0} of 80 at 0 g" in built["text"]
    assert "Liu et al. 2017" in built["text"] and "liu2017" not in built["text"]


def test_fit_table_has_all_flights_estimates_ranges_and_correlations(built: dict[str, Any]) -> None:
    text, cells = built["text"], _cells(built["html"])
    var = pd.read_csv(EXP / "exp1" / "physics_variants.csv")
    primary = var[var["variant"] == CONFIG["exp1"]["fit"]["physics"]].iloc[0]
    assert f"{f.num(primary['rotor_factor'], 3)} ± {f.num(primary['se_rotor_factor'], 3)}" in cells
    lo, hi = CONFIG["exp1"]["fit"]["bounds"]["rotor_drag_coefficient"]
    assert f"{f.num(lo, 2)}–{f.num(hi, 2)}" in cells
    fm_lo, fm_hi = CONFIG["exp1"]["fit"]["figure_of_merit"]
    assert f"FM {f.num(fm_lo, 2)}–{f.num(fm_hi, 2)}" in cells
    fit = pd.read_csv(EXP / "exp1" / "fit_parameters.csv")
    folds = fit[pd.to_numeric(fit["fold"], errors="coerce").notna()]
    strong = CONFIG["report"]["targets"]["strong_correlation"]
    pairs = [c for c in folds if c.startswith("corr_") and (folds[c].abs() > strong).any()]
    assert pairs, "the fixture has strongly correlated pairs"
    for c in pairs:
        assert "r = " + ", ".join(f.num(x, 2) for x in folds[c]) in text
    # a parameter at a bound in some fold is flagged with the count of folds
    at = folds["fit_at_bound"].fillna("").str.split(";").explode()
    for name, n in at[at != ""].value_counts().items():
        assert f"{n} of {len(folds)} folds" in cells, name


def test_targets_are_checked_against_the_baselines(built: dict[str, Any]) -> None:
    text = built["text"]
    base = pd.read_csv(EXP / "exp1" / "baselines.csv")
    cut = CONFIG["report"]["targets"]["replay_below_regression_pct"]
    ours = base[(base["baseline"].str.contains("replay")) & (base["flight_set"] == "all eligible")]
    reg = base[base["baseline"].str.startswith("duration")]
    ours = ours.set_index("payload")["mape_pct"]
    reg = reg[reg["flight_set"] == "all eligible"].set_index("payload")["mape_pct"]
    below = 100 * (1 - ours / reg)
    for p, b in below.items():
        assert f"{f.num(ours[p], 2)} against {f.num(reg[p], 2)} % ({f.num(b, 0)} % below)" in text
    verdict = "met for every payload" if (below >= cut).all() else "not met for"
    assert verdict in text
    repeat = base["flight_set"] == "repeat groups"
    plan = base[base["baseline"].str.contains("mean wind") & repeat]
    floor = base[base["baseline"] == "condition mean, leave-one-out"]
    met = (plan.set_index("payload")["mape_pct"] <= floor.set_index("payload")["mape_pct"]).all()
    assert ("— met." in text) == bool(met)


def test_paired_t_test_power_closed_forms() -> None:
    # large n: the noncentral t tends to the normal approximation (z_a/2 + z_b) sd / sqrt(n)
    n, sd = 2000, 0.7
    z = sps.norm.ppf(1 - parts.ALPHA / 2) + sps.norm.ppf(parts.POWER)
    assert parts.detectable_bias(sd, n) == pytest.approx(z * sd / np.sqrt(n), rel=2e-3)
    # small n: at the detectable bias, the two-sided paired t-test rejects in POWER of samples
    rng = np.random.default_rng(7)
    n = 6
    d = parts.detectable_bias(1.0, n)
    x = rng.normal(d, 1.0, size=(40_000, n))
    t = x.mean(axis=1) / (x.std(axis=1, ddof=1) / np.sqrt(n))
    reject = np.abs(t) > sps.t.ppf(1 - parts.ALPHA / 2, n - 1)
    assert reject.mean() == pytest.approx(parts.POWER, abs=0.01)
    assert np.isnan(parts.detectable_bias(0.5, 1)) and np.isnan(parts.detectable_bias(0.0, 5))


def test_tests_table_uses_the_paired_differences(built: dict[str, Any]) -> None:
    cells, text = _cells(built["html"]), built["text"]
    v = pd.read_csv(EXP / "exp1" / "validation_by_flight.csv")
    for p, g in v.groupby("payload_g"):
        d = g["energy_sim_wh"] - g["energy_real_wh"]
        if len(d) >= parts.MIN_N_TESTS:
            assert f.num(d.std(ddof=1), 2) in cells
            assert f.num(parts.detectable_bias(d.std(ddof=1), len(d)), 2) in cells, p
    assert "caught in 80 % of repeated samples" in text and "in 20 %" in text
    assert "as often as not" not in text


def test_paper_n_read_from_the_flight_kinds(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    summary = root / "data" / "processed" / "flight_summary.csv"
    s = pd.read_csv(summary)
    kinds = ["route"] * 67 + ["hover"] * 4 + ["ground"] * 9 + ["route"] * (62 + 66 + 1)
    pay = [0] * 80 + [250] * 62 + [500] * 66 + [750]
    rows = s.sample(len(kinds), replace=True, random_state=0).reset_index(drop=True)
    rows["flight"], rows["kind"], rows["payload_g"] = range(1, len(kinds) + 1), kinds, pay
    rows.to_csv(summary, index=False)
    text = _text(_render(root, templates))
    assert "67 route + 4 hover + 9 ground = 80 flights at 0 g" in text
    assert "reads as every log of the data set at that payload" in text
    assert "only 1 flight at 750 g is left out" in text
    rows.loc[rows["kind"] == "hover", "payload_g"] = 250  # breaks the reading
    rows.to_csv(summary, index=False)
    assert "No count of the data set by flight kind reproduces" in _text(_render(root, templates))


def test_equations_labelled_cruise_only_with_the_fair_version(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    p, peers = _csv(root, "exp1/peer_models.csv")
    fair = peers.loc[peers["kind"] == "paper + simulated non-cruise", "mape_all_pct"]
    cruise = peers.loc[peers["kind"] == "paper vs measured cruise", "mape_all_pct"]
    assert len(fair) == 1 and len(cruise) == 1, "the fixture has the equations' fair rows"
    text = _text(_render(root, templates))
    assert text.count("cruise only") >= 4
    assert f"their MAPE against whole flights to {f.num(fair.iloc[0], 1)} %" in text
    assert "against the measured cruise energy alone the equations miss by " in text
    assert f.num(cruise.iloc[0], 1) in text
    peers[~peers["kind"].isin(["paper + simulated non-cruise", "paper vs measured cruise"])].to_csv(
        p, index=False
    )
    text = _text(_render(root, templates))
    assert "is not in this run's peer table" in text


def test_optimal_speed_tables_name_the_parameter_set(built: dict[str, Any]) -> None:
    cells, text = _cells(built["html"]), built["text"]
    t4 = pd.read_csv(EXP / "exp2" / "table4.csv")
    for ps in t4["parameter_set"].unique():
        assert f"simulator, {ps} set" in cells
    for _, r in t4.iterrows():
        assert f.num(r["v_opt_extended_ms"], 1) in " ".join(cells)
        if r["parameter_set"] == "realistic":  # no parameter Monte Carlo for this set
            assert f.num(r["v_opt_ms"], 1) + ("" if r["interior"] else "*") in cells
    # the maximum level speed carries its limit, the simulator's and the equations' worded apart
    assert "tilt limit" in cells and "simulator's limit" in cells
    assert "Max. level speed" in built["html"]
    assert "on the grid" in text and "extended" in text


def test_footnote_markers_explained_only_when_used(built: dict[str, Any]) -> None:
    html = built["html"]
    for label in (
        "tab:exp2-extended",
        "tab:exp2-table4",
        "tab:exp3-table3",
        "tab:exp3-planner",
        "tab:eq-table4",
    ):
        tab = html[html.index(f'id="{label}"') :]
        tab = tab[: tab.index("</div>")]
        cells = " ".join(_cells(tab))
        notes = " ".join(re.findall(r'<p class="table-notes">(.*?)</p>', tab, re.S))
        for mark in ("*", "†", INFEASIBLE_MARK):
            assert (mark in cells) == (f"{mark} :" in notes), (label, mark)


def test_headwind_explanation_from_the_power_curves(built: dict[str, Any]) -> None:
    text = built["text"]
    curves = pd.read_csv(EXP / "exp3" / "scenario_curves.csv")
    base = curves[curves["scenario"] == "baseline"]
    head = curves[curves["scenario"] == "head_5"]
    m = base.merge(head, on=["platform", "model", "parameter_set", "speed_ms"], suffixes=("", "_h"))
    m = m.dropna(subset=["energy_wh", "energy_wh_h"])
    cells = _cells(built["html"])
    for (_, _model, _ps), g in m.groupby(["platform", "model", "parameter_set"]):
        lower = g.loc[g["energy_wh_h"] < g["energy_wh"], "speed_ms"].tolist()
        higher = g.loc[g["energy_wh_h"] >= g["energy_wh"], "speed_ms"].tolist()
        assert _speed_list(lower) in cells and _speed_list(higher) in cells
    assert "does not lengthen the flight" in text
    assert "depends on where the calm" not in text


def test_min_power_airspeed_closed_forms() -> None:
    v = np.array([4.0, 5.5, 7.0, 8.5, 10.0, 11.5])
    assert min_power_airspeed(v, (v - 7.7) ** 2 + 300.0) == (pytest.approx(7.7), "=")
    assert min_power_airspeed(v, 500.0 - v) == (11.5, "≥")
    assert min_power_airspeed(v, 100.0 + v) == (4.0, "≤")
    assert np.isnan(min_power_airspeed(v[:2], v[:2])[0])


def test_infeasible_runs_flagged_in_table3(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    text = _text(_render(root, templates))
    p, c = _csv(root, "exp3/scenario_curves.csv")
    _, t3 = _csv(root, "exp3/table3.csv")
    row = t3[(t3["scenario"] == "head_5") & (t3["model"] == "sim")]
    row = row[row["parameter_set"] == "paper"]
    v = float(row["v_base_opt_ms"].iloc[0])
    sel = c[(c["scenario"] == "head_5") & (c["model"] == "sim") & (c["parameter_set"] == "paper")]
    near = (sel["speed_ms"] - v).abs().idxmin()
    c.loc[near, ["feasible", "exit_status"]] = [False, "battery_depleted"]
    c.to_csv(p, index=False)
    html = _render(root, templates)
    e = f.num(row["energy_wh"].iloc[0], 1)
    assert e + INFEASIBLE_MARK not in text.replace(" ", "")
    assert e + INFEASIBLE_MARK in _cells(html)
    assert infeasible_reason("sim", "battery_depleted", 1.0) in _text(html)


def test_figure_captions_explain_markers(built: dict[str, Any]) -> None:
    html = built["html"]
    cap3 = re.search(r'id="fig:exp3-figure3".*?<figcaption>(.*?)</figcaption>', html, re.S)
    assert cap3 and "hollow circles" in cap3.group(1) and "infeasible" in cap3.group(1)
    assert "%" in cap3.group(1) and "logarithmic" not in cap3.group(1)


def test_sign_aware_wording() -> None:
    assert str(f.change_by(-3.4)) == "lowers by 3.4\u00a0%"
    assert str(f.change_by(2.0, 38.5)) == "raises by 2.0–38.5\u00a0%"
    assert str(f.change_by(-3.4, 38.5)) == "changes by −3.4 to +38.5\u00a0%"
    assert str(f.change_by(-1.0, -5.0)) == "lowers by 1.0–5.0\u00a0%"
    assert f.change_by(float("nan")).amount == f.MISSING


def test_abstract_wording_is_sign_aware(built: dict[str, Any]) -> None:
    head = built["html"].split('id="abstract"')[1].split("<nav")[0]
    abstract = re.sub(r"\s+", " ", html_lib.unescape(re.sub(r"<[^>]+>", " ", head)))
    assert not re.search(r"(raises|lowers)[^.;]*? by −", abstract), abstract
    assert "with the paper's parameters" in abstract and "M100-learned" in abstract


def test_every_table_and_figure_reference_says_whose(built: dict[str, Any]) -> None:
    body = built["html"].split("<main>")[1]
    body = re.sub(r'<span class="label">(Table|Figure) \d+\.</span>', "", body)
    text = _text("<main>" + body)
    bad = [
        text[max(0, m.start() - 40) : m.end()]
        for m in re.finditer(r"\b(Tables?|Figures?)\s+\d+", text)
        if not re.search(r"(our|Our|paper's)\s*$", text[max(0, m.start() - 10) : m.start()])
    ]
    assert not bad, bad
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


def test_discussion_verdicts_per_parameter_set(built: dict[str, Any]) -> None:
    html = built["html"]
    claims = html[html.index('id="tab:claims"') :]
    claims = claims[: claims.index("</table>")]
    heads = re.findall(r"<th[^>]*>(.*?)</th>", claims, re.S)
    assert any("Ours, paper set" in h for h in heads) and any("realistic set" in h for h in heads)
    quotes = yaml.safe_load((REPO / "report" / "paper_quotes.yaml").read_text())
    for key in ("validation", "optimal_speed", "headwind", "cold_dry"):
        assert html_lib.escape(quotes[key]["quote"], quote=False) in claims
    for q in quotes["octocopter_5kg"]:
        assert f"“{q['quote']}” ({q['where']})" in built["text"]
    verdicts = [_cells(r)[-1] for r in re.findall(r"<tr>(.*?)</tr>", claims, re.S)[1:]]
    assert verdicts and all(v for v in verdicts)


def test_hashes_shortened_with_the_full_value_noted(built: dict[str, Any]) -> None:
    html = built["html"]
    man = yaml.safe_load((FIXTURE / "data" / "raw" / "MANIFEST.json").read_text())
    for entry in man["files"].values():
        short = entry["sha256"][:12] + "…"
        assert f'<td class="txt hash">{short}</td>' in html
        assert re.search(rf'mono-note">[^<]*{entry["sha256"]}</p>', html)


def test_tables_fit_inside_the_printed_page(built: dict[str, Any]) -> None:
    import weasyprint

    root, templates = built["root"], built["templates"]
    settings = report_settings(CONFIG)
    done, numbering = build_sections(CONFIG, root, discover_sections(), settings)
    printed = render_html(CONFIG, root, done, numbering, settings, templates, "print")
    doc = weasyprint.HTML(string=printed, base_url=str(root)).render()
    css_px_per_mm = 96 / 25.4  # weasyprint lays out in CSS pixels
    right = doc.pages[0].width - float(CONFIG["report"]["margin_mm"]) * css_px_per_mm
    over, n_tables = [], 0

    def walk(box: Any, wrap: str) -> None:
        nonlocal n_tables
        element = getattr(box, "element", None)
        if element is not None and "table-wrap" in (element.get("class") or ""):
            wrap = element.get("id") or wrap
        if type(box).__name__ == "TableBox":
            n_tables += 1
            edge = box.position_x + box.margin_width()
            if edge > right + 0.5:
                over.append((round(edge - right, 1), wrap))
        for child in getattr(box, "children", ()):
            walk(child, wrap)

    for page in doc.pages:
        walk(page._page_box, "")
    assert n_tables >= len(numbering.tables)
    assert not over, f"tables past the right margin (CSS px, id): {over}"


# ---------------------------------------------------------------------------------------------
# both configurations: a run without the realistic set still renders


def test_paper_set_only(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    for rel in ("exp2/table4.csv", "exp2/speed_curves.csv", "exp2/quasi_steady_check.csv",
                "exp2/sim_points.csv", "exp3/table3.csv", "exp3/scenario_curves.csv",
                "exp3/wind_optimal_speed.csv"):  # fmt: skip
        p, df = _csv(root, rel)
        df[df["parameter_set"] == "paper"].to_csv(p, index=False)
    text = _text(_render(root, templates))
    assert "simulator, paper set" in text and "realistic set:" not in text


# ---------------------------------------------------------------------------------------------
# bad inputs: each a clear error naming the file


@pytest.mark.parametrize(
    ("rel", "change", "needle"),
    [
        ("exp1/table2_planning.csv", lambda d: d[d["mode"] != "plan_calm"], "plan_calm"),
        ("exp1/baselines.csv", lambda d: d.assign(baseline="a guess"), "unknown baseline"),
        (
            "exp1/physics_variants.csv",
            lambda d: d[d["variant"] != CONFIG["exp1"]["fit"]["physics"]],
            "primary physics",
        ),
        ("exp1/manufacturer_check.csv", lambda d: d.drop(columns=["cutoff_min"]), "cutoff_min"),
        ("exp1/table2_paper_set.csv", lambda d: d.drop(columns=["flight_set"]), "flight_set"),
        ("exp1/validation_planning.csv", lambda d: d[d["mode"] != "plan"], "mode 'plan'"),
        ("exp2/table4.csv", lambda d: d.assign(parameter_set="mystery"), "unknown parameter set"),
        ("exp2/table4.csv", lambda d: pd.concat([d, d]), "rows for"),
        ("exp3/scenario_curves.csv", lambda d: d[d["scenario"] != "baseline"], "baseline"),
        ("exp3/table3.csv", lambda d: d[d["model"] != "sim"], "no simulator"),
    ],
)
def test_bad_result_file_is_named(tree: tuple[Path, Path], rel: str, change, needle: str) -> None:
    root, templates = tree
    p, df = _csv(root, rel)
    change(df).to_csv(p, index=False)
    with pytest.raises(ReportInputError, match=re.escape(needle)) as err:
        _render(root, templates)
    assert str(p) in str(err.value) or rel.split("/")[-1] in str(err.value)


def test_missing_experiment_input_is_named(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    table4 = root / CONFIG["paths"]["results"] / "exp2" / "table4.csv"
    table4.unlink()
    with pytest.raises(ReportInputError) as exc:
        _render(root, templates)
    msg = str(exc.value)
    assert str(table4) in msg
    for key in ("paper_equations", "exp2_optimal_speed", "discussion"):
        assert f"section {key!r}" in msg


def test_missing_column_and_paper_key_are_named(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    t3 = root / CONFIG["paths"]["results"] / "exp3" / "table3.csv"
    pd.read_csv(t3).drop(columns=["adapt_saving_pct"]).to_csv(t3, index=False)
    with pytest.raises(ReportInputError, match=r"table3\.csv lacks required column.*adapt_saving"):
        _render(root, templates)
    shutil.copy(EXP / "exp3" / "table3.csv", t3)
    pv = root / "workflow" / "resources" / "paper_values.yaml"
    values = yaml.safe_load(pv.read_text())
    del values["table2"]
    pv.write_text(yaml.safe_dump(values))
    with pytest.raises(ReportInputError, match=r"paper_values\.yaml lacks required key.*table2"):
        _render(root, templates)


def test_missing_quote_is_named(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    q = templates / "paper_quotes.yaml"
    data = yaml.safe_load(q.read_text())
    del data["headwind"]
    q.write_text(yaml.safe_dump(data, allow_unicode=True))
    with pytest.raises(ReportInputError, match=r"paper_quotes\.yaml lacks required key.*headwind"):
        _render(root, templates)


def test_missing_targets_config_is_named(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    cfg = yaml.safe_load(yaml.safe_dump(CONFIG))
    del cfg["report"]["targets"]
    with pytest.raises(ReportInputError, match="targets"):
        render_report(cfg, root=root, html_out=root / "o.html", pdf_out=None,
                      templates=templates, sections=discover_sections())  # fmt: skip


def test_added_columns_are_tolerated(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    for rel in ("exp2/table4.csv", "exp3/table3.csv", "exp1/baselines.csv"):
        p, df = _csv(root, rel)
        df.assign(some_future_column="x").to_csv(p, index=False)
    assert "Experiment 2" in _render(root, templates)


def test_section_helpers() -> None:
    from sim.reporting.sections._common import (
        outside_range,
        paper_range,
        scenario_name,
        scenario_short,
    )

    assert scenario_name("cold_dry_head_5") == "cold-dry, headwind 5 m/s"
    assert scenario_name("baseline") == "baseline (calm)"
    assert scenario_short("tail_10") == "tail 10"
    assert scenario_short("hot_humid_head_5") == "hot-humid, head 5"
    assert scenario_name("odd_one") == "odd one"
    assert outside_range(5.0, 1.0, 3.0) == 2.0
    assert outside_range(0.5, 1.0, 3.0) == -0.5
    assert outside_range(2.0, 1.0, 3.0) == 0.0
    assert outside_range(250.0, None, 230.0) == 20.0
    assert np.isnan(outside_range(1.0, None, float("nan")))
    assert paper_range(30.0, 36.0) == "30–36"
    assert paper_range(44.0, 44.0) == "44"
    assert paper_range(None, 230.0) == "< 230"
    # the cause comes from the exit status (sim.flight.status.ExitStatus), not the text
    assert "real pack is depleted" in infeasible_reason("sim", "battery_depleted", 12.3)
    assert "enlarged test pack" in infeasible_reason("sim", "battery_depleted", float("nan"))
    assert "nominal capacity" in infeasible_reason("paper", "battery_depleted", 109.3)
    assert "thrust-share" in infeasible_reason("sim", "infeasible", float("nan"))
    assert infeasible_reason("sim", "odd 12.5 text", 1.0) == "not stated"


def test_exp3_says_when_the_calm_optimum_is_the_grid_edge(tree: tuple[Path, Path]) -> None:
    root, templates = tree
    assert "the calm-air optimum is the grid's edge" not in _text(_render(root, templates))
    p, t3 = _csv(root, "exp3/table3.csv")
    sel = (t3["model"] == "sim") & (t3["scenario"] == "baseline") & (t3["platform"] == "iris")
    t3.loc[sel & (t3["parameter_set"] == "paper"), ["interior", "v_base_opt_ms"]] = [False, 16.0]
    t3.to_csv(p, index=False)
    text = _text(_render(root, templates))
    assert "for the Iris (simulator, paper set) the calm-air optimum is the grid's edge, 16" in text
    assert "Iris (simulator, realistic set) the calm-air" not in text
