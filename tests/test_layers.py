"""The library's layers hold: no module of ``sim/`` imports from a later layer.

The order is the one README.md (section Architecture) states: physics, vehicle, flight, then
the models, the dataset, the log adapters and the statistics, then the experiments, the
planner, the log calibration and the report. The imports are read with :mod:`ast` (nothing is
imported), at module level and inside functions alike (a local import is still a dependency).
A module may import from its own layer or an earlier one.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SIM = ROOT / "sim"

#: Layer of each unit, lowest first. A unit is a module or package of ``sim`` given by its
#: dotted prefix; the longest matching prefix wins. Layer 0: the small shared modules every
#: layer may use (they import only each other).
LAYERS: dict[str, int] = {
    "sim": 0,
    "sim.io": 0,
    "sim.infiles": 0,
    "sim.yamlio": 0,
    "sim.phases": 0,
    "sim.parallel": 0,
    "sim.plot_style": 0,
    "sim.workflow_state": 0,
    "sim.physics": 1,
    "sim.vehicle": 2,
    "sim.flight": 3,
    "sim.models": 4,
    "sim.data": 4,
    "sim.logs": 4,
    "sim.analysis": 4,
    "sim.tables": 4,  # table schemas; sim.tables.exp23 names sim.flight's ExitStatus
    "sim.quoting": 4,
    "sim.experiments": 5,
    "sim.planner": 5,
    "sim.cli": 5,
    "sim.logs.calibrate": 5,
    "sim.logs.cli": 5,
    "sim.logs.report": 5,
    "sim.reporting": 5,
    "sim.config_checks": 5,
    "sim.bench": 5,
}

#: Known violations, each (importing module, imported module). Issue 24 item 5: the physics
#: functions take the platform's spec dataclasses; moving those to a module physics can import
#: needs sim/physics/power_chain.py and quasi_steady.py to change, which were being rewritten
#: for the closed loop's speed at the same time. Remove an entry when its import goes.
KNOWN_EXCEPTIONS: frozenset[tuple[str, str]] = frozenset(
    {
        ("sim.physics.battery", "sim.vehicle.spec"),
        ("sim.physics.power_chain", "sim.vehicle.spec"),
        ("sim.physics.powertrain", "sim.vehicle.spec"),
        ("sim.physics.quasi_steady", "sim.vehicle.spec"),
    }
)


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)


def _layer(module: str) -> int:
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        prefix = ".".join(parts[:n])
        if prefix in LAYERS:
            return LAYERS[prefix]
    raise KeyError(module)


def _imports(source: str, module: str, is_package: bool = False) -> set[str]:
    """Modules of ``sim`` that ``source`` (the text of ``module``) imports; ``from sim import x``
    counts as ``sim.x``, relative imports are resolved against the module's package."""
    package = module if is_package else module.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(source, module)):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                up = parts[: len(parts) - node.level + 1]
                base = ".".join([*up, base] if base else up)
            if base == "sim":
                out.update(f"sim.{a.name}" for a in node.names)
            else:
                out.add(base)
    return {m for m in out if m == "sim" or m.startswith("sim.")}


def _edges() -> list[tuple[str, str]]:
    return [
        (_module_name(path), target)
        for path in sorted(SIM.rglob("*.py"))
        for target in sorted(
            _imports(path.read_text(encoding="utf-8"), _module_name(path), path.stem == "__init__")
        )
    ]


def test_every_module_has_a_layer() -> None:
    missing = sorted({m for edge in _edges() for m in edge if not _has_layer(m)})
    missing += sorted(_module_name(p) for p in SIM.rglob("*.py") if not _has_layer(_module_name(p)))
    assert not missing, f"modules without a layer in LAYERS: {sorted(set(missing))}"


def _has_layer(module: str) -> bool:
    try:
        _layer(module)
    except KeyError:
        return False
    return True


def _violations(edges: list[tuple[str, str]]) -> list[str]:
    return [
        f"{src} (layer {_layer(src)}) imports {dst} (layer {_layer(dst)})"
        for src, dst in edges
        if _layer(dst) > _layer(src) and (src, dst) not in KNOWN_EXCEPTIONS
    ]


def test_no_module_imports_a_later_layer() -> None:
    bad = _violations(_edges())
    assert not bad, "layer order broken (README.md, Architecture):\n" + "\n".join(bad)


def test_known_exceptions_are_still_real() -> None:
    """An exception whose import has gone must leave the list, so the list stays the truth."""
    stale = sorted(KNOWN_EXCEPTIONS - set(_edges()))
    assert not stale, f"no longer imported, remove from KNOWN_EXCEPTIONS: {stale}"


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("from sim.vehicle.spec import PlatformSpec\n", {"sim.vehicle.spec"}),
        ("def f():\n    from sim import planner\n", {"sim.planner"}),
        ("import sim.flight.runner as r\nimport numpy\n", {"sim.flight.runner"}),
        ("from .aero import x\n", {"sim.physics.aero"}),
    ],
)
def test_import_reader(source: str, expected: set[str]) -> None:
    """The reader sees module-level, local, aliased and relative imports (and only sim's)."""
    assert _imports(source, "sim.physics.probe") == expected


def test_a_later_import_is_caught() -> None:
    """The check is not vacuous: upward imports are reported, the listed exceptions and
    imports from earlier layers or the shared modules are not."""
    assert _violations([("sim.physics.aero", "sim.flight.runner")]) == [
        "sim.physics.aero (layer 1) imports sim.flight.runner (layer 3)"
    ]
    assert _violations([("sim.physics.atmosphere", "sim.vehicle.spec")])
    assert _violations([("sim.logs.clean", "sim.logs.calibrate")])
    assert not _violations([("sim.physics.battery", "sim.vehicle.spec")])
    assert not _violations([("sim.flight.trajectory", "sim.phases"), ("sim.cli", "sim.planner")])
