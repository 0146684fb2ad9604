"""The external held-out check (rule exp2_external, sim.experiments.exp23.external): the data
file and its provenance, the comparison's arithmetic, its bad inputs, the rule on the smoke
configuration."""

from __future__ import annotations

import dataclasses
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from sim.analysis.envelope import Envelope, operating_points
from sim.experiments.exp23 import external as ex
from sim.physics.battery import ocv_per_cell
from sim.physics.quasi_steady import trim_power
from sim.tables import read_table, validate
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "workflow" / "resources" / "external"
POINTS, SOURCES = DATA / "power_vs_speed.csv", DATA / "sources.yaml"
ENV, HEIGHT = ex.environment({"temperature_c": 25.0, "relative_humidity_pct": 50.0,
                              "altitude_m": 0.0})  # fmt: skip
ENVELOPE = Envelope(vehicle="m100", ranges={"airspeed_ms": (0.0, 11.0), "advance_ratio": (0, 0.14)})


@pytest.fixture(scope="module")
def sources() -> list[ex.ExternalSource]:
    return ex.load_sources(POINTS, SOURCES, 0.5)


def _by_key(sources, key):
    return next(s for s in sources if s.key == key)


# ----- the data file --------------------------------------------------------------------------


def test_every_row_and_source_has_provenance(sources):
    doc = yaml.safe_load(SOURCES.read_text())["sources"]
    rows = read_table(POINTS, "external_power_vs_speed")
    assert set(rows["source"]) | {"difranco2016_authorfit"} == set(doc)
    readme = (DATA / "README.md").read_text()
    for key, m in doc.items():
        for field in ("citation", "repository", "commit", "path", "licence", "copyright",
                      "how_obtained", "uncertainty", "speed_type", "vehicle"):  # fmt: skip
            assert str(m[field]).strip(), f"{key} lacks {field}"
        assert len(m["commit"]) == 40
        assert m["licence"] == "MIT" and m["copyright"] in readme  # the notice MIT requires
        assert "doi:10." in m["citation"]
    for r in rows.itertuples():
        m = doc[r.source]
        assert r.artefact == f"{m['repository']}@{m['commit'][:12]}:{m['path']}"
        assert r.how_obtained.strip()
    keys = {s.key: s for s in sources}
    assert len(keys["difranco2016_digitised"].speeds_ms) == 15
    assert len(keys["chang2016_digitised"].speeds_ms) == 8


def test_the_values_are_the_artefacts(sources):
    """A few values typed from the artefacts as re-read (README: how verified)."""
    fit = _by_key(sources, "difranco2016_authorfit")
    # by hand: 0.003683806457 15^4 + 0.022540819 15^3 - 0.696241157 15^2 + 0.329818812 15
    # + 221.278607 = 186.4927 + 76.0753 - 156.6543 + 4.9473 + 221.2786 = 332.1396 W
    assert fit.value(15.0) == pytest.approx(332.1396, abs=1e-3)
    assert fit.value(0.0) == pytest.approx(221.2786, abs=1e-4)
    pts = _by_key(sources, "difranco2016_digitised")
    assert pts.speeds_ms[-1] == pytest.approx(15.0285714285714)
    assert pts.values[-1] == pytest.approx(332.116683552854)
    cur = _by_key(sources, "chang2016_digitised")
    assert cur.quantity == "current" and cur.values[-1] == pytest.approx(29.0909090909091)


def _copy(tmp_path: Path) -> tuple[Path, Path]:
    p, s = tmp_path / "p.csv", tmp_path / "s.yaml"
    shutil.copy(POINTS, p)
    shutil.copy(SOURCES, s)
    return p, s


def _edit_yaml(path: Path, fn) -> None:
    doc = yaml.safe_load(path.read_text())
    fn(doc["sources"])
    path.write_text(yaml.safe_dump(doc))


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda d: d["chang2016_digitised"].pop("copyright"), "lacks provenance field"),
        (lambda d: d["chang2016_digitised"].update(commit="abc"), "40 hex digits"),
        (lambda d: d["chang2016_digitised"].update(unit="W"), "quantity/unit"),
        (lambda d: d.pop("chang2016_digitised"), "not in"),
        (lambda d: d["difranco2016_authorfit"].update(domain_ms=[5, 1]), "bad coefficients"),
    ],
)
def test_bad_sources_are_named(tmp_path, edit, match):
    p, s = _copy(tmp_path)
    _edit_yaml(s, edit)
    with pytest.raises(ValueError, match=match):
        ex.load_sources(p, s, 0.5)


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda df: df.assign(artefact=df["artefact"].str.replace("396ed030f277", "000000000000")),
         "is not"),
        (lambda df: df.iloc[::-1], "strictly increasing"),
        (lambda df: df[df["source"] != "chang2016_digitised"].head(2).pipe(
            lambda d: pd.concat([d, df[df["source"] == "chang2016_digitised"]])), ">= 3 rows"),
        (lambda df: df.assign(value=-df["value"]), "value"),
        (lambda df: df.assign(quantity="energy"), "quantity"),
    ],
)  # fmt: skip
def test_bad_points_are_named(tmp_path, edit, match):
    p, s = _copy(tmp_path)
    edit(pd.read_csv(p)).to_csv(p, index=False)
    with pytest.raises(ValueError, match=match):
        ex.load_sources(p, s, 0.5)


