"""One source, interpreted or compiled (sim.physics.jit): the same bits either way.

Every kernel's interpreted run (CPython on floats) and compiled run (numba) are compared on
random inputs, element by element, bit for bit: which one a process uses never changes a number.
The planner's quasi-steady path must not import numba (nor MuJoCo, scipy, pandas).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sim.physics import aero, atmosphere, battery, jit, power_chain
from sim.vehicle.spec import load_platform

ROOT = Path(__file__).resolve().parents[1]
RNG = np.random.default_rng(2026)


@pytest.mark.parametrize(
    ("kernel", "args"),
    [
        (aero._glauert, [RNG.uniform(-5, 3, 2000), RNG.uniform(-2, 2, 2000),
                         RNG.uniform(0, 2, 2000)]),
        (aero._ratio, [RNG.uniform(-5, 3, 2000), RNG.uniform(0, 2, 2000),
                       RNG.uniform(0, 2, 2000)]),
        (aero._disc_overlap, [RNG.uniform(-3, 3, 2000)]),
        (aero._wake_pair, [RNG.normal(0, 0.3, 2000), RNG.normal(0, 0.3, 2000),
                           *np.array([np.cos(a := RNG.uniform(0, 6.3, 2000)), np.sin(a)]),
                           np.full(2000, 0.12)]),
        (aero._wake_skew_sin2, [RNG.uniform(0, 20, 2000), RNG.uniform(0, 8, 2000),
                                RNG.uniform(-5, 5, 2000)]),
        (atmosphere.air_density, [RNG.uniform(-20, 45, 2000), RNG.uniform(0, 100, 2000),
                                  RNG.uniform(95e3, 104e3, 2000), RNG.uniform(0, 2000, 2000),
                                  RNG.uniform(0, 300, 2000)]),
    ],
)  # fmt: skip
def test_elementwise_kernels_give_the_same_bits_interpreted_and_compiled(kernel, args) -> None:
    interpreted = np.array([kernel(*map(float, a)) for a in zip(*args, strict=True)])
    compiled = jit.elementwise(kernel, len(args))._compiled()  # numba's ufunc (cached)
    np.testing.assert_array_equal(compiled(*args), interpreted)


@pytest.mark.parametrize("name", ["m100", "octocopter"])
def test_power_chain_kernel_gives_the_same_bits(name: str) -> None:
    spec = load_platform(name)
    c = power_chain.chain_params(spec)
    n, k = spec.n_rotors, 200
    thrust = RNG.uniform(0, spec.max_thrust_per_rotor_n, (k, n))
    thrust[::7, 1] = 0.0  # stopped rotors
    vb, rho = RNG.normal(0, 6, (k, 3)), RNG.uniform(1.0, 1.3, k)
    avionics = np.full(k, spec.avionics_power_w)
    outs = []
    for rows in (power_chain._chain_rows, jit.njit(power_chain._chain_rows)):
        guess, out = np.ones((k, n)), np.empty((k, 4))
        rows(thrust, vb, rho, guess, c, avionics, np.zeros((n + 2, n)), out)
        outs.append((out, guess))
    np.testing.assert_array_equal(outs[0][0], outs[1][0])
    np.testing.assert_array_equal(outs[0][1], outs[1][1])
    # and the array-first composition (the quasi-steady path) agrees with the kernel
    vxy = np.sqrt(vb[:, 0] ** 2 + vb[:, 1] ** 2)[:, None]
    flow = np.where(vxy > 0, vb[:, :2] / np.where(vxy > 0, vxy, 1.0), [1.0, 0.0])
    shaft = power_chain.rotor_shaft_power(spec, thrust, vxy, vb[:, 2:3], rho[:, None], 1.0, flow)[0]
    np.testing.assert_allclose(power_chain._row_sum(shaft), outs[0][0][:, 1], rtol=1e-13)


def test_battery_series_gives_the_same_bits() -> None:
    spec = load_platform("iris").battery
    p, dt = RNG.uniform(50, 400, 3000), RNG.uniform(0.05, 2.0, 3000)
    outs = []
    for fn in (battery._step_power_series, jit.njit(battery._step_power_series)):
        bat = battery.TheveninBattery(spec, 10.0)
        out = np.empty((len(p), 5))
        res = fn(bat.soc, bat.v_rc, p, dt, float(bat._n), bat._xs, bat._ys, len(bat._xs),
                 bat._r0, bat._r1, bat._tau, bat._cap_as, bat._cutoff_v, out)  # fmt: skip
        outs.append((res, out[: res[0]]))
    assert outs[0][0] == outs[1][0]
    np.testing.assert_array_equal(outs[0][1], outs[1][1])


def test_mode_switch_and_bad_setting(monkeypatch) -> None:
    monkeypatch.setenv("UAV_ENERGY_JIT", "0")
    assert not jit.use_compiled(10**9)
    monkeypatch.setenv("UAV_ENERGY_JIT", "1")
    assert jit.use_compiled(1)
    monkeypatch.setenv("UAV_ENERGY_JIT", "sometimes")
    with pytest.raises(ValueError, match="UAV_ENERGY_JIT"):
        jit.use_compiled(1)


def test_stale_cache_is_cleared(tmp_path) -> None:
    class Stats:
        cache_path = str(tmp_path)

    class Disp:
        stats = Stats()

    (tmp_path / "aero._ratio-1.py311.nbi").write_text("x")
    (tmp_path / "aero._ratio-1.py311.1.nbc").write_text("x")
    (tmp_path / "uav_energy_sources.sha256").write_text("an older source")
    jit._check_cache(Disp())
    assert sorted(p.name for p in tmp_path.iterdir()) == ["uav_energy_sources.sha256"]
    assert (tmp_path / "uav_energy_sources.sha256").read_text() == jit._fingerprint()


def test_a_planner_answer_imports_no_numba_mujoco_scipy_or_pandas() -> None:
    code = (
        "import sys\n"
        "from sim import planner\n"
        "planner.estimate('iris', 0.3, distance_m=2000.0, speed_ms=10.0)\n"
        "planner.optimal_speed('iris', 0.3, distance_m=2000.0)\n"
        "heavy = ('numba', 'mujoco', 'scipy', 'pandas')\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                         check=True, timeout=120)  # fmt: skip
    assert out.stdout.strip() == "[]", out.stdout
