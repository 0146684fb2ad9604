"""Tests for sim.vehicle.spec: platform loading, validation errors and derived quantities."""

from __future__ import annotations

import math
import pathlib

import pytest
import yaml

from sim.vehicle.spec import (
    STANDARD_GRAVITY_MS2,
    PlatformError,
    PlatformSpec,
    available_platforms,
    load_platform,
)

PLATFORMS = [
    "iris",
    "m100",
    "m100_dual_tb48d",
    "m100_rodrigues",
    "m100_tb47d",
    "octocopter",
    "typhoon_h480",
]
PLATFORM_DIR = pathlib.Path(__file__).resolve().parents[1] / "sim" / "vehicle" / "platforms"


def _write_modified(tmp_path: pathlib.Path, name: str, mutate) -> pathlib.Path:
    raw = yaml.safe_load((PLATFORM_DIR / f"{name}.yaml").read_text())
    mutate(raw)
    out = tmp_path / f"{name}.yaml"
    out.write_text(yaml.safe_dump(raw))
    return out


def test_available_platforms() -> None:
    assert available_platforms() == PLATFORMS


@pytest.mark.parametrize("name", PLATFORMS)
def test_load_each(name: str) -> None:
    s = load_platform(name)
    assert isinstance(s, PlatformSpec)
    assert s.name == name
    assert len(s.rotor_positions_m) == s.n_rotors == len(s.rotor_spin)
    # every numeric leaf has a source recorded
    assert "mass_kg" in s.sources and "battery.capacity_ah" in s.sources
    assert all(len(v) >= 3 for v in s.sources.values())


def test_load_by_path() -> None:
    s = load_platform(PLATFORM_DIR / "iris.yaml")
    assert s.name == "iris"


def test_unknown_name_lists_known() -> None:
    with pytest.raises(PlatformError) as ei:
        load_platform("nosuchdrone")
    msg = str(ei.value)
    assert "nosuchdrone" in msg
    for n in PLATFORMS:
        assert n in msg


def test_missing_field_names_file_and_field(tmp_path: pathlib.Path) -> None:
    p = _write_modified(tmp_path, "iris", lambda r: r["battery"].pop("r0_ohm"))
    with pytest.raises(PlatformError) as ei:
        load_platform(p)
    msg = str(ei.value)
    assert str(p) in msg and "battery" in msg and "r0_ohm" in msg


def test_mistyped_field_names_file_and_field(tmp_path: pathlib.Path) -> None:
    def mutate(r):
        r["mass_kg"]["value"] = "heavy"

    p = _write_modified(tmp_path, "iris", mutate)
    with pytest.raises(PlatformError) as ei:
        load_platform(p)
    msg = str(ei.value)
    assert str(p) in msg and "mass_kg" in msg


def test_missing_source_rejected(tmp_path: pathlib.Path) -> None:
    p = _write_modified(tmp_path, "iris", lambda r: r["rotor"]["solidity"].pop("source"))
    with pytest.raises(PlatformError, match=r"rotor\.solidity"):
        load_platform(p)


def test_ocv_table_length_mismatch(tmp_path: pathlib.Path) -> None:
    def mutate(r):
        r["battery"]["ocv_v_per_cell"]["value"] = r["battery"]["ocv_v_per_cell"]["value"][:-1]

    p = _write_modified(tmp_path, "iris", mutate)
    with pytest.raises(PlatformError, match="ocv_soc"):
        load_platform(p)


def test_malformed_yaml(tmp_path: pathlib.Path) -> None:
    p = tmp_path / "broken.yaml"
    p.write_text("name: [unclosed\n")
    with pytest.raises(PlatformError, match=r"broken\.yaml"):
        load_platform(p)


@pytest.mark.parametrize("name", ["iris", "typhoon_h480", "octocopter"])
def test_disc_area_matches_paper(name: str) -> None:
    s = load_platform(name)
    assert s.paper is not None
    assert s.disc_area_m2 == pytest.approx(s.paper.disc_area_m2, rel=2e-3)
    assert s.mass_kg == s.paper.mass_kg


@pytest.mark.parametrize("name", PLATFORMS)
def test_geometry_balanced(name: str) -> None:
    s = load_platform(name)
    pos = s.rotor_positions_m
    assert sum(p[0] for p in pos) == pytest.approx(0.0, abs=1e-12)
    assert sum(p[1] for p in pos) == pytest.approx(0.0, abs=1e-12)
    assert sum(s.rotor_spin) == 0
    for p in pos:
        assert math.hypot(p[0], p[1]) == pytest.approx(s.arm_length_m)
    # equal thrusts produce zero roll/pitch moment and zero net yaw torque
    assert sum(p[1] for p in pos) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("name", PLATFORMS)
