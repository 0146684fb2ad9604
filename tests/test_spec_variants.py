"""Platform files that extend others, and the battery's rated-energy check."""

from __future__ import annotations

import pathlib

import pytest
import yaml

from sim.vehicle.spec import PLATFORM_DIR, PlatformError, load_platform


def _write(path: pathlib.Path, doc: dict) -> pathlib.Path:
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def test_shipped_variants_inherit_and_override() -> None:
    base, tb47, dual, rod = (
        load_platform(n) for n in ("m100", "m100_tb47d", "m100_dual_tb48d", "m100_rodrigues")
    )
    assert rod.mass_kg == 3.71 and rod.rotor == base.rotor and rod.battery == base.battery
    assert tb47.mass_kg == 2.355 and tb47.battery.capacity_ah == 4.5
    assert tb47.battery.reference_temperature_c == base.battery.reference_temperature_c  # merged
    assert tb47.battery.ocv_v_per_cell[-1] == 4.2 and base.battery.ocv_v_per_cell[-1] == 4.35
    assert dual.battery.capacity_ah == 11.4 and dual.battery.r0_ohm == base.battery.r0_ohm / 2
    # every pack stores its rated energy
    for s in (base, tb47, dual, load_platform("iris"), load_platform("octocopter")):
        assert s.battery.energy_wh == pytest.approx(s.battery.rated_energy_wh, rel=1e-3)
    assert rod.sources["mass_kg"].startswith("Rodrigues et al. data set authors' code")
    assert tb47.sources["battery.capacity_ah"].startswith("DJI TB47D")


def test_extends_chain_and_errors(tmp_path: pathlib.Path) -> None:
    a = _write(
        tmp_path / "a.yaml",
        {"extends": "m100", "name": "a", "mass_kg": {"value": 3.0, "source": "test"}},
    )
    b = _write(
        tmp_path / "b.yaml",
        {
            "extends": "a.yaml",
            "name": "b",
            "motor": {"esc_efficiency": {"value": 0.9, "source": "test"}},
        },
    )
    sb = load_platform(b)
    assert sb.mass_kg == 3.0 and sb.motor.esc_efficiency == 0.9
    assert sb.motor.kv_rpm_per_v == load_platform("m100").motor.kv_rpm_per_v
    # editing the base file reloads the child (the cache follows the chain)
    _write(a, {"extends": "m100", "name": "a", "mass_kg": {"value": 3.2, "source": "test"}})
    assert load_platform(b).mass_kg == 3.2
    loop = _write(tmp_path / "loop.yaml", {"extends": "loop.yaml", "name": "loop"})
    with pytest.raises(PlatformError, match="cannot extend itself"):
        load_platform(loop)
    c1 = _write(tmp_path / "c1.yaml", {"extends": "c2.yaml", "name": "c1"})
    _write(tmp_path / "c2.yaml", {"extends": "c1.yaml", "name": "c2"})
    with pytest.raises(PlatformError, match="extends chain longer"):
        load_platform(c1)
    bad = _write(tmp_path / "bad.yaml", {"extends": "nope", "name": "bad"})
    with pytest.raises(PlatformError, match="unknown platform 'nope'"):
        load_platform(bad)
    wrong = _write(
        tmp_path / "wrong.yaml",
        {"extends": "m100", "name": "wrong", "mass_kg": {"value": "x", "source": "t"}},
    )
    with pytest.raises(PlatformError, match="field mass_kg"):
        load_platform(wrong)


def test_rated_energy_must_match_the_ocv_table(tmp_path: pathlib.Path) -> None:
    raw = yaml.safe_load((PLATFORM_DIR / "m100.yaml").read_text())
    raw["battery"]["rated_energy_wh"] = {"value": 137.7, "source": "test: the old table's energy"}
    p = _write(tmp_path / "m100.yaml", raw)
    with pytest.raises(
        PlatformError, match=r"stores 129.96 Wh .* battery.rated_energy_wh is 137.7 Wh"
    ):
        load_platform(p)
