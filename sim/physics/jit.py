"""One source, interpreted or compiled: the scalar kernels of the physics.

An effect whose arithmetic branches or iterates (the inflow solve, the battery step, a smooth
step, a guard against a stopped rotor) is written once, as a function of floats in plain Python
(``math`` only), and marked :func:`kernel`. The same source then runs

- interpreted by CPython when the work is small: a planner answer (a few thousand elements)
  never imports numba, whose start-up (~0.3 s to import, ~0.15 s to load each cached compiled
  function) would be most of its time;
- compiled by numba (``cache=True``) once a process has done enough work for compiling to pay:
  as numpy ufuncs or compiled loops over many elements (the calibration's states, thousands of
  planned missions), and inlined into the closed loop's compiled step (:mod:`sim.flight.kernels`),
  which calls the kernels directly.

Functions of pure arithmetic (operators, ``np.sqrt``, ``np.maximum``, a guard written as a product
with a comparison) need no separate kernel: they are valid numpy on arrays and valid numba on
floats as they are, and are marked :func:`kernel` too so that compiled code may call them.

Both modes use IEEE double arithmetic, neither fast-math nor fused multiply-add, and the same C
library for ``exp`` and ``pow``: they give the same bits (``tests/test_jit.py``), so which one runs
never changes a number. ``UAV_ENERGY_JIT=0`` runs everything interpreted, ``=1`` everything
compiled (the default ``auto`` switches after ``COMPILE_AFTER`` elements of work).

:func:`compiled` loads numba, registers every kernel so that compiled code can call it, and
clears numba's cache of the simulator's compiled functions when a source file of the physics or
the flight loop changed (numba itself checks only the file of the function it caches, not the
files of the functions it inlines into it).
"""

from __future__ import annotations

import hashlib
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "COMPILE_AFTER",
    "compiled",
    "elementwise",
    "expect_work",
    "is_compiled",
    "kernel",
    "njit",
    "scalar_form",
    "use_compiled",
]

#: Elements of interpreted work after which a process switches to compiled kernels (~0.2 s of
#: interpreted inflow solves at ~1 us each, about what numba's start-up costs).
COMPILE_AFTER = 200_000

_KERNELS: list[Callable] = []
_SCALAR_FORMS: list[tuple[Callable, Callable]] = []
_NJIT: dict[Callable, Any] = {}
_state: dict[str, Any] = {"numba": None, "work": 0}
# the packages whose compiled functions inline kernels of other files (cache fingerprint)
_SOURCE_DIRS = ("physics", "flight")


def kernel(fn: Callable) -> Callable:
    """Mark ``fn`` (plain Python, floats) as a kernel, callable from compiled code; returns it."""
    _KERNELS.append(fn)
    if _state["numba"] is not None:
        _register(fn)
    return fn


def _register(fn: Callable) -> None:
    from numba.extending import register_jitable

    register_jitable(fn)


def scalar_form(fn: Callable, scalar_kernel: Callable) -> None:
    """Compiled code calling ``fn`` (an array-first function) runs ``scalar_kernel`` with the
    same arguments: ``fn`` of floats is ``scalar_kernel``, e.g. an :func:`elementwise` form."""
    _SCALAR_FORMS.append((fn, scalar_kernel))
    if _state["numba"] is not None:
        _overload(fn, scalar_kernel)


def _overload(fn: Callable, scalar_kernel: Callable) -> None:
    from numba.extending import overload

    def typer(*args):  # numba compares this signature with the lambda's
        return lambda *args: scalar_kernel(*args)

    overload(fn)(typer)


def _mode() -> str:
    mode = os.environ.get("UAV_ENERGY_JIT", "auto").strip().lower()
    if mode not in ("auto", "0", "1"):
        raise ValueError(f"UAV_ENERGY_JIT must be auto, 0 or 1, got {mode!r}")
    return mode


def is_compiled() -> bool:
    """Whether this process has switched to compiled kernels."""
    return _state["numba"] is not None


def expect_work() -> None:
    """Declare that this process will do much work (a calibration, thousands of missions): the
    kernels run compiled from now on, without the interpreted start (``UAV_ENERGY_JIT=0`` still
    wins)."""
    _state["work"] = max(_state["work"], COMPILE_AFTER)


