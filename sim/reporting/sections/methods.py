"""Methods: the data, the simulator, the calibration, the transfer and the evidence classes.

Tables: the calibrated parameters (bounds, priors, fold fits, the all-flights fit with its SEs),
the vehicles of Experiments 2-3 under both parameter sets, the validated envelope.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from sim.reporting.formatting import MISSING, Column, fixed, num
from sim.reporting.registry import BuildContext, Section
from sim.reporting.sections._shared import PAPER_PLATFORMS, SETS, fnum, range_cell, results_path

#: calibrated parameters: key -> (symbol, unit, decimals)
PARAMS: dict[str, tuple[str, str, int]] = {
    "rotor_factor": ("f_r", "", 3),
    "rotor_drag_coefficient": ("c", "", 2),
    "drag_area_m2": ("C_D A", "m²", 3),
    "package_drag_area_m2": ("ΔC_D A", "m²", 4),
    "avionics_power_w": ("P_av", "W", 1),
    "interference": ("s", "", 2),
}
#: bounds key of each parameter in config exp1.fit.bounds (the rotor factor's come from the FM)
BOUNDS_KEY = {"interference": {"advance_ratio": "induced_mu_slope", "wake": "wake_interference"}}


def _inputs(config: Mapping[str, Any]) -> dict[str, str]:
    return {
        "fits": results_path(config, "exp1/fit_parameters.csv"),
        "variants": results_path(config, "exp1/physics_variants.csv"),
        "envelope": results_path(config, "exp1/envelope.csv"),
        "vehicles": results_path(config, "exp2/vehicles.csv"),
    }


def _bounds(cfg: Mapping[str, Any], key: str, physics: str) -> str:
    fit = cfg["fit"]
    if key == "rotor_factor":
        lo, hi = (float(x) for x in fit["figure_of_merit"])
        return f"FM {num(lo, 2)}–{num(hi, 2)}"
    bkey = BOUNDS_KEY.get(key, {}).get(physics, key)
    b = fit["bounds"].get(bkey)
    return range_cell(b[0], b[1], PARAMS[key][2]) if b else MISSING


def _calibration_table(ctx: BuildContext) -> Any:
    fits = ctx.csv("fits", ("fold", *PARAMS)).assign(fold=lambda d: d["fold"].astype(str))
    fits = fits.set_index("fold")
    variants = ctx.csv("variants", ("variant", *PARAMS))
    cfg = ctx.config["exp1"]
    physics = str(cfg["fit"]["physics"])
    allf = variants[variants["variant"].astype(str) == physics].iloc[0]
    priors = cfg["fit"].get("priors") or {}
    rows = []
    for key, (sym, unit, dec) in PARAMS.items():
        se = fnum(allf.get(f"se_{key}"))
        at_bound = key in str(allf.get("fit_at_bound", "")).split(";")
        pr = priors.get(key)
        rows.append({
            "name": ctx.labels.name("parameter", key),
            "symbol": sym,
            "unit": unit,
            "bounds": _bounds(cfg, key, physics),
            "prior": f"{num(pr[0], dec)} ± {num(pr[1], dec)}" if pr else MISSING,
            "folds": (fits.loc["mean", key], fits.loc["sd", key]),
            "all": num(allf[key], dec) + (" (at bound)" if at_bound else ""),
            "se": MISSING if at_bound else num(se, dec + 1),
            "_dec": dec,
        })  # fmt: skip

    for r in rows:
        d = r.pop("_dec")
        r["folds"] = f"{num(r['folds'][0], d)} ± {num(r['folds'][1], d)}"
    return ctx.table(
        "tab:calibration",
        [
            Column("name", "Parameter", numeric=False),
            Column("symbol", "Symbol", numeric=False),
            Column("unit", "Unit", numeric=False),
            Column("bounds", "Range", numeric=False),
            Column("prior", "Prior", numeric=False),
            Column("folds", "Training folds", group="Fitted", fmt=str),
            Column("all", "All flights", group="Fitted", fmt=str),
            Column("se", "SE", group="Fitted", fmt=str),
        ],
        rows,
        css_class="small",
        source="results/exp1/fit_parameters.csv, physics_variants.csv; config exp1.fit",
    )


def _vehicle_table(ctx: BuildContext) -> Any:
    veh = ctx.csv("vehicles", ("platform", "parameter_set", "payload_kg", "v_max_ms"))
    rows = []
    for p in (*PAPER_PLATFORMS, *sorted(set(veh["platform"]) - set(PAPER_PLATFORMS))):
        for ps in SETS:
            g = veh[(veh["platform"] == p) & (veh["parameter_set"] == ps)]
            if g.empty:
                continue
            first = g.iloc[0]
            rows.append({
                "platform": ctx.labels.name("platform", p),
                "set": ctx.labels.short("parameter_set", ps),
                "mass": first["mass_kg"],
                "payloads": range_cell(g["payload_kg"].min(), g["payload_kg"].max(), 2),
                "dl": range_cell(g["disc_loading_n_m2"].min(), g["disc_loading_n_m2"].max(), 0),
                "cda": first["drag_area_m2"],
                "fm": range_cell(g["figure_of_merit"].min(), g["figure_of_merit"].max(), 2),
                "c": first["rotor_drag_coefficient"],
                "vmax": range_cell(g["v_max_ms"].min(), g["v_max_ms"].max(), 1),
            })  # fmt: skip
    return ctx.table(
        "tab:vehicles",
        [
            Column("platform", "Platform", numeric=False),
            Column("set", "Parameter set", numeric=False),
            Column("mass", "Mass", "kg", fixed(2)),
            Column("payloads", "Payloads", "kg", fmt=str),
            Column("dl", "Disc loading", "N/m²", fmt=str),
            Column("cda", "Body C_D A", "m²", fixed(3)),
            Column("fm", "Hover FM", fmt=str),
            Column("c", "Rotor drag c", fmt=fixed(2)),
            Column("vmax", "Max. level airspeed", "m/s", fmt=str),
        ],
        rows,
        css_class="small",
        source="results/exp2/vehicles.csv",
    )


def _envelope_table(ctx: BuildContext) -> Any:
    env = ctx.csv("envelope", ("quantity", "min", "max", "n", "description"))
    decimals = {"airspeed_ms": 1, "advance_ratio": 3, "disc_loading_n_m2": 0,
                "hover_thrust_share": 2, "payload_fraction": 3, "wind_ms": 1}  # fmt: skip
    rows = [
        {
            "quantity": ctx.labels.name("quantity", r["quantity"]),
            "unit": ctx.labels.entry("quantity", r["quantity"]).get("unit", ""),
            "range": range_cell(r["min"], r["max"], decimals.get(r["quantity"], 3)),
            "over": r["description"],
            "n": r["n"],
        }
        for r in env.to_dict("records")
    ]
    return ctx.table(
        "tab:envelope",
        [
            Column("quantity", "Quantity", numeric=False),
            Column("unit", "Unit", numeric=False),
            Column("range", "Range", fmt=str),
            Column("over", "Over", numeric=False),
            Column("n", "n", fmt=lambda v: num(v, 0)),
        ],
        rows,
        css_class="small",
        source="results/exp1/envelope.csv",
    )


def build(ctx: BuildContext) -> dict[str, Any]:
    """The Methods' three tables."""
    return {
        "calibration_table": _calibration_table(ctx),
        "vehicle_table": _vehicle_table(ctx),
        "envelope_table": _envelope_table(ctx),
        "fit_cfg": ctx.config["exp1"]["fit"],
    }


SECTION = Section(
    key="methods",
    title="Methods",
    order=20,
    template="main/methods.html.j2",
    build=build,
    inputs=_inputs,
)
