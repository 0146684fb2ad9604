"""Fault matrix, case 1: every table that crosses a rule boundary has a declared schema, checked
where it is written and where it is read; a bad table gives one error naming the file, the
column and the rows, and nothing downstream is written.

The summary is prepared from the three fixture flights (tests/fixtures/rodrigues), then damaged
in a temporary copy; the rule scripts that read it are run on it as Snakemake would run them.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path
from types import ModuleType, SimpleNamespace

import numpy as np
import pandas as pd
import pytest
import yaml

from sim.data.download import fetch_dataset
from sim.data.prepare import PrepParams, load_summary, prepare_dataset, write_outputs
from sim.tables import (
    Column,
    TableError,
    TableSchema,
    read_table,
    schema_names,
    validate,
    write_table,
)

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "tests" / "fixtures" / "rodrigues"
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def prepared(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, pd.DataFrame]:
    out = tmp_path_factory.mktemp("faults")
    cfg = dict(CONFIG["dataset"], source="mirror", mirror=str(FIXTURES))
    fetch_dataset(out / "raw", cfg, env={})
    samples, summary = prepare_dataset(
        out / "raw/parameters.csv", out / "raw/flights.zip",
        PrepParams.from_config(CONFIG["data"]), progress=False,
    )  # fmt: skip
    write_outputs(samples, summary, out / "flights.parquet", out / "flight_summary.csv")
    return out / "flight_summary.csv", out / "flights.parquet", summary


def _damaged(tmp_path: Path, good: Path, edit) -> Path:
    lines = good.read_text().splitlines()
    path = tmp_path / "flight_summary.csv"
    path.write_text("\n".join(edit(lines)) + "\n")
    return path


def _blank_cells(lines: list[str], col: str, rows: list[int]) -> list[str]:
    header = lines[0].split(",")
    k = header.index(col)
    out = list(lines)
    for r in rows:
        cells = out[r + 1].split(",")
        cells[k] = ""
        out[r + 1] = ",".join(cells)
    return out


def test_every_schema_validates_and_the_written_summary_reads_back(prepared):
    summary_csv, parquet, summary = prepared
    assert {"flight_summary", "flights", "empirical_floor_flights", "exp23_points"} <= set(
        schema_names()
    )
    back = load_summary(summary_csv)
    assert back["flight"].tolist() == summary["flight"].tolist()
    assert back["qc_flags"].map(type).eq(str).all() and back["speed_ms"].dtype == np.int64
    assert len(read_table(parquet, "flights", columns=["flight", "t_s", "phase"])) > 100


@pytest.mark.parametrize("column", ["energy_wh", "speed_ms", "payload_g", "route", "kind"])
def test_nan_in_a_required_column_names_file_column_lines_and_flights(prepared, tmp_path, column):
    good, _, summary = prepared
    bad = _damaged(tmp_path, good, lambda ls: _blank_cells(ls, column, [0, 2]))
    with pytest.raises(TableError) as err:
        load_summary(bad)
    msg = str(err.value)
    flights = summary["flight"].tolist()
    assert str(bad) in msg and "(table flight_summary)" in msg
    assert f"column {column!r}: 2 empty value(s) (NaN) at lines 2, 4" in msg
    assert f"(flight {flights[0]}, {flights[2]})" in msg


def test_a_blank_row_is_named_as_such(prepared, tmp_path):
    good, _, _ = prepared
    n = len(good.read_text().splitlines()[0].split(","))
    bad = _damaged(tmp_path, good, lambda ls: [*ls[:2], "," * (n - 1), *ls[2:]])
    with pytest.raises(TableError) as err:
        load_summary(bad)
    # one line for the blank row (issue 26.9: it was one per column, 37 lines)
    assert str(err.value).endswith(
        "(table flight_summary): 1 blank row (every cell empty) at line 3"
    )


def test_a_removed_column_is_named(prepared, tmp_path):
    good, _, _ = prepared
    frame = pd.read_csv(good).drop(columns=["energy_wh"])
    bad = tmp_path / "flight_summary.csv"
    frame.to_csv(bad, index=False)
    with pytest.raises(TableError, match=r"flight_summary\.csv \(table flight_summary\): "
                       r"missing column 'energy_wh'"):  # fmt: skip
        load_summary(bad)


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("abc", r"column 'energy_wh': 1 value\(s\) not of type float \(e\.g\. 'abc'\) at line 3"),
        ("1e6", r"column 'energy_wh': 1 value\(s\) outside \[-5, 500\] \(e\.g\. 1000000\)"),
    ],
)
def test_wrong_type_or_out_of_range_values_are_named(prepared, tmp_path, value, message):
    good, _, _ = prepared
    frame = pd.read_csv(good, dtype={"energy_wh": str})
    frame.loc[1, "energy_wh"] = value
    bad = tmp_path / "flight_summary.csv"
    frame.to_csv(bad, index=False)
    with pytest.raises(TableError, match=message):
        load_summary(bad)


def test_unknown_kind_and_duplicate_flight_are_named(prepared, tmp_path):
    good, _, _ = prepared
    frame = pd.read_csv(good)
    frame.loc[0, "kind"] = "rout"
    frame.loc[2, "flight"] = frame.loc[1, "flight"]
    bad = tmp_path / "flight_summary.csv"
    frame.to_csv(bad, index=False)
    with pytest.raises(TableError) as err:
        load_summary(bad)
    msg = str(err.value)
    assert "2 problems" in msg and "not among ['route', 'hover', 'ground'] (e.g. 'rout')" in msg
    assert "column 'flight': duplicated values at lines 3, 4" in msg


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "file is empty"),
        (b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe\x00binary", "not a text CSV file"),
        (b'flight,route\n1,"R1\n', "cannot parse as CSV"),
    ],
)
def test_unreadable_files_are_named(tmp_path, content, message):
    bad = tmp_path / "flight_summary.csv"
    bad.write_bytes(content)
    with pytest.raises(
        TableError, match=rf"flight_summary\.csv \(table flight_summary\): {message}"
    ):
        load_summary(bad)


def test_a_phase_sum_that_does_not_add_up_is_named(prepared, tmp_path):
    good, _, summary = prepared
    frame = pd.read_csv(good)
    frame.loc[0, "cruise_energy_wh"] += 1.0
    bad = tmp_path / "flight_summary.csv"
    frame.to_csv(bad, index=False)
    with pytest.raises(TableError, match=rf"phase energies must add up to energy_wh: violated at "
                       rf"line 2 \(flight {summary['flight'].iloc[0]}\)"):  # fmt: skip
        load_summary(bad)


def test_writing_a_bad_table_refuses_and_keeps_the_previous_file(prepared, tmp_path):
    _, _, summary = prepared
    target = tmp_path / "flight_summary.csv"
    target.write_text("previous verified content\n")
    bad = summary.copy()
    bad.loc[1, "energy_wh"] = math.nan
    with pytest.raises(TableError, match=r"refusing to write .*flight_summary\.csv \(table "
                       r"flight_summary\): column 'energy_wh': 1 empty value"):  # fmt: skip
        write_table(bad, target, "flight_summary")
    assert target.read_text() == "previous verified content\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["flight_summary.csv"]


def test_parquet_missing_column_and_nan_are_named(prepared, tmp_path):
    _, parquet, _ = prepared
    frame = pd.read_parquet(parquet)
    frame.loc[5, "power_w"] = math.nan
    bad = tmp_path / "flights.parquet"
    frame.drop(columns=["leg"]).to_parquet(bad)
    with pytest.raises(TableError, match=r"missing column 'leg'"):
        read_table(bad, "flights", columns=["flight", "leg"])
    with pytest.raises(TableError, match=r"column 'power_w': 1 empty value\(s\) \(NaN\) at row 6 "
                       r"\(flight \d+\)"):  # fmt: skip
        read_table(bad, "flights", columns=["flight", "power_w"])


def test_schema_nullable_and_extra_columns():
    sch = TableSchema("t", "test", (Column("a", "int"), Column("b", "str", nullable=True)),
                      extra_columns=False)  # fmt: skip
    out = validate(pd.DataFrame({"a": [1.0, 2.0], "b": [None, "x"]}), sch)
    assert out["a"].dtype == np.int64 and out["b"].tolist() == ["", "x"]
    with pytest.raises(TableError, match=r"column 'a': 1 value\(s\) not of type int"):
        validate(pd.DataFrame({"a": [1.5, 2.0], "b": ["", ""]}), sch)
    with pytest.raises(TableError, match=r"undeclared column\(s\) 'c'"):
        validate(pd.DataFrame({"a": [1], "b": ["x"], "c": [0]}), sch)


# ----- the rule scripts that read the summary --------------------------------------------------


def _script(name: str) -> ModuleType:
    path = ROOT / "workflow" / "scripts" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"_script_{name}", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _ns(**kw: object) -> SimpleNamespace:
    return SimpleNamespace(**kw)


def _bad_summary(prepared, tmp_path: Path) -> Path:
    good, _, _ = prepared
    return _damaged(tmp_path, good, lambda ls: _blank_cells(ls, "energy_wh", [1]))


def test_empirical_floor_rule_stops_with_the_table_error(prepared, tmp_path):
    out = tmp_path / "out"
    smk = _ns(
        input=_ns(summary=str(_bad_summary(prepared, tmp_path))),
        output=_ns(json=str(out / "floor.json"), flights=str(out / "floor.csv")),
        params=_ns(floor=CONFIG["data"]["floor"]),
        log=[str(tmp_path / "floor.log")],
    )
    with pytest.raises(
        TableError, match=r"column 'energy_wh': 1 empty value\(s\) \(NaN\) at line 3"
    ):
        _script("empirical_floor").main(smk)
    assert not out.exists()  # before: finished silently with fewer flights and another MAPE


def test_data_figures_rule_stops_with_the_table_error(prepared, tmp_path):
    _, parquet, _ = prepared
    out = tmp_path / "fig"
    keys = ("energy", "series", "map")
    outputs = {f"{k}_{ext}": str(out / f"{k}.{ext}") for k in keys for ext in ("png", "svg")}
    smk = _ns(
        input=_ns(summary=str(_bad_summary(prepared, tmp_path)), samples=str(parquet)),
        output=_ns(**outputs),
        params=_ns(data=CONFIG["data"], dpi=CONFIG["figures"]["dpi"]),
        log=[str(tmp_path / "fig.log")],
    )
    with pytest.raises(TableError, match=r"column 'energy_wh'"):
        _script("data_figures").main(smk)
    assert not out.exists()  # before: cannot convert float NaN to integer


def test_exp1_folds_rule_stops_with_the_table_error(prepared, tmp_path):
    good, _, _ = prepared
    bad = _damaged(tmp_path, good, lambda ls: _blank_cells(ls, "route", [0]))
    smk = _ns(
        input=_ns(summary=str(bad)),
        output=_ns(folds=str(tmp_path / "out" / "folds.csv")),
        params=_ns(exp1=CONFIG["exp1"], exclude_flags=CONFIG["data"]["floor"]["exclude_flags"]),
        log=[str(tmp_path / "folds.log")],
    )
    with pytest.raises(TableError, match=r"column 'route': 1 empty value\(s\) \(NaN\) at line 2"):
        _script("exp1_folds").main(smk)  # before: expected str instance, float found
    assert not (tmp_path / "out").exists()