# ----- the comparison -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def paper_cases(sources):
    sets = ex.model_sets("iris", ["paper"], "advance_ratio", ["advance_ratio"])
    hover = ex.hover_power(sources, "difranco2016_authorfit")
    return ex.make_cases(sets, [], hover, ENV, HEIGHT)


def test_cases_are_the_file_mass_and_the_hover_matched_one(paper_cases, sources):
    assert [c.mass_basis for c in paper_cases] == ["platform file", "hover matched"]
    assert paper_cases[0].mass_kg == 1.4
    matched = paper_cases[1]
    p0 = trim_power(matched.spec, 0.0, 0.0, env=ENV, height_m=HEIGHT).electrical_power_w
    assert p0 == pytest.approx(_by_key(sources, "difranco2016_authorfit").value(0.0), rel=1e-6)
    assert 1.4 < matched.mass_kg < 2.88  # heavier than the file, below the full-thrust hover


def test_the_ratio_of_one_point_by_hand(paper_cases, sources):
    """Model: the trim's electrical power at 12 m/s over that at hover, at 1.4 kg; data: the
    authors' polynomial by hand (332.1396 / 221.2786 at 15 m/s; 240.3157 / 221.2786 at 12)."""
    fit = _by_key(sources, "difranco2016_authorfit")
    rows = ex.check_rows([fit], paper_cases[:1], ENVELOPE, "iris", 0.5)
    spec = load_platform("iris")
    p12 = trim_power(spec, 0.0, 12.0, env=ENV, height_m=HEIGHT).electrical_power_w
    p0 = trim_power(spec, 0.0, 0.0, env=ENV, height_m=HEIGHT).electrical_power_w
    r12 = rows[rows["speed_ms"] == 12.0].iloc[0]
    assert r12["ratio_model"] == pytest.approx(p12 / p0, rel=1e-12)
    assert r12["ratio_data"] == pytest.approx(240.3157 / 221.2786, abs=1e-5)
    assert r12["ratio_diff"] == pytest.approx(p12 / p0 - 240.3157 / 221.2786, abs=1e-5)
    r15 = rows[rows["speed_ms"] == 15.0].iloc[0]
    assert r15["ratio_data"] == pytest.approx(332.1396 / 221.2786, abs=1e-5)
    # beyond the envelope's 11 m/s: extrapolated, with the advance ratio rising with speed
    assert set(rows.loc[rows["speed_ms"] > 11.0, "evidence"]) == {"extrapolated"}
    assert "airspeed" in r12["evidence_detail"] and "transferred from m100" in r12[
        "evidence_detail"]  # fmt: skip
    assert np.all(np.diff(rows["advance_ratio"].to_numpy()) > 0)
    assert (rows["evidence_class"] == ex.EVIDENCE_LABEL).all()
    validate(rows, "exp2_external_check")


def test_a_current_source_uses_the_models_battery(paper_cases, sources):
    cur = _by_key(sources, "chang2016_digitised")
    c = paper_cases[0]
    rows = ex.check_rows([cur], [c], ENVELOPE, "iris", 0.5)
    b = c.spec.battery
    emf, r = b.cells_series * ocv_per_cell(0.5, b), b.r0_ohm + b.r1_ohm
    p = trim_power(c.spec, 0.0, float(cur.speeds_ms[-1]), env=ENV, height_m=HEIGHT)
    i = rows.iloc[-1]["model_value"]
    assert i * (emf - i * r) == pytest.approx(p.electrical_power_w, rel=1e-9)
    assert rows.iloc[0]["ratio_model"] == 1.0 and rows.iloc[0]["speed_ms"] == cur.speeds_ms[0]


