"""Supplement: provenance — code version, content hashes, dataset checksums, seeds, timing,
machine, software and the resolved configuration."""

from __future__ import annotations

import os
from typing import Any

from sim.reporting.formatting import Column, fixed, integer
from sim.reporting.provenance import collect_provenance
from sim.reporting.registry import BuildContext, Section, report_inputs
from sim.reporting.render import quoted_paths

MAX_LISTED_CHANGES = 15  # modified files listed by name; the rest are counted
HASH_SHOWN = 12  # leading hex digits of a hash shown in a table cell; the full value is noted
REPORT_RULE = "report"  # workflow/rules/report.smk
CONTENT_FILE = "content.sha256"  # beside the report: the listing of the content hashes


def _inputs(config: dict[str, Any]) -> dict[str, str]:
    return {"manifest": f"{config['paths']['raw']}/MANIFEST.json"}


def build(ctx: BuildContext) -> dict[str, Any]:
    """Collect provenance and lay it out as tables."""
    prov = collect_provenance(
        repo_root=ctx.root,
        config=ctx.config,
        manifest=ctx.path("manifest"),
        benchmark_dir=ctx.root / ctx.config["paths"]["logs"] / "benchmarks",
        inputs={**report_inputs(ctx.config), **quoted_paths(ctx.config)},
    )
    content_table = ctx.table(
        "tab:s-content-hashes",
        [
            Column("path", "File", numeric=False, fmt=breakable_path, css_class="path"),
            Column("kind", "Kind", numeric=False),
            Column("sha256", "SHA-256", numeric=False, css_class="hash"),
        ],
        prov["content"]["files"],
        css_class="small fullwidth",
        source=f"results/report/{CONTENT_FILE}",
    )
    ctx.set_meta("git", prov["git"])
    ctx.set_meta("generated_utc", prov["generated_utc"].replace("T", " ").replace("+00:00", " UTC"))
    files = prov["dataset"]["files"]
    dataset_table = ctx.table(
        "tab:s-dataset-files",
        [
            Column("name", "File", numeric=False, css_class="code"),
            Column("size_mb", "Size", "MB", fixed(2)),
            Column("md5", "MD5", numeric=False, fmt=short_hash, css_class="hash"),
            Column("sha256", "SHA-256", numeric=False, fmt=short_hash, css_class="hash"),
        ],
        [
            {
                "name": f["name"],
                "size_mb": (f["size_bytes"] or float("nan")) / 1e6,
                "md5": f["md5"] or "–",
                "sha256": f["sha256"] or "–",
            }
            for f in files
        ],
        mono_notes=[
            f"{f['name']} {algo}: {f[key]}"
            for f in files
            for algo, key in (("MD5", "md5"), ("SHA-256", "sha256"))
            if f[key]
        ],
    )
    # the report's own benchmark file is from its previous run (this one is still going)
    prov["benchmarks"] = [b for b in prov["benchmarks"] if b["rule"] != REPORT_RULE]
    bench_table = None
    per_rule = _per_rule(prov["benchmarks"])
    if per_rule:
        bench_table = ctx.table(
            "tab:s-benchmarks",
            [
                Column("rule", "Rule", numeric=False, css_class="code"),
                Column("jobs", "Jobs", "", integer),
                Column("recorded_utc", "Latest (UTC)", numeric=False),
                Column("wall_s", "Wall time", "s", fixed(1)),
                Column("max_job_s", "Longest job", "s", fixed(1)),
                Column("max_rss_mib", "Peak RSS", "MiB", fixed(0)),
            ],
            per_rule,
        )
    m = prov["machine"]
    machine_table = ctx.table(
        "tab:s-machine",
        [Column("key", "Property", numeric=False), Column("value", "Value", numeric=False)],
        [
            {"key": "CPU", "value": m["cpu_model"]},
            {"key": "Logical CPUs", "value": integer(m["cpu_count"])},
            {"key": "RAM", "value": f"{fixed(1)(m['ram_gib'])} GiB"},
            {"key": "Operating system", "value": m["os"]},
            {"key": "Kernel", "value": m["kernel"]},
            {"key": "Architecture", "value": m["arch"]},
            {"key": "Python", "value": m["python"]},
        ],
    )
    packages_table = ctx.table(
        "tab:s-packages",
        [
            Column("package", "Package", numeric=False),
            Column("version", "Installed", numeric=False),
            Column("required", "Required", numeric=False),
        ],
        prov["packages"],
    )
    git = prov["git"]
    changes = git.get("modified", []) if git.get("available") else []
    return {
        "prov": prov,
        "git": git,
        "listed_changes": changes[:MAX_LISTED_CHANGES],
        "unlisted_changes": max(len(changes) - MAX_LISTED_CHANGES, 0),
        "dataset_table": dataset_table,
        "content_table": content_table,
        "bench_table": bench_table,
        "machine_table": machine_table,
        "packages_table": packages_table,
        "total_wall_s": sum(b["wall_s"] for b in prov["benchmarks"]),
        "sde": os.environ.get("SOURCE_DATE_EPOCH"),
    }


def breakable_path(value: Any) -> str:
    """A file path that may wrap after its slashes (zero-width spaces), never inside a name."""
    return str(value).replace("/", "/\u200b")


def short_hash(value: Any) -> str:
    """The first :data:`HASH_SHOWN` hex digits of a hash and an ellipsis (the cell must not wrap
    mid-string; the full value is printed under the table)."""
    text = str(value)
    return text if len(text) <= HASH_SHOWN else text[:HASH_SHOWN] + "…"


def _per_rule(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Benchmark rows of the jobs of one rule combined: summed and longest wall time."""
    out: dict[str, dict[str, Any]] = {}
    for b in rows:
        r = out.setdefault(
            b["rule"],
            {"rule": b["rule"], "jobs": 0, "recorded_utc": "", "wall_s": 0.0,
             "max_job_s": 0.0, "max_rss_mib": float("nan")},
        )  # fmt: skip
        r["jobs"] += 1
        r["recorded_utc"] = max(r["recorded_utc"], b["recorded_utc"])
        r["wall_s"] += b["wall_s"]
        r["max_job_s"] = max(r["max_job_s"], b["wall_s"])
        rss = b["max_rss_mib"]
        if rss == rss and not rss <= r["max_rss_mib"]:
            r["max_rss_mib"] = rss
    return [out[k] for k in sorted(out)]


SECTION = Section(
    key="s_provenance",
    title="Provenance",
    order=90,
    template="supplement/provenance.html.j2",
    build=build,
    inputs=_inputs,
    document="supplement",
)