def use_compiled(work: int) -> bool:
    """Whether a call doing ``work`` elements runs compiled (module docstring); counts the work."""
    mode = _mode()
    if mode == "0":
        return False
    if mode == "1" or _state["numba"] is not None:
        return True
    _state["work"] += int(work)
    return _state["work"] >= COMPILE_AFTER


def compiled() -> Any:
    """Load numba (once), register every kernel, check the cache; returns the numba module."""
    if _state["numba"] is None:
        import numba

        _state["numba"] = numba
        for fn in _KERNELS:
            _register(fn)
        for fn, scalar_kernel in _SCALAR_FORMS:
            _overload(fn, scalar_kernel)
    return _state["numba"]


def njit(fn: Callable) -> Any:
    """The compiled (``numba.njit(cache=True)``) form of ``fn``, made once per process."""
    disp = _NJIT.get(fn)
    if disp is None:
        numba = compiled()
        disp = numba.njit(cache=True)(fn)
        _check_cache(disp)
        _NJIT[fn] = disp
    return disp


def _fingerprint() -> str:
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for sub in _SOURCE_DIRS:
        for path in sorted((root / sub).glob("*.py")):
            h.update(path.name.encode())
            h.update(path.read_bytes())
    return h.hexdigest()


_checked: set[str] = set()


def _check_cache(disp: Any) -> None:
    """Clear numba's cached files of the simulator in ``disp``'s cache folder if a source of
    the physics or the flight loop changed since they were written."""
    try:
        folder = Path(disp.stats.cache_path)
    except AttributeError:  # pragma: no cover - no cache for this function
        return
    if str(folder) in _checked:
        return
    _checked.add(str(folder))
    stamp = folder / "uav_energy_sources.sha256"
    fp = _fingerprint()
    try:
        if stamp.read_text() == fp:
            return
    except OSError:
        pass
    try:
        folder.mkdir(parents=True, exist_ok=True)
        for p in folder.iterdir():
            if p.suffix in (".nbi", ".nbc"):
                p.unlink(missing_ok=True)
        tmp = stamp.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(fp)
        os.replace(tmp, stamp)
    except OSError:  # pragma: no cover - read-only cache: numba recompiles in memory
        print(f"warning: cannot refresh numba's cache in {folder}", file=sys.stderr)


class _Elementwise:
    """The array-first form of a scalar kernel (see :func:`elementwise`)."""

    def __init__(self, fn: Callable, nin: int, doc: str | None) -> None:
        self.fn = fn
        self.nin = nin
        self.__name__ = fn.__name__.lstrip("_")
        self.__doc__ = doc or fn.__doc__
        self.__wrapped__ = fn
        self._py = np.frompyfunc(fn, nin, 1)
        self._ufunc: Any = None

    def _compiled(self) -> Any:
        if self._ufunc is None:
            numba = compiled()
            sig = "float64(" + ", ".join(["float64"] * self.nin) + ")"
            self._ufunc = numba.vectorize([sig], cache=True)(self.fn)
            _check_cache(self._ufunc)
        return self._ufunc

    def __call__(self, *args: Any) -> Any:
        if len(args) != self.nin:
            raise TypeError(f"{self.__name__} takes {self.nin} arguments, got {len(args)}")
        size = 0
        for a in args:
            if isinstance(a, np.ndarray | list | tuple):
                size = max(size, int(np.size(a)))
        if size == 0:  # scalars: one interpreted call costs what a compiled one does
            return np.float64(self.fn(*(float(a) for a in args)))
        arrays = [np.asarray(a, dtype=float) for a in args]  # the one compiled signature
        if use_compiled(size):
            return self._compiled()(*arrays)
        out = self._py(*arrays)
        return np.asarray(out, dtype=float)[()] if isinstance(out, np.ndarray) else np.float64(out)


def elementwise(fn: Callable, nin: int, doc: str | None = None) -> Callable:
    """``fn`` (a :func:`kernel` of ``nin`` floats returning a float) over arrays that broadcast
    together, like a numpy ufunc; a numpy float for scalar arguments."""
    return _Elementwise(fn, nin, doc)