def test_per_metre_optimum_closed_form():
    """P = a + b V^3: P/V = a/V + b V^2 is least at V* = (a / 2b)^(1/3)."""
    a, b = 200.0, 0.05
    out = ex.per_metre_optimum(lambda v: a + b * v**3, 1.0, 30.0, 0.25, 1.0)
    v_star = (a / (2 * b)) ** (1 / 3)
    assert out["v_opt_ms"] == pytest.approx(v_star, abs=1e-3)
    assert out["per_metre"] == pytest.approx(a / v_star + b * v_star**2, rel=1e-9)
    assert out["interior"]
    assert out["within_lo_ms"] < v_star < out["within_hi_ms"]
    edge = ex.per_metre_optimum(lambda v: a + b * v**3, 1.0, 5.0, 0.25, 1.0)
    assert not edge["interior"] and edge["v_opt_ms"] == 5.0


def test_summary_and_terms_of_the_paper_set(paper_cases, sources):
    fit = _by_key(sources, "difranco2016_authorfit")
    case = paper_cases[:1]
    check = ex.check_rows([fit], case, ENVELOPE, "iris", 0.5)
    jpm = {"min_ms": 1.0, "max_ms": 20.0, "step_ms": 1.0, "within_pct": 1.0}
    qs = pd.DataFrame(
        {"platform": ["iris", "iris", "octocopter"], "parameter_set": ["paper"] * 3,
         "cruise_error_pct": [0.5, -1.0, 9.0]}
    )  # fmt: skip
    s = ex.summary_rows(check, [fit], case, ENVELOPE, 0.5, jpm, qs).iloc[0]
    above = check[check["speed_ms"] > 11.0]["ratio_diff"].to_numpy()
    assert s["n_above"] == len(above) == 8  # 11.5 .. 15 m/s at 0.5 m/s
    assert s["rms_diff_above"] == pytest.approx(math.sqrt(np.mean(above**2)))
    assert s["ratio_data_top"] == pytest.approx(332.1396 / 221.2786, abs=1e-5)
    # the authors' fit: bucket near 7.5 m/s at ~0.93, least J/m near 12.2 m/s (its domain)
    assert s["bucket_speed_data_ms"] == pytest.approx(7.54, abs=0.05)
    assert s["bucket_ratio_data"] == pytest.approx(0.930, abs=0.002)
    assert s["v_opt_per_m_data_ms"] == pytest.approx(12.18, abs=0.05)
    assert s["closed_loop_max_abs_pct"] == 1.0 and s["closed_loop_spread_pct"] == 1.5
    # the speed where the Iris reaches the calibration's largest advance ratio (0.14 here)
    mu = operating_points(case[0].spec, [0.0], [s["mu_edge_speed_ms"]], 0.0, case[0].trim.rho)
    assert mu["advance_ratio"].iloc[0] == pytest.approx(0.14, abs=1e-4)
    validate(pd.DataFrame([s]), "exp2_external_summary")
    t = ex.term_rows(case, [15.0], 0.0).iloc[0]
    # the shaft power is the sum of its terms (no rotor drag, no kappa slope in the paper set)
    parts = t["induced_w"] + t["profile_w"] + t["body_drag_w"] + t["inplane_profile_h_w"]
    assert parts == pytest.approx(t["shaft_w"], rel=1e-9)
    assert t["inplane_rotor_drag_w"] == 0.0 and t["dr_dlog_rotor_drag_coefficient"] == 0.0
    assert t["dr_dlog_drag_coefficient"] > 0  # more body drag, steeper rise


def test_ridge_member_keeps_the_edge_and_moves_rotor_drag_to_the_body(paper_cases):
    c = paper_cases[0]
    rotor = dataclasses.replace(c.spec.rotor, rotor_drag_coefficient=1.0)
    spec = dataclasses.replace(c.spec, rotor=rotor)
    case = ex.Case(c.model, c.mass_kg, c.mass_basis, ex.LevelTrims(spec, ENV, HEIGHT))
    ridge = ex.ridge_member(case, 11.0)
    assert ridge.spec.rotor.rotor_drag_coefficient == 0.0
    assert ridge.spec.drag_coefficient > spec.drag_coefficient
    for v, same in ((11.0, True), (0.0, True), (15.0, False)):
        p0 = case.trim.point(v).electrical_power_w
        p1 = ridge.trim.point(v).electrical_power_w
        assert (p1 == pytest.approx(p0, rel=1e-9)) is same
    # body drag work grows as V^3, rotor drag work as V^2: beyond the edge the ridge end is steeper
    assert ridge.trim.point(15.0).electrical_power_w > case.trim.point(15.0).electrical_power_w
    assert ex.ridge_member(c, 11.0) is None  # the paper set has no rotor drag
    t = ex.term_rows([case], [15.0], 0.0, edge_ms=11.0)
    assert list(t["member"]) == ["", ex.RIDGE]
    assert t["ridge_drag_factor"].iloc[1] == pytest.approx(
        ridge.spec.drag_coefficient / spec.drag_coefficient
    )
    validate(t, "exp2_external_terms")


