"""The controller behind an interface (sim.flight.control.Controller, sim.flight.kernels).

The cascade's update runs interpreted (``Controller.update``) and compiled (the closed loop) with
the same bits, and a second controller, a record type with its own update kernel, drops into
the compiled closed loop by registration alone.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.flight import kernels, lockstep
from sim.flight.control import Controller, ControllerConfig
from sim.flight.mission import HoverMission
from sim.flight.result import SimConfig
from sim.physics import jit
from sim.physics.atmosphere import Environment
from sim.vehicle.spec import load_platform


def _flight(platform: str = "iris", payload: float = 0.3) -> lockstep.Flight:
    spec = load_platform(platform)
    return lockstep.prepare(spec, HoverMission(altitude_m=5.0, hover_s=3.0), Environment(), 0,
                            payload, SimConfig(), ControllerConfig(), 1.0)  # fmt: skip


def test_interpreted_and_compiled_cascade_give_the_same_bits() -> None:
    ctl = _flight().ctl
    rng = np.random.default_rng(7)
    compiled = jit.njit(kernels.cascade_update)
    for _ in range(20):
        p, v, w = rng.normal(0, 2, 3), rng.normal(0, 3, 3), rng.normal(0, 0.5, 3)
        q = rng.normal(0, 1, 4)
        q /= np.linalg.norm(q)
        rmat = np.empty(9)
        mujoco.mju_quat2Mat(rmat, q)
        ref = rng.normal(0, 2, 9)
        outs = []
        for fn in (kernels.cascade_update, compiled):
            rec = ctl.record()
            out = np.zeros(4)
            fn(rec[()], p, v, rmat, w, ref, 0.3, True, False, out)
            outs.append((out, rec["integral"].copy(), bool(rec["saturated"])))
        np.testing.assert_array_equal(outs[0][0], outs[1][0])
        np.testing.assert_array_equal(outs[0][1], outs[1][1])
        assert outs[0][2] == outs[1][2]
    # the interface's update is the same law on the controller's own record
    state = {"x": p, "v": v, "R": rmat, "w": w}
    flat = {"x": ref[0:3], "x_dot": ref[3:6], "x_ddot": ref[6:9], "yaw": 0.3}
    np.testing.assert_array_equal(ctl.update(0.0, state, flat), outs[0][0])


# A second controller for the test: the cascade with the thrusts of a fixed fraction of its
# output added back (a different law, so the flight differs), on a record type of its own.
BOOST_DTYPE = np.dtype([*kernels.CASCADE_DTYPE.descr, ("boost", np.float64)])


@jit.kernel
def _boost_update(c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out):
    st = kernels.cascade_update(c, p, v, rmat, w, ref, yaw_ref, integrate, grounded, out)
    for i in range(c["n_rotors"]):
        out[i] = min(out[i] * (1.0 + c["boost"]), c["max_thrust_n"])
    return st


class _Boost(Controller):
    dtype = BOOST_DTYPE
    kernel = staticmethod(_boost_update)

    def __init__(self, cascade: Controller, boost: float) -> None:
        self._base, self._boost, self._rec = cascade, boost, None

    def record(self) -> np.ndarray:
        r = np.zeros((), dtype=BOOST_DTYPE)
        base = self._base.record()
        for name in kernels.CASCADE_DTYPE.names:
            r[name] = base[name]
        r["boost"] = self._boost
        return r


kernels.register_controller(BOOST_DTYPE, _boost_update)


@pytest.mark.slow
def test_a_second_controller_drops_into_the_compiled_loop() -> None:
    """Compiles the closed loop once more (for the new record type): slow."""
    ref = lockstep.fly([_flight()])[0]
    same = _flight()
    same.ctl = _Boost(same.ctl, 0.0)
    boosted = _flight()
    boosted.ctl = _Boost(boosted.ctl, 0.05)
    a, b = lockstep.fly([same])[0], lockstep.fly([boosted])[0]
    assert a.success and ref.success
    # boost 0 is the cascade itself; a boost changes the flight
    np.testing.assert_array_equal(a.log["z"].to_numpy(), ref.log["z"].to_numpy())
    assert not np.array_equal(b.log["z"].to_numpy(), ref.log["z"].to_numpy())
