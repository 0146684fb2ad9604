"""Peer energy models: published numbers, hand-computed values, fits, provenance, input checks."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from sim.data.download import PARAMETERS_FILE, DatasetConfig, resolve_mirror
from sim.models import peers
from sim.models.peers import (
    PEER_MODELS,
    STATUSES,
    DAndrea2014,
    Dorling2017,
    Kirschstein2020,
    Liu2017,
    Stolaroff2018,
    Vehicle,
    cross_validate,
    make_peer_models,
    peer_notes,
    provenance_table,
)
from sim.models.peers.base import Provenance
from sim.physics.aero import induced_velocity
from sim.physics.constants import STANDARD_GRAVITY_MS2

# A round-number test vehicle: with a 0.5 kg payload the total mass is 2.5 kg,
# W = 2.5 g = 24.516625 N (standard gravity, sim.physics.constants).
# One rotor's disc: zeta = pi 0.2^2 = 0.1256637 m^2; all four: A = 0.5026548 m^2.
VEH = Vehicle(
    mass_kg=2.0,
    n_rotors=4,
    rotor_radius_m=0.2,
    drag_coefficient=1.0,
    frontal_area_m2=0.05,
    battery_mass_kg=0.5,
    induced_power_factor=1.15,
    blade_solidity=0.1,
    blade_drag_coefficient=0.02,
    thrust_coefficient=0.012,
)

COLUMNS = [
    "flight", "payload_g", "speed_ms", "altitude_m", "duration_s", "path_length_m",
    "takeoff_duration_s", "cruise_duration_s", "cruise_distance_m", "landing_duration_s",
    "hover_start_duration_s", "hover_end_duration_s", "ground_duration_s",
    "cruise_mean_airspeed_ms",
]  # fmt: skip


def one_flight(**kw: float) -> pd.DataFrame:
    """A single flight of 0.5 kg payload with every phase zero unless given."""
    row = dict.fromkeys(COLUMNS, 0.0)
    row.update(flight=1, payload_g=500.0, speed_ms=10.0, altitude_m=25.0)
    row.update(kw)
    row["duration_s"] = kw.get(
        "duration_s",
        sum(row[c] for c in COLUMNS if c.endswith("duration_s") and c != "duration_s"),
    )
    return pd.DataFrame([row])


def many_flights(n: int = 40, seed: int = 0) -> pd.DataFrame:
    """Varied synthetic route flights with the flight_summary.csv columns."""
    rng = np.random.default_rng(seed)
    fr = pd.DataFrame(
        {
            "flight": np.arange(n),
            "payload_g": rng.choice([0.0, 250.0, 500.0], n),
            "speed_ms": rng.choice([4.0, 6.0, 8.0, 10.0, 12.0], n),
            "altitude_m": rng.choice([25.0, 50.0, 75.0, 100.0], n),
        }
    )
    fr["takeoff_duration_s"] = fr.altitude_m / rng.uniform(1.5, 3.0, n)
    fr["cruise_distance_m"] = rng.uniform(600, 1200, n)
    fr["cruise_duration_s"] = fr.cruise_distance_m / fr.speed_ms
    fr["cruise_mean_airspeed_ms"] = np.abs(fr.speed_ms + rng.normal(0, 1.5, n))
    fr["landing_duration_s"] = fr.altitude_m / rng.uniform(1.0, 2.0, n)
    fr["hover_start_duration_s"] = rng.uniform(2, 10, n)
    fr["hover_end_duration_s"] = rng.uniform(2, 10, n)
    fr["ground_duration_s"] = rng.uniform(10, 40, n)
    fr["duration_s"] = fr[[c for c in fr if c.endswith("_duration_s")]].sum(axis=1)
    fr["path_length_m"] = fr.cruise_distance_m + 2 * fr.altitude_m
    return fr


# ----------------------------------------------------------------------------- hand values
def test_dorling_hover_by_hand() -> None:
    # 2 rho zeta h = 2 * 1.225 * 0.1256637 * 4 = 1.2315043; g^3 = 9.80665^3 = 943.11210
    # sqrt(943.11210 / 1.2315043) = 27.673473; (2.5 kg)^1.5 = 3.9528471 -> P = 109.38885 W
    # 360 s of hover -> 10.938885 Wh (eta = 1, the ideal form)
    e = Dorling2017(VEH).predict(one_flight(hover_start_duration_s=360.0))
    assert e[0] == pytest.approx(10.938885, abs=1e-5)


def test_dorling_linear_by_hand() -> None:
    # m = battery 0.5 + payload 0.5 = 1 kg: P = 46.7 * 1 + 26.9 = 73.6 W; 360 s -> 7.36 Wh
    e = Dorling2017(VEH, variant="linear").predict(one_flight(hover_end_duration_s=360.0))
    assert e[0] == pytest.approx(7.36, abs=1e-12)


def test_stolaroff_hover_by_hand() -> None:
    # T^1.5 / sqrt(2 rho A) = 24.516625^1.5 / sqrt(2*1.225*0.5026548) = 109.38885 W (same as
    # Dorling: both are ideal momentum-theory hover); / eta 0.5 = 218.77770 W over 360 s
    # -> 21.877770 Wh; the published form has no avionics term
    m = Stolaroff2018(VEH, eta=0.5)
    assert m.predict(one_flight(hover_start_duration_s=360.0))[0] == pytest.approx(
        21.877770, abs=1e-5
    )
    # ground idle is outside the model: 100 s more on the ground adds nothing
    fr = one_flight(hover_start_duration_s=360.0, ground_duration_s=100.0)
    assert m.predict(fr)[0] == pytest.approx(21.877770, abs=1e-5)
    with pytest.raises(ValueError, match="no avionics"):
        Stolaroff2018(VEH, p_avionics_w=10.0)
    # the project's earlier variant, kept by name: + 10 W avionics -> 22.877770 Wh
    var = Stolaroff2018(VEH, variant="vector_avionics", eta=0.5, p_avionics_w=10.0)
    assert var.predict(fr)[0] == pytest.approx(22.877770, abs=1e-5)


def test_stolaroff_published_level_flight_closed_form() -> None:
    # V = 12 m/s: D = 0.5*1.225*0.05*144 = 4.41 N; T = W + D = 28.926625 N (scalar sum, as the
    # implementations); alpha = arctan(D/W) = 10.1972 deg; v_i = the quartic's positive root
    # 1.8833376 m/s; P = T (V sin alpha + v_i) = 115.93147 W (eta = 1) -> 1 h = 115.93147 Wh
    fr = one_flight(cruise_duration_s=3600.0, cruise_mean_airspeed_ms=12.0)
    w, d = 2.5 * STANDARD_GRAVITY_MS2, 4.41
    t, alpha = w + d, math.atan(d / w)
    va, vt = 12.0 * math.sin(alpha), 12.0 * math.cos(alpha)
    c = t / (2 * 1.225 * VEH.disc_area_m2)
    roots = np.roots([1.0, 2 * va, vt**2 + va**2, 0.0, -(c**2)])
    vi = max(r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0)
    assert t * (va + vi) == pytest.approx(115.93147, abs=1e-4)
    assert Stolaroff2018(VEH, eta=1.0).predict(fr)[0] == pytest.approx(t * (va + vi), rel=1e-9)
    # the vector-sum variant needs less thrust, hence less power
    var = Stolaroff2018(VEH, variant="vector_avionics", eta=1.0)
    assert var.predict(fr)[0] < t * (va + vi)


def test_kirschstein_hover_by_hand() -> None:
    # tip speed of the rotors carrying W: sqrt(24.516625 / (0.012*1.225*0.5026548)) = 57.601892
    # P_0 = 0.1*0.02/8 * 1.225 * 0.5026548 * 57.601892^3 = 29.420916 W (mu = 0 in hover)
    # v_h = sqrt(24.516625 / (2*1.225*0.5026548)) = 4.4618234; kappa T v_h = 125.79718 W
    # (125.79718 + 29.420916) / 0.7 + P_avio 10 / eta_c 0.9 = 232.85125 W -> 360 s = 23.285125 Wh
    m = Kirschstein2020(VEH, eta=0.7, p_avionics_w=10.0)
    assert m.predict(one_flight(hover_start_duration_s=360.0))[0] == pytest.approx(
        23.285125, abs=1e-5
    )
    # the avionics term runs while airborne only
    fr = one_flight(hover_start_duration_s=360.0, ground_duration_s=100.0)
    assert m.predict(fr)[0] == pytest.approx(23.285125, abs=1e-5)


def test_kirschstein_profile_is_k2_k3_form_with_corrigendum_multiplier() -> None:
    # The implementation's profile power k2 W^1.5 + k3 W^0.5 V^2 with k2 = sigma Cd0 /
    # (8 C_T^1.5 sqrt(rho A)) = 0.24236236 and k3 = 3 C_T rho A k2 = 0.0053724652 is
    # P_0(W) (1 + 3 mu^2), mu = V / (Omega R(W)): at 12 m/s 33.251513 W (K = 4.65: 34.94 W)
    w, rho, a, ct = 2.5 * STANDARD_GRAVITY_MS2, 1.225, VEH.disc_area_m2, 0.012
    k2 = 0.1 * 0.02 / (8 * ct**1.5 * math.sqrt(rho * a))
    k3 = 3 * ct * rho * a * k2
    assert k2 * w**1.5 + k3 * w**0.5 * 144.0 == pytest.approx(33.251513, abs=1e-5)
    f = peers.FlightFeatures.from_frame(one_flight(), VEH)
    m = Kirschstein2020(VEH)
    got = m.profile_power_w(f, np.array([0.0, 12.0]))
    np.testing.assert_allclose(got, [k2 * w**1.5, k2 * w**1.5 + k3 * w**0.5 * 144.0], rtol=1e-12)
    assert Kirschstein2020.PROFILE_K == 3.0


def test_liu_hover_by_hand() -> None:
    # c1 = k1/k2 = 0.8554/0.3051 = 2.8036709; c1 + c2 = 3.1213709
    # hover: 3.1213709 * 24.516625^1.5 = 3.1213709 * 121.39227 = 378.91030 W -> 360 s: 37.891030 Wh
    liu = Liu2017(VEH)
    assert liu.predict(one_flight(hover_start_duration_s=360.0))[0] == pytest.approx(
        37.891030, abs=1e-5
    )


def test_liu_angle_of_attack_force_balance() -> None:
    w = 2.5 * STANDARD_GRAVITY_MS2
    # closed form without the lift-like term: tan(alpha) = c4 V^2 / W; V = 10 m/s:
    # arctan(0.0296 * 100 / 24.516625) = 6.8842505 deg
    a0 = Liu2017.angle_of_attack(w, 10.0, c4=0.0296, c5=0.0)
    assert math.degrees(float(a0)) == pytest.approx(6.8842505, abs=1e-6)
    # with the published c5 the balance tan(a) (W - c5 (V cos a)^2) = c4 V^2 holds, and the
    # lift from forward motion tilts the disc further
    v = np.array([0.0, 4.0, 10.0, 16.0])
    a = Liu2017.angle_of_attack(w, v, c4=0.0296, c5=0.0279)
    np.testing.assert_allclose(
        np.tan(a) * (w - 0.0279 * (v * np.cos(a)) ** 2), 0.0296 * v**2, atol=1e-12
    )
    assert abs(a[0]) < 1e-15 and float(a[2]) > float(a0)


def test_liu_cruise_by_hand() -> None:
    # V = 10 m/s, alpha from the force balance (published c4, c5); T from the published
    # expression, P = (c1 + c2) T^1.5 + c4 V^3; at V -> 0 it is the hover power
    w = 2.5 * STANDARD_GRAVITY_MS2
    a = float(Liu2017.angle_of_attack(w, 10.0, 0.0296, 0.0279))
    t = math.hypot(w - 0.0279 * (10.0 * math.cos(a)) ** 2, 0.0296 * 100.0)
    p_hand = (0.8554 / 0.3051 + 0.3177) * t**1.5 + 0.0296 * 1000.0
    fr = one_flight(cruise_duration_s=360.0, cruise_mean_airspeed_ms=10.0)
    assert Liu2017(VEH).predict(fr)[0] == pytest.approx(p_hand * 0.1, rel=1e-12)
    hover = Liu2017.forward_power_w(np.array([w]), np.array([0.0]), Liu2017.published)
    assert float(hover[0]) == pytest.approx(378.91030, abs=1e-4)


def test_liu_climb_term_by_hand() -> None:
    # climb 25 m in 10 s: v_z = 2.5 m/s. T/k2^2 = 24.516625/0.3051^2 = 263.37604;
    # (v_z/2)^2 = 1.5625; k1 T (1.25 + sqrt(264.93854)) = 20.971521 * (1.25 + 16.276933)
    # = 367.56644 W; c2 T^1.5 = 0.3177 * 121.39227 = 38.566324 W -> P = 406.13276 W
    t = 2.5 * STANDARD_GRAVITY_MS2
    p_hand = 0.8554 * t * (1.25 + math.sqrt(1.5625 + t / 0.3051**2)) + 0.3177 * t**1.5
    assert p_hand == pytest.approx(406.13276, abs=1e-4)
    e = Liu2017(VEH).predict(one_flight(takeoff_duration_s=10.0))[0]
    assert e == pytest.approx(p_hand * 10 / 3600, rel=1e-12)


def test_dandrea_by_hand() -> None:
    # e = 2.5 / (370 * 0.5 * 3) + 0.1 / 36 = 0.0045045 + 0.0027778 = 0.0072823 kWh/km
    # 1 km -> 7.2822823 Wh
    fr = one_flight(path_length_m=1000.0, speed_ms=10.0, cruise_duration_s=100.0)
    assert DAndrea2014(VEH).predict(fr)[0] == pytest.approx(7.2822823, abs=1e-6)


# ----------------------------------------------------------------------------- published numbers
def test_dorling_linear_constants_are_the_line_through_eq2() -> None:
    # Dorling et al. (2017) as read: Eq. (2) P = (W_f + m)^1.5 sqrt(g^3 / (2 rho zeta h)) for
    # their hexacopter (h = 6, W_f = 1.5 kg, zeta = 0.2 m^2, rho = 1.204), and the linear
    # approximation p(m) = 46.7 m + 26.9 W. The least-squares line through Eq. (2) over
    # m = 0-3 kg (battery + payload) is 46.63 m + 26.89 (46.66 m + 26.91 with g = 9.81): the two
    # quoted results agree with each other. (The 0-3 kg range is ours, the one that matches.)
    tv = Dorling2017.TEST_VEHICLE
    veh = Vehicle.from_mapping(
        {
            **VEH.as_dict(),
            "mass_kg": tv["frame_mass_kg"],
            "n_rotors": tv["n_rotors"],
            "rotor_radius_m": math.sqrt(tv["rotor_area_m2"] / math.pi),
            "battery_mass_kg": 0.0,
        }
    )
    m_kg = np.linspace(0.0, 3.0, 301)
    fr = pd.concat([one_flight(hover_start_duration_s=3600.0, payload_g=1000 * m) for m in m_kg])
    p_w = Dorling2017(veh).predict(fr.assign(air_density_kgm3=tv["air_density_kgm3"]))
    alpha, beta = np.polyfit(m_kg, p_w, 1)  # 1 h of hover: Wh = W
    assert alpha == pytest.approx(Dorling2017.published["alpha_w_per_kg"], abs=0.1)
    assert beta == pytest.approx(Dorling2017.published["beta_w"], abs=0.05)


def test_dandrea_worked_example() -> None:
    # D'Andrea (2014) as quoted: 0.59 kW to carry 2 kg at 45 km/h; about 0.39 kWh for 10 km
    # against a 30 km/h headwind (ground speed 15 km/h). With eta = 0.5, r = 3, p = 0.1 kW and
    # a 4 kg vehicle: (2 + 4) 45 / (370 * 0.5 * 3) + 0.1 = 0.586 kW; 0.586 kW * 10/15 h = 0.391 kWh
    veh = Vehicle.from_mapping({**VEH.as_dict(), "mass_kg": 4.0})
    fr = one_flight(path_length_m=1000.0, speed_ms=45 / 3.6, payload_g=2000.0)
    e_wh_per_km = DAndrea2014(veh).predict(fr)[0]
    power_kw = e_wh_per_km / 1000.0 * 45.0  # kWh/km * km/h
    assert round(power_kw, 2) == 0.59
    assert round(power_kw * 10.0 / 15.0, 2) == 0.39


# ----------------------------------------------------------------------------- Glauert
@pytest.mark.parametrize(("vt", "va"), [(0.0, 0.0), (10.0, 0.5), (15.0, 2.0), (3.0, 0.0)])
def test_glauert_matches_quartic_root(vt: float, va: float) -> None:
    # v^2 (vt^2 + (va + v)^2) = c^2  <=>  v^4 + 2 va v^3 + (vt^2 + va^2) v^2 - c^2 = 0
    t, rho, area = 24.516625, 1.225, 0.5026548245743669
    c = t / (2 * rho * area)
    roots = np.roots([1.0, 2 * va, vt**2 + va**2, 0.0, -(c**2)])
    ref = max(r.real for r in roots if abs(r.imag) < 1e-9 and r.real > 0)
    assert float(induced_velocity(t, vt, va, rho, area)) == pytest.approx(ref, rel=1e-10)


def test_stolaroff_vector_variant_parasite_identity() -> None:
    # With the vector sum T = sqrt(W^2 + D^2), T sin(alpha) = D, so the ideal level-flight power
    # is T v_i + D V.
    m = Stolaroff2018(VEH, variant="vector_avionics", eta=1.0)
    fr = one_flight(cruise_duration_s=3600.0, cruise_mean_airspeed_ms=12.0)
    f = peers.FlightFeatures.from_frame(fr, VEH)
    w = 2.5 * STANDARD_GRAVITY_MS2
    d = 0.5 * 1.225 * 0.05 * 144.0
    t = math.hypot(w, d)
    vi = float(induced_velocity(t, 12.0 * w / t, 12.0 * d / t, 1.225, VEH.disc_area_m2))
    assert m.ideal_power_w(f)["cruise"][0] == pytest.approx(t * vi + d * 12.0, rel=1e-12)
    assert m.predict(fr)[0] == pytest.approx(t * vi + d * 12.0, rel=1e-12)  # 1 h -> Wh = W


def test_air_density_column_scales_momentum_power() -> None:
    # Dorling P ~ rho^-1/2: halving rho multiplies the energy by sqrt(2)
    fr = one_flight(hover_start_duration_s=360.0)
    base = Dorling2017(VEH).predict(fr)[0]
    thin = Dorling2017(VEH).predict(fr.assign(air_density_kgm3=1.225 / 2))[0]
    assert thin / base == pytest.approx(math.sqrt(2), rel=1e-12)


# ----------------------------------------------------------------------------- fits
TRUE_PARAMS = {
    "liu2017": {"k1": 0.62, "c4": 0.045},
    "stolaroff2018": {"eta": 0.62},
    "dorling2017": {"eta": 0.55},
    "dandrea2014": {"lift_to_drag": 2.2, "p_avionics_kw": 0.05},
    "kirschstein2020": {"eta": 0.63, "p_avionics_w": 18.0},
}


@pytest.mark.parametrize("name", sorted(PEER_MODELS))
def test_fit_recovers_known_parameters(name: str) -> None:
    fr = many_flights()
    truth = PEER_MODELS[name](VEH, **TRUE_PARAMS[name])
    fr["energy_wh"] = truth.predict(fr)
    model = PEER_MODELS[name](VEH).fit(fr)
    assert model.fitted
    for k, v in TRUE_PARAMS[name].items():
        assert model.params[k] == pytest.approx(v, rel=1e-6), k
    np.testing.assert_allclose(model.predict(fr), fr["energy_wh"], rtol=1e-8)


def test_dorling_linear_fit_recovers() -> None:
    fr = many_flights()
    fr["energy_wh"] = Dorling2017(VEH, variant="linear", alpha_w_per_kg=80, beta_w=250).predict(fr)
    m = Dorling2017(VEH, variant="linear").fit(fr)
    assert m.fitted_parameters() == pytest.approx({"alpha_w_per_kg": 80.0, "beta_w": 250.0})


def test_liu_fit_more_free_parameters() -> None:
    fr = many_flights(n=80, seed=4)
    fr["energy_wh"] = Liu2017(VEH, k1=0.62, c2=0.25, c4=0.045).predict(fr)
    m = Liu2017(VEH, free=("k1", "c2", "c4")).fit(fr)
    np.testing.assert_allclose(m.predict(fr), fr["energy_wh"], rtol=1e-6)
    with pytest.raises(ValueError, match="subset"):
        Liu2017(VEH, free=("eta",))


def test_stolaroff_variant_fit_recovers() -> None:
    fr = many_flights()
    truth = Stolaroff2018(VEH, variant="vector_avionics", eta=0.62, p_avionics_w=18.0)
    fr["energy_wh"] = truth.predict(fr)
    m = Stolaroff2018(VEH, variant="vector_avionics").fit(fr)
    assert m.fitted_parameters() == pytest.approx({"eta": 0.62, "p_avionics_w": 18.0})
    assert Stolaroff2018(VEH).fit(fr).fitted_parameters().keys() == {"eta"}


def test_fit_on_training_rows_predicts_held_out() -> None:
    fr = many_flights(n=60)
    fr["energy_wh"] = Kirschstein2020(VEH, eta=0.66, p_avionics_w=12.0).predict(fr)
    m = Kirschstein2020(VEH).fit(fr.iloc[:40])
    np.testing.assert_allclose(m.predict(fr.iloc[40:]), fr["energy_wh"].iloc[40:], rtol=1e-10)


# ----------------------------------------------------------------------------- sanity
ROOT = Path(__file__).resolve().parents[1]
FIXTURE_PARAMETERS = ROOT / "tests" / "fixtures" / "rodrigues" / PARAMETERS_FILE


def _parameters_csv() -> Path:
    """The dataset's parameter table where the pipeline finds it (``UAV_ENERGY_MIRROR``, else
    ``dataset.mirror`` of config/config.yaml relative to the repository), else the fixture's
    excerpt (one route flight), so the test runs on any machine."""
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text(encoding="utf-8"))
    mirror = resolve_mirror(DatasetConfig.from_mapping(cfg["dataset"]), ROOT, os.environ)
    full = mirror / PARAMETERS_FILE if mirror is not None else None
    return full if full is not None and full.is_file() else FIXTURE_PARAMETERS


def _frame_from_parameters_csv() -> pd.DataFrame:
    """Route flights of the real parameter table with synthetic, plausible phase timings."""
    p = pd.read_csv(_parameters_csv())
    p = p[p["route"].str.startswith("R")].copy()
    alt = pd.to_numeric(p["altitude"], errors="coerce").fillna(25.0)
    fr = pd.DataFrame(
        {
            "flight": p["flight"],
            "payload_g": p["payload"].astype(float),
            "speed_ms": p["speed"].astype(float),
            "altitude_m": alt,
            "takeoff_duration_s": alt / 2.5,
            "cruise_distance_m": 1100.0,
            "cruise_mean_airspeed_ms": p["speed"].astype(float),
            "landing_duration_s": alt / 1.5,
            "hover_start_duration_s": 5.0,
            "hover_end_duration_s": 5.0,
            "ground_duration_s": 30.0,
        }
    )
    fr["cruise_duration_s"] = fr.cruise_distance_m / fr.speed_ms
    fr["duration_s"] = fr[[c for c in fr if c.endswith("_duration_s")]].sum(axis=1)
    fr["path_length_m"] = fr.cruise_distance_m + 2 * fr.altitude_m
    return fr


def test_predictions_positive_finite_on_dataset_conditions() -> None:
    fr = _frame_from_parameters_csv()
    for name, model in make_peer_models().items():  # the m100_rodrigues platform file
        e = model.predict(fr)
        assert e.shape == (len(fr),)
        assert np.all(np.isfinite(e)) and np.all(e > 0), name
        # an M100 route flight of ~5-10 min costs tens of Wh, not single Wh or kWh
        assert 1.0 < np.median(e) < 300.0, name
        bd = model.breakdown(fr)
        np.testing.assert_allclose(bd["energy_wh"], e, rtol=1e-12)


def test_vehicle_validation() -> None:
    with pytest.raises(ValueError, match="unknown Vehicle field"):
        Vehicle.from_mapping({**VEH.as_dict(), "wingspan": 1.0})
    with pytest.raises(ValueError, match="mass_kg"):
        Vehicle.from_mapping({**VEH.as_dict(), "mass_kg": -1.0})
    assert Stolaroff2018(VEH.as_dict()).vehicle == VEH


def test_input_errors() -> None:
    fr = one_flight(hover_start_duration_s=10.0)
    with pytest.raises(ValueError, match="ground_duration_s"):
        Dorling2017(VEH).predict(fr.drop(columns="ground_duration_s"))
    with pytest.raises(ValueError, match="payload_g"):
        Dorling2017(VEH).predict(fr.assign(payload_g=np.nan))
    with pytest.raises(ValueError, match="speed_ms must be positive"):
        DAndrea2014(VEH).predict(fr.assign(speed_ms=0.0))
    with pytest.raises(ValueError, match="unknown parameter"):
        Stolaroff2018(VEH, efficiency=0.5)
    with pytest.raises(ValueError, match="target"):
        Stolaroff2018(VEH).fit(fr)
    with pytest.raises(ValueError, match="altitude_m missing"):
        Liu2017(VEH).predict(one_flight(takeoff_duration_s=10.0, altitude_m=np.nan))


def test_altitude_text_fallback_and_airspeed_fallback() -> None:
    fr = one_flight(takeoff_duration_s=10.0, altitude_m=np.nan).assign(altitude_text="25-50-100-25")
    f = peers.FlightFeatures.from_frame(fr, VEH)
    assert f.climb_height_m[0] == 25.0
    fr2 = one_flight(cruise_duration_s=100.0, cruise_distance_m=900.0,
                     cruise_mean_airspeed_ms=np.nan)  # fmt: skip
    f2 = peers.FlightFeatures.from_frame(fr2, VEH)
    assert f2.cruise_airspeed_ms[0] == pytest.approx(9.0) and bool(f2.airspeed_fallback[0])


def test_measured_cruise_height_preferred_for_climb() -> None:
    fr = one_flight(takeoff_duration_s=10.0, altitude_m=25.0).assign(cruise_mean_height_m=30.0)
    assert peers.FlightFeatures.from_frame(fr, VEH).climb_rate_ms[0] == pytest.approx(3.0)
    fr_nan = fr.assign(cruise_mean_height_m=np.nan)
    assert peers.FlightFeatures.from_frame(fr_nan, VEH).climb_rate_ms[0] == pytest.approx(2.5)


def test_cross_validate_held_out() -> None:
    from sim.analysis.cv import grouped_kfold

    fr = many_flights(n=60, seed=2)
    fr["energy_wh"] = Stolaroff2018(VEH, eta=0.4).predict(fr)
    folds = grouped_kfold(list(zip(fr.speed_ms, fr.payload_g, fr.altitude_m, strict=True)), 4)
    pred, params = cross_validate(lambda: Stolaroff2018(VEH), fr, folds)
    np.testing.assert_allclose(pred, fr["energy_wh"], rtol=1e-9)
    assert list(params["fold"]) == [0, 1, 2, 3]
    assert params["eta"].to_numpy() == pytest.approx([0.4] * 4)
    with pytest.raises(ValueError, match="exactly once"):
        cross_validate(lambda: Stolaroff2018(VEH), fr, folds[:2])


# ----------------------------------------------------------------------------- platform, provenance
def test_vehicle_from_platform() -> None:
    rod, stock = Vehicle.from_spec("m100_rodrigues"), Vehicle.from_spec("m100")
    assert rod.mass_kg == 3.71 and stock.mass_kg == 2.431  # the flown vs the stock M100
    assert rod.disc_area_m2 == stock.disc_area_m2 and rod.drag_area_m2 == stock.drag_area_m2
    assert peers.DEFAULT_PLATFORM == "m100_rodrigues"
    assert make_peer_models()["liu2017"].vehicle == rod
    assert make_peer_models("m100")["liu2017"].vehicle == stock


def test_every_model_has_provenance() -> None:
    notes = peer_notes()
    assert list(notes["model"]) == list(PEER_MODELS)
    assert set(notes["verdict"]) <= set(STATUSES)
    table = provenance_table()
    assert set(table["model"]) == set(PEER_MODELS)
    bib = yaml.safe_load((Path(__file__).parents[1] / "report" / "bibliography.yaml").read_text())
    for ref in table["reference"].str.split(";").explode().unique():
        assert ref in bib, ref  # every reference is a bibliography key
    # the items the issue could not confirm carry the report's mark
    unconf = table[table["status"] == "unconfirmed"]
    assert (unconf["mark"] == "as read, unconfirmed").all() and len(unconf) > 0
    assert set(unconf["model"]) >= {"dandrea2014", "kirschstein2020"}
    assert "as read, unconfirmed" in notes.set_index("model").loc["dandrea2014", "note"]
    with pytest.raises(ValueError, match="status"):
        Provenance("x", "1", "probably", "somewhere")


def test_variant_provenance_differs() -> None:
    pub = Stolaroff2018(VEH).provenance()
    var = Stolaroff2018(VEH, variant="vector_avionics").provenance()
    assert pub[0].value.startswith("T = W + D") and var[0].status == "unconfirmed"
    assert Dorling2017(VEH, variant="linear").provenance() != Dorling2017(VEH).provenance()
    with pytest.raises(ValueError, match="variant"):
        Stolaroff2018(VEH, variant="sqrt")


def test_peer_sources_table() -> None:
    """results/exp1/peer_sources.csv (rule exp1_quoted), the supplement's peer table."""
    from sim.models.peers import peer_notes

    table = peer_notes()  # keyed by the models' ids; the report labels them (report/labels.yaml)
    assert list(table.columns) == ["model", "reference", "variant", "verdict", "note"]
    by_model = {r["model"]: r for r in table.to_dict("records")}
    assert len(by_model) == len(PEER_MODELS)
    assert "as read, unconfirmed" in by_model["dandrea2014"]["note"]
    assert by_model["kirschstein2020"]["verdict"] == "unconfirmed"