def test_wind_nuisance_is_the_mean_of_out_and_back_legs(paper_cases, sources):
    fit = _by_key(sources, "difranco2016_authorfit")
    case = paper_cases[:1]
    check = ex.check_rows([fit], case, ENVELOPE, "iris", 0.5)
    jpm = {"min_ms": 1.0, "max_ms": 20.0, "step_ms": 1.0, "within_pct": 1.0}
    s = ex.summary_rows(check, [fit], case, ENVELOPE, 0.5, jpm, None, 3.0).iloc[0]

    def p(v):
        return trim_power(case[0].spec, 0.0, v, env=ENV, height_m=HEIGHT).electrical_power_w

    by_hand = (p(18.0) + p(12.0)) / (p(3.0) + p(3.0))
    assert s["ratio_model_top_wind"] == pytest.approx(by_hand, rel=1e-12)
    assert s["wind_nuisance_ms"] == 3.0
    off = ex.summary_rows(check, [fit], case, ENVELOPE, 0.5, jpm).iloc[0]
    assert math.isnan(off["ratio_model_top_wind"]) and off["wind_nuisance_ms"] == 0.0


def test_bad_comparison_inputs_are_named(sources):
    spec = load_platform("iris")
    with pytest.raises(ValueError, match="not reached"):
        ex.hover_matched_mass(spec, 5000.0, ENV, HEIGHT)
    with pytest.raises(ValueError, match="not power"):
        ex.hover_power(sources, "chang2016_digitised")
    with pytest.raises(ValueError, match="not among"):
        ex.hover_power(sources, "nobody2020")
    with pytest.raises(ValueError, match="primary variant"):
        ex.model_sets("iris", ["realistic"], "wake", ["none"])
    with pytest.raises(ValueError, match="positive"):
        ex.with_mass(spec, -1.0)
    with pytest.raises(ValueError, match="outside the domain"):
        _by_key(sources, "difranco2016_authorfit").value(16.0)


# ----- the rule ------------------------------------------------------------------------------


@pytest.mark.slow
def test_rule_runs_on_the_smoke_configuration(tmp_path):
    res, logs, work = tmp_path / "results", tmp_path / "logs", tmp_path / "resources"
    cmd = [
        str(Path(sys.executable).with_name("snakemake")), "exp2_external", "--cores", "2", "-q",
        "--configfile", "config/smoke.yaml", "--config",
        f"paths={{raw: data/raw, processed: data/processed, resources: {work}, results: {res}, "
        f"logs: {logs}}}",
    ]  # fmt: skip
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=1800)
    assert out.returncode == 0, out.stderr[-3000:]
    check = read_table(res / "exp2" / "external_check.csv", "exp2_external_check")
    summary = read_table(res / "exp2" / "external_summary.csv", "exp2_external_summary")
    read_table(res / "exp2" / "external_terms.csv", "exp2_external_terms")
    read_table(res / "exp2" / "external_curves.csv", "exp2_external_curves")
    assert {"paper", "realistic"} == set(check["parameter_set"])
    # per source: the primary realistic set at 1.28, 1.4 (file), 1.9 kg and the matched mass
    assert summary[summary["primary"]].groupby("source").size().eq(4).all()
    assert set(summary["mass_basis"]) == {"bracket", "platform file", "hover matched"}
    for ext in ("png", "svg"):
        assert (res / "exp2" / "figures" / f"external_check.{ext}").stat().st_size > 0


def test_config_check_names_an_external_platform_without_a_realistic_set():
    from sim.config_checks import ConfigError, check_config

    exp2 = {"environment": {"temperature_c": 25.0, "relative_humidity_pct": 50.0},
            "speeds": [4.0], "mission": {"altitude_m": 50.0}, "cases": [],
            "parameter_sets": ["paper", "realistic"]}  # fmt: skip
    with pytest.raises(ConfigError, match=r"external\.platform: 'iris' has no realistic"):
        check_config({"exp2": exp2, "external": {"platform": "iris"}})
    with pytest.raises(ConfigError, match=r"external\.platform"):
        check_config({"exp2": exp2, "external": {"platform": "no_such_vehicle"}})
    check_config({"exp2": {**exp2, "parameter_sets": ["paper"]}, "external": {"platform": "iris"}})
