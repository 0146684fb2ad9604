"""Fault matrix, case 5: the report's scientific content is reproducible and checkable.

Two report trees with the same tables and figures but different measured provenance (wall
times, memory, benchmark dates, mirror path, checkout folder) give the same content hashes and
digest, and, with ``SOURCE_DATE_EPOCH`` set, HTML that differs only in the measured part of the
Provenance section. A changed table changes the digest and its own line of the listing.
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from sim.reporting.provenance import collect_provenance, content_hashes, sha256_file
from sim.reporting.registry import report_inputs
from sim.reporting.render import render_report

REPO = Path(__file__).resolve().parents[1]


def _report_tests():
    spec = importlib.util.spec_from_file_location("_test_report", REPO / "tests" / "test_report.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def trees(tmp_path_factory: pytest.TempPathFactory):
    """Two report trees, identical content, different measured provenance."""
    tr = _report_tests()
    first = tmp_path_factory.mktemp("tree0")
    templates0, sections = tr.make_tree(first)  # one set of results, copied: same content
    out = []
    for i, (wall, mirror) in enumerate([("61.25", "/a/mirror"), ("75.00", "/elsewhere/mirror")]):
        root = first if i == 0 else tmp_path_factory.mktemp(f"tree{i}")
        if i:
            shutil.copytree(first, root, dirs_exist_ok=True)
        templates = root / templates0.relative_to(first)
        bench = root / tr.CONFIG["paths"]["logs"] / "benchmarks" / "data_prepare.tsv"
        bench.write_text(bench.read_text().replace("61.25", wall).replace("812.4", f"9{i}0.0"))
        os.utime(bench, (1_700_000_000 + 86400 * i,) * 2)
        manifest = root / tr.CONFIG["paths"]["raw"] / "MANIFEST.json"
        doc = json.loads(manifest.read_text())
        doc["mirror"] = mirror
        manifest.write_text(json.dumps(doc))
        out.append((root, templates, sections, manifest))
    return tr.CONFIG, out


def test_content_hashes_equal_while_the_measured_provenance_differs(trees):
    config, [(r0, _, _, m0), (r1, _, _, m1)] = trees
    inputs = report_inputs(config)
    p0 = collect_provenance(repo_root=r0, config=config, manifest=m0, inputs=inputs,
                            benchmark_dir=r0 / "logs" / "benchmarks")  # fmt: skip
    p1 = collect_provenance(repo_root=r1, config=config, manifest=m1, inputs=inputs,
                            benchmark_dir=r1 / "logs" / "benchmarks")  # fmt: skip
    assert p0["benchmarks"] != p1["benchmarks"]
    assert p0["dataset"]["extra"]["mirror"] != p1["dataset"]["extra"]["mirror"]
    assert p0["content"] == p1["content"]
    c = p0["content"]
    assert len(c["digest"]) == 64 and c["listing"].count("\n") == len(c["files"])
    names = [f["path"] for f in c["files"]]
    assert names == sorted(names) and "data/raw/MANIFEST.json" not in names
    assert "data/raw/flights.zip" in names  # the dataset, by the checksum the download verified
    kinds = {f["path"]: f["kind"] for f in c["files"]}
    assert kinds["results/exp2/table4.csv"] == "table"
    assert kinds["results/exp2/figures/figure2.png"] == "figure"
    assert kinds["results/exp2/figures/figure2.svg"] == "figure"


def test_a_changed_table_changes_the_digest_and_its_line(trees, tmp_path):
    config, [(r0, _, _, m0), _] = trees
    inputs = report_inputs(config)
    before = content_hashes(inputs, r0, m0)
    root = tmp_path / "changed"
    shutil.copytree(r0, root)
    table = root / "results" / "exp2" / "table4.csv"
    table.write_text(table.read_text().replace("paper", "Paper", 1))
    after = content_hashes(inputs, root, root / "data" / "raw" / "MANIFEST.json")
    assert after["digest"] != before["digest"]
    changed = set(after["listing"].splitlines()) ^ set(before["listing"].splitlines())
    assert {line.split("  ")[1] for line in changed} == {"results/exp2/table4.csv"}
    assert sha256_file(table) in after["listing"]


@pytest.mark.skipif(shutil.which("sha256sum") is None, reason="coreutils sha256sum not found")
def test_the_listing_checks_with_sha256sum(trees, tmp_path):
    config, [(r0, _, _, m0), _] = trees
    c = content_hashes(report_inputs(config), r0, m0)
    listing = "".join(ln + "\n" for ln in c["listing"].splitlines() if "data/raw/" not in ln)
    (tmp_path / "content.sha256").write_text(listing)
    res = subprocess.run(["sha256sum", "--quiet", "-c", str(tmp_path / "content.sha256")],
                         cwd=r0, capture_output=True, text=True)  # fmt: skip
    assert res.returncode == 0, res.stdout + res.stderr


def test_html_differs_only_in_the_measured_provenance(trees, monkeypatch):
    config, tree = trees
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1767225600")
    html = []
    for root, templates, sections, _ in tree:
        out = root / "out" / "s.html"  # the Provenance section is in the supplement
        render_report(config, root=root, html_out=root / "out" / "r.html", pdf_out=None,
                      supplement_html_out=out, templates=templates,
                      sections=sections)  # fmt: skip
        html.append(out.read_text())
    digests = [re.search(r'<code id="content-digest">([0-9a-f]{64})</code>', h) for h in html]
    assert all(digests) and digests[0][1] == digests[1][1]  # type: ignore[index]
    assert "SOURCE_DATE_EPOCH</code> (1767225600)" in html[0]
    # everything before the measured part of the Provenance section is byte-identical
    cut = [h.index("<h3>Data</h3>", h.index('id="content-digest"')) for h in html]
    assert html[0][: cut[0]] == html[1][: cut[1]]
    assert html[0] != html[1]  # the wall times and the mirror differ below