def test_paper_payloads_feasible(name: str) -> None:
    s = load_platform(name)
    payloads = s.paper.payloads_kg if s.paper else (0.0, 0.25, 0.5)
    for p in payloads:
        assert s.is_feasible(p), (name, p, s.hover_thrust_share(p))
    assert not s.is_feasible(s.max_payload_kg + 0.01)
    assert s.is_feasible(s.max_payload_kg)


def test_max_payload_closed_form() -> None:
    s = load_platform("iris")
    expected = 0.7 * 4 * 7.07 / STANDARD_GRAVITY_MS2 - 1.4
    assert s.max_payload_kg == pytest.approx(expected, rel=1e-12)
    assert s.total_mass(0.5) == pytest.approx(1.9)
    with pytest.raises(ValueError, match="payload_kg"):
        s.total_mass(-1.0)


def test_yaw_torque_per_thrust_closed_form() -> None:
    s = load_platform("m100")
    r = s.rotor
    # hover: Q/T = (kappa T v_h + P0) / (Omega T)
    rho, t = 1.2, 6.0
    a = s.disc_area_per_rotor_m2
    vh = math.sqrt(t / (2 * rho * a))
    omega_r = math.sqrt(t / (r.thrust_coefficient * rho * a))
    p0 = r.solidity * r.blade_cd0 / 8 * rho * a * omega_r**3
    q = (r.induced_power_factor * t * vh + p0) / (omega_r / s.rotor_radius_m)
    assert s.yaw_torque_per_thrust_m == pytest.approx(q / t, rel=1e-12)


@pytest.mark.parametrize("name", PLATFORMS)
def test_motor_can_reach_max_thrust(name: str) -> None:
    """No-load speed at the cut-off pack voltage exceeds the rotor speed at max thrust."""
    s = load_platform(name)
    rho = 1.225
    omega_r = math.sqrt(
        s.max_thrust_per_rotor_n / (s.rotor.thrust_coefficient * rho * s.disc_area_per_rotor_m2)
    )
    omega = omega_r / s.rotor_radius_m
    v_cut = s.battery.cells_series * s.battery.cutoff_v_per_cell
    assert omega < s.motor.kv_si * v_cut
    assert omega_r / 340.0 < 0.6  # tip Mach number well subsonic


#: Keys of a platform file that are not PlatformSpec fields: read where they are used (the
#: disc-overlap check of the loader, the calibration envelope of the planner).
FILE_ONLY_KEYS = {"disc_overlap_allowance", "envelope"}


def test_schema_matches_the_dataclasses() -> None:
    """platform.schema.json and the spec dataclasses name the same parameters (the loader is
    built from the dataclass fields, the schema holds each one's bounds): every field but
    ``sources`` is a schema property, every property a field (or a listed file-only key), and
    every field without a default is required."""
    import dataclasses
    import json

    from sim.vehicle.spec import SCHEMA_PATH, BatterySpec, MotorSpec, PaperParams, RotorAeroSpec

    top = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
    objects = [
        ("<top level>", PlatformSpec, top, FILE_ONLY_KEYS),
        ("rotor", RotorAeroSpec, top["properties"]["rotor"], set()),
        ("motor", MotorSpec, top["properties"]["motor"], set()),
        ("battery", BatterySpec, top["properties"]["battery"], set()),
        ("paper", PaperParams, top["properties"]["paper"], set()),
    ]
    for where, cls, obj, extra in objects:
        fields = {f.name for f in dataclasses.fields(cls)} - {"sources"}
        assert set(obj["properties"]) == fields | extra, where
        assert obj["additionalProperties"] is False, where
        needed = {
            f.name
            for f in dataclasses.fields(cls)
            if f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        }
        # may be left out: the text fields (empty) and ``paper`` (typed ``PaperParams | None``)
        optional = {"description", "notes", "paper"} if cls is PlatformSpec else set()
        assert needed - optional <= set(obj["required"]) <= fields, where


def test_loader_reads_fields_by_type(tmp_path: pathlib.Path) -> None:
    """The loader built from the dataclass fields: ints stay ints, lists become tuples, a left
    out text field is empty and a left out ``paper`` block is None."""

    def strip(r: dict) -> None:
        r.pop("description", None)
        r.pop("paper", None)

    s = load_platform(_write_modified(tmp_path, "iris", strip))
    ref = load_platform("iris")
    assert s.description == "" and s.paper is None and ref.paper is not None
    assert type(s.n_rotors) is int and type(s.battery.cells_series) is int
    assert s.inertia_kgm2 == ref.inertia_kgm2 and isinstance(s.battery.ocv_soc, tuple)
    assert s.rotor == ref.rotor and s.battery == ref.battery and s.motor == ref.motor
    assert s.sources["rotor.blade_cd0"] == ref.sources["rotor.blade_cd0"]
