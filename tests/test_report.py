"""Tests of the report machinery (sim.reporting, report/ templates, rule report's script).

The report is rendered once per module from a miniature project tree (tests/fixtures/report/, with
figures generated here) plus a test-only section that exercises figures and cross-references. The
HTML is opened in headless Chromium through the DevTools protocol (console errors, image loading,
screenshot); the PDF is read back with pypdf.
"""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
import pandas as pd
import pytest
import yaml

matplotlib.use("Agg")
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
from websockets.sync.client import connect

from sim.reporting import formatting as f
from sim.reporting.inputs import ReportInputError, png_info, read_csv, read_json
from sim.reporting.provenance import (
    benchmarks,
    dataset_manifest,
    find_seeds,
    generation_time,
    git_info,
    machine_info,
    package_versions,
)
from sim.reporting.registry import (
    BuildContext,
    RegistryError,
    Section,
    discover_sections,
    report_inputs,
)
from sim.reporting.render import render_report

REPO = Path(__file__).resolve().parents[1]
FIXTURE = REPO / "tests" / "fixtures" / "report"
CONFIG = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
FIG_DPI = 250  # > report.min_png_dpi at the printed width
FIG_SIZE_IN = (6.8, 3.0)
A4_PT = (595.28, 841.89)  # ISO 216 A4 in PostScript points
SECTION_TITLES = (
    "Abstract",
    "Introduction",
    "Methods",
    "Experiment 1: validation against the real flights",
    "Experiment 2: the optimal cruise speed",
    "Experiment 3: wind, temperature and humidity",
    "Discussion: the paper's claims",
    "Limitations",
    "Conclusions",
    "Glossary",
    "References",
)
SUPPLEMENT_TITLES = (
    "The flights",
    "Experiment 1 in detail",
    "The paper's equations against the paper's numbers",
    "Experiment 2 in detail",
    "Experiment 3 in detail",
    "Provenance",
)


def _save_figure(stem: Path, seed: int) -> None:
    """A small line plot saved as <stem>.svg and <stem>.png."""
    rng = np.random.default_rng(seed)
    fig, ax = plt.subplots(figsize=FIG_SIZE_IN)
    x = np.linspace(0.0, 10.0, 50)
    ax.plot(x, np.cumsum(rng.normal(size=x.size)))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("power (W)")
    fig.tight_layout()
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(stem.with_suffix(".svg"))
    fig.savefig(stem.with_suffix(".png"), dpi=FIG_DPI)
    plt.close(fig)


TEST_TEMPLATE = """{% import "macros.html.j2" as m %}
<p>The test table ({{ ref("tab:test") }}) and figure ({{ ref("fig:test") }}); the test value is
{{ q("data.n.flights") }}.</p>
{% set cap %}Test values.{% endset %}{{ m.table(table, cap) }}
{% set cap %}A test plot of power against time.{% endset %}{{ m.figure(fig, medium, cap) }}
"""


def _test_section() -> Section:
    def build(ctx: BuildContext) -> dict[str, Any]:
        df = ctx.csv("values", ["name", "value"])
        table = ctx.table(
            "tab:test",
            [f.Column("name", "Name", numeric=False), f.Column("value", "Value", "W", f.fixed(2))],
            df.to_dict("records"),
        )
        fig = ctx.figure("fig:test", "plot")
        return {"table": table, "fig": fig}

    return Section(
        key="zz_test",
        title="Test section",
        order=95,
        template="main/zz_test.html.j2",
        build=build,
        inputs=lambda cfg: {
            "values": f"{cfg['paths']['results']}/test/values.csv",
            "plot.svg": f"{cfg['paths']['results']}/test/plot.svg",
            "plot.png": f"{cfg['paths']['results']}/test/plot.png",
        },
    )


def _declared_figures(document: str | None = None) -> list[str]:
    """Stems of every figure the registered sections (of ``document``) declare (``*.svg``)."""
    stems = []
    for section in discover_sections():
        if document is not None and section.document != document:
            continue
        for name, path in section.input_paths(CONFIG).items():
            if name.endswith(".svg"):
                stems.append(path.removesuffix(".svg"))
    return stems


def _n_figures(document: str = "main") -> int:
    """Figures of a document (the main one holds the test section's too)."""
    return (1 if document == "main" else 0) + len(_declared_figures(document))


def make_tree(root: Path) -> tuple[Path, list[Section]]:
    """Copy the fixture tree and the templates to ``root``; generate every declared figure."""
    shutil.copytree(FIXTURE, root, dirs_exist_ok=True)
    paper_values = root / "workflow" / "resources" / "paper_values.yaml"
    paper_values.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy(REPO / "workflow" / "resources" / "paper_values.yaml", paper_values)
    templates = root / "report"
    shutil.copytree(REPO / "report", templates)
    (templates / "main" / "zz_test.html.j2").write_text(TEST_TEMPLATE)
    results = root / CONFIG["paths"]["results"]
    for i, stem in enumerate(_declared_figures()):
        _save_figure(root / stem, seed=i)
    _save_figure(results / "test" / "plot", seed=99)
    pd.DataFrame({"name": ["alpha", "beta"], "value": [12.345, -6.5]}).to_csv(
        results / "test" / "values.csv", index=False
    )
    bench = root / CONFIG["paths"]["logs"] / "benchmarks"
    bench.mkdir(parents=True)
    (bench / "report.tsv").write_text("s\tmax_rss\n999.5\t1\n")
    (bench / "data_prepare.tsv").write_text(
        "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
        "61.25\t0:01:01\t812.4\t900\t800\t805\t10\t20\t95\t58\n"
    )
    return templates, [*discover_sections(), _test_section()]


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    root = tmp_path_factory.mktemp("report_tree")
    templates, sections = make_tree(root)
    out = root / "results" / "report"
    res = render_report(
        CONFIG,
        root=root,
        html_out=out / "report.html",
        pdf_out=out / "report.pdf",
        supplement_html_out=out / "supplement.html",
        supplement_pdf_out=out / "supplement.pdf",
        templates=templates,
        sections=sections,
    )
    return {"root": root, "templates": templates, "sections": sections, "result": res}


def _pdf_text(path: Path) -> tuple[str, int, tuple[float, float]]:
    from pypdf import PdfReader

    reader = PdfReader(str(path))
    text = "\n".join(page.extract_text() or "" for page in reader.pages)
    box = reader.pages[0].mediabox
    return text, len(reader.pages), (float(box.width), float(box.height))


def _squash(text: str) -> str:
    """Remove whitespace and soft hyphens that text extraction puts into wrapped cells."""
    return re.sub(r"[\s\u00ad\u2010]+", "", text)


# ---------------------------------------------------------------------------------------------
# rendering


def test_outputs_written(rendered: dict[str, Any]) -> None:
    res = rendered["result"]
    assert res.html.stat().st_size > 10_000 and res.supplement_html.stat().st_size > 10_000
    for pdf in (res.pdf, res.supplement_pdf):
        assert pdf is not None and pdf.read_bytes().startswith(b"%PDF")
    assert res.sections == [s.key for s in rendered["sections"]]
    assert res.n_figures == _n_figures("main") + _n_figures("supplement")
    assert not list(res.html.parent.glob("*.tmp"))


def test_main_report_at_most_20_pages(rendered: dict[str, Any]) -> None:
    _, n_pages, _ = _pdf_text(rendered["result"].pdf)
    assert n_pages <= 20


def test_pdf_sections_and_page_geometry(rendered: dict[str, Any]) -> None:
    for pdf, titles in ((rendered["result"].pdf, SECTION_TITLES),
                        (rendered["result"].supplement_pdf, SUPPLEMENT_TITLES)):  # fmt: skip
        text, n_pages, size = _pdf_text(pdf)
        assert n_pages >= 2
        assert size == pytest.approx(A4_PT, abs=0.5)
        for title in titles:
            assert re.search(rf"^(\d+\s+)?{re.escape(title)}\s*$", text, re.MULTILINE), title
        assert f"Page 1 of {n_pages}" in text


def test_pdf_contains_table_values_from_inputs(rendered: dict[str, Any]) -> None:
    text, _, _ = _pdf_text(rendered["result"].supplement_pdf)
    flat = _squash(text)
    kinds = pd.read_csv(FIXTURE / "results" / "data" / "flight_kinds.csv")
    for r in kinds.itertuples():
        assert re.search(rf"^{r.kind}\s+{r.flights}\b", text, re.I | re.M), r.kind
    groups = pd.read_csv(FIXTURE / "results" / "data" / "energy_groups.csv")
    cell = f.mean_sd(1)
    for r in groups.head(5).itertuples():
        row = " ".join([f.num(r.payload_g, 0), f.num(r.speed_ms, 0), f.num(r.altitude_m, 0),
                        f.integer(r.n), cell((r.energy_mean_wh, r.energy_sd_wh))])  # fmt: skip
        assert row in text, f"group row {row!r} not in the supplement"
    manifest = json.loads((FIXTURE / "data" / "raw" / "MANIFEST.json").read_text())
    for entry in manifest["files"].values():
        assert entry["sha256"] in flat and entry["md5"] in flat
    main, _, _ = _pdf_text(rendered["result"].pdf)
    # the test section: a negative number with a true minus sign, and a quoted number
    assert "−6.50" in main and "12.35" in main
    n = pd.read_csv(FIXTURE / "results" / "data" / "quoted.csv").set_index("key")
    assert f"the test value is {int(n.loc['data.n.flights', 'value'])}" in " ".join(main.split())
    # the benchmark TSV; the report's own (previous) benchmark is not listed
    assert "61.2" in text or "61.3" in text
    assert "999.5" not in text


def test_html_is_self_contained_with_svg(rendered: dict[str, Any]) -> None:
    html = rendered["result"].html.read_text()
    assert "data:image/svg+xml;base64," in html
    main = html.split("<main>")[1]
    assert "file://" not in html and not re.search(r'(src|href)="[^"]*\.png', main)
    assert html.count("<figure") == _n_figures("main")
    assert "Figure 1." in html and "Table 1." in html
    svg = base64.b64decode(html.split("data:image/svg+xml;base64,")[1].split('"')[0])
    assert svg.lstrip().startswith(b"<?xml") or b"<svg" in svg[:500]


def _chromium() -> str | None:
    for cand in (os.environ.get("CHROMIUM"), "/usr/bin/chromium", shutil.which("chromium")):
        if cand and Path(cand).exists():
            return cand
    for name in ("chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


class DevTools:
    """Minimal Chrome DevTools Protocol client over the browser websocket (flattened sessions)."""

    def __init__(self, ws: Any) -> None:
        self.ws = ws
        self.next_id = 0
        self.events: list[dict[str, Any]] = []

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        self.next_id += 1
        msg: dict[str, Any] = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        self.ws.send(json.dumps(msg))
        while True:
            reply = json.loads(self.ws.recv(timeout=30))
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, name: str, timeout: float = 30.0) -> dict:
        deadline = time.monotonic() + timeout
        for ev in self.events:
            if ev.get("method") == name:
                return ev
        while time.monotonic() < deadline:
            ev = json.loads(self.ws.recv(timeout=max(deadline - time.monotonic(), 0.1)))
            self.events.append(ev)
            if ev.get("method") == name:
                return ev
        raise TimeoutError(name)


def test_html_in_headless_chromium(rendered: dict[str, Any], tmp_path: Path) -> None:
    chromium = _chromium()
    if chromium is None:
        if os.environ.get("CI"):
            pytest.fail("chromium is not installed (bash .ci/system-deps.sh)")
        pytest.skip("chromium is not installed")
    cmd = [
        chromium,
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--disable-dev-shm-usage",  # containers (CI) have a small /dev/shm
        f"--user-data-dir={tmp_path / 'profile'}",
        "--remote-debugging-port=0",
        "about:blank",
    ]
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    try:
        ws_url = None
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and ws_url is None:
            line = proc.stderr.readline()
            if not line and proc.poll() is not None:
                break
            m = re.search(r"DevTools listening on (ws://\S+)", line)
            ws_url = m.group(1) if m else None
        assert ws_url, "chromium did not start its DevTools endpoint"
        with connect(ws_url, max_size=None, open_timeout=20) as ws:
            cdp = DevTools(ws)
            images, shot = _inspect_page(cdp, rendered["result"].html.as_uri())
    finally:
        proc.terminate()
        proc.wait(timeout=20)
    problems = []
    for ev in cdp.events:
        method, params = ev.get("method"), ev.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            problems.append(params)
        elif method == "Runtime.exceptionThrown":
            problems.append(params)
        elif method == "Log.entryAdded" and params["entry"]["level"] == "error":
            problems.append(params["entry"])
    assert not problems, f"console errors: {problems}"
    images = json.loads(images)
    assert len(images) == _n_figures("main")
    assert all(i["ok"] for i in images), f"images not loaded: {images}"
    png = tmp_path / "screenshot.png"
    png.write_bytes(base64.b64decode(shot))
    width, height, _ = png_info(png)
    assert (width, height) == (1000, 1400)
    assert png.stat().st_size > 20_000  # text and rules, not a blank page
    pixels = mpimg.imread(png)
    assert pixels[..., :3].std() > 0.05


def _inspect_page(cdp: DevTools, url: str) -> tuple[str, str]:
    """Load ``url`` in a new tab; return (JSON list of image states, base64 PNG screenshot)."""
    target = cdp.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    sess = cdp.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    for domain in ("Page", "Runtime", "Log"):
        cdp.send(f"{domain}.enable", session=sess)
    cdp.send(
        "Emulation.setDeviceMetricsOverride",
        {"width": 1000, "height": 1400, "deviceScaleFactor": 1, "mobile": False},
        session=sess,
    )
    cdp.send("Page.navigate", {"url": url}, session=sess)
    cdp.wait_event("Page.loadEventFired")
    images = cdp.send(
        "Runtime.evaluate",
        {
            "expression": "JSON.stringify(Array.from(document.images).map(i => "
            "({src: i.src.slice(0, 40), ok: i.complete && i.naturalWidth > 0})))",
            "returnByValue": True,
        },
        session=sess,
    )["result"]["value"]
    shot = cdp.send("Page.captureScreenshot", {"format": "png"}, session=sess)["data"]
    return images, shot


# ---------------------------------------------------------------------------------------------
# failures name the file


@pytest.fixture
def tree(tmp_path: Path) -> tuple[Path, Path, list[Section]]:
    templates, sections = make_tree(tmp_path)
    return tmp_path, templates, sections


def _render(root: Path, templates: Path, sections: list[Section], pdf: bool = False) -> None:
    render_report(
        CONFIG,
        root=root,
        html_out=root / "out" / "r.html",
        pdf_out=(root / "out" / "r.pdf") if pdf else None,
        templates=templates,
        sections=sections,
    )


def test_missing_inputs_are_all_named(tree: tuple[Path, Path, list[Section]]) -> None:
    root, templates, sections = tree
    kinds = root / "results" / "data" / "flight_kinds.csv"
    manifest = root / "data" / "raw" / "MANIFEST.json"
    kinds.unlink()
    manifest.unlink()
    with pytest.raises(ReportInputError) as err:
        _render(root, templates, sections)
    assert str(kinds) in str(err.value) and str(manifest) in str(err.value)
    assert not (root / "out" / "r.html").exists()


@pytest.mark.parametrize(
    ("relpath", "content", "needle"),
    [
        ("results/data/flight_kinds.csv", "", "empty"),
        ("results/data/flight_kinds.csv", "kind,routes\nroute,R1\n", "flights"),
        ("data/raw/MANIFEST.json", "{not json", "cannot parse JSON"),
        ("data/raw/MANIFEST.json", '{"source": "mirror"}', "files"),
        ("results/exp1/quoted.csv", "key,value\nexp1.x,1\n", "decimals"),
        ("results/test/plot.svg", "<html></html>", "not an SVG"),
        ("results/test/plot.png", "not a png at all", "not a PNG"),
    ],
)
def test_broken_input_is_named(
    tree: tuple[Path, Path, list[Section]], relpath: str, content: str, needle: str
) -> None:
    root, templates, sections = tree
    (root / relpath).write_text(content)
    with pytest.raises(ReportInputError, match=re.escape(needle)) as err:
        _render(root, templates, sections)
    assert str(root / relpath) in str(err.value)


def test_low_resolution_png_is_refused(tree: tuple[Path, Path, list[Section]]) -> None:
    root, templates, sections = tree
    fig, ax = plt.subplots(figsize=FIG_SIZE_IN)
    ax.plot([0, 1], [0, 1])
    fig.savefig(root / "results" / "test" / "plot.png", dpi=72)
    plt.close(fig)
    with pytest.raises(ReportInputError, match="min_png_dpi"):
        _render(root, templates, sections)


def test_undeclared_input_is_refused(tree: tuple[Path, Path, list[Section]]) -> None:
    root, templates, sections = tree

    def sneaky(ctx: BuildContext) -> dict[str, Any]:
        ctx.csv("not_declared")
        return {}

    bad = Section("zz_bad", "Bad", 96, "references.html.j2", build=sneaky)
    with pytest.raises(RegistryError, match="undeclared input 'not_declared'"):
        _render(root, templates, [*sections, bad])


def test_unknown_reference_raises(tree: tuple[Path, Path, list[Section]]) -> None:
    root, templates, sections = tree
    (templates / "main" / "zz_test.html.j2").write_text('{{ ref("fig:nope") }}')
    with pytest.raises(RegistryError, match="fig:nope"):
        _render(root, templates, sections)


# ---------------------------------------------------------------------------------------------
# registry


def test_registry_is_consistent() -> None:
    sections = discover_sections()
    main = [s.key for s in sections if s.document == "main"]
    supp = [s.key for s in sections if s.document == "supplement"]
    assert main[0] == "introduction" and main[-1] == "references"
    assert supp[0] == "s_data" and supp[-2:] == ["s_provenance", "s_references"]
    for doc in ("main", "supplement"):
        orders = [s.order for s in sections if s.document == doc]
        assert orders == sorted(orders)
    for s in sections:
        assert (REPO / "report" / s.template).is_file(), s.template
    inputs = report_inputs(CONFIG)
    assert all(k.isidentifier() for k in inputs), "Snakemake keyword inputs must be identifiers"
    assert inputs["s_data__kinds"] == "results/data/flight_kinds.csv"
    assert inputs["s_provenance__manifest"] == "data/raw/MANIFEST.json"


def test_duplicate_sections_are_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    pkg = tmp_path / "dupsections"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    body = (
        "from sim.reporting.registry import Section\n"
        "SECTION = Section({key!r}, 'T', {order}, 't.html.j2', build=lambda ctx: {{}})\n"
    )
    (pkg / "a.py").write_text(body.format(key="same", order=1))
    (pkg / "b.py").write_text(body.format(key="same", order=2))
    monkeypatch.syspath_prepend(str(tmp_path))
    with pytest.raises(RegistryError, match="duplicate section key"):
        discover_sections("dupsections")
    pkg2 = tmp_path / "orders"
    pkg2.mkdir()
    (pkg2 / "__init__.py").write_text("")
    (pkg2 / "a.py").write_text(body.format(key="a", order=30))
    (pkg2 / "b.py").write_text(body.format(key="b", order=30))
    with pytest.raises(RegistryError, match="duplicate section order"):
        discover_sections("orders")


# ---------------------------------------------------------------------------------------------
# formatting


def test_number_formatting() -> None:
    assert f.num(-3.14159, 2) == "−3.14"
    assert f.num(-0.001, 1) == "0.0"  # no negative zero
    assert f.num(2.5, 1, signed=True) == "+2.5"
    assert f.num(float("nan")) == f.MISSING and f.num(None) == f.MISSING
    assert f.integer(208.6) == "209"
    assert f.sig(0.012345, 3) == "0.0123" and f.sig(123456, 2) == "120000"
    assert f.pct(0.253, fraction=True) == "25.3 %"
    assert f.qty(8, "m/s", 0) == "8\u00a0m/s"
    assert f.span(8, 10, "m/s", 0) == "8–10\u00a0m/s" and f.span(8, 8, decimals=0) == "8"
    assert f.join_words(["a", "b", "c"]) == "a, b and c"
    assert f.plural(1, "flight") == "1 flight" and f.plural(3, "flight") == "3 flights"
    with pytest.raises(f.FormatError, match="expected a number"):
        f.num("abc")
    with pytest.raises(f.FormatError, match="boolean"):
        f.num(True)


def test_table_checks_rows() -> None:
    cols = [f.Column("a", "A", fmt=f.fixed(1))]
    with pytest.raises(f.FormatError, match="missing column"):
        f.Table("tab:x", "c", cols, [{"b": 1}])
    tab = f.Table("tab:x", "c", cols, [{"a": 1.25}, {"a": float("nan")}])
    assert [cell[0][0] for cell in tab.body] == ["1.2", f.MISSING]


# ---------------------------------------------------------------------------------------------
# inputs and provenance


def test_readers(tmp_path: Path) -> None:
    p = tmp_path / "t.csv"
    p.write_text("a,b\n1,2\n")
    assert read_csv(p, ["a"]).shape == (1, 2)
    with pytest.raises(ReportInputError, match="at least 2"):
        read_csv(p, min_rows=2)
    j = tmp_path / "t.json"
    j.write_text('{"a": {"b": 1}}')
    assert read_json(j, ["a.b"]) == {"a": {"b": 1}}
    with pytest.raises(ReportInputError, match=re.escape("'a.c'")):
        read_json(j, ["a.c"])


def test_png_info_reads_dpi(tmp_path: Path) -> None:
    fig, _ax = plt.subplots(figsize=(2, 1))
    fig.savefig(tmp_path / "x.png", dpi=150)
    plt.close(fig)
    w, h, dpi = png_info(tmp_path / "x.png")
    assert (w, h) == (300, 150)
    assert dpi == pytest.approx(150, abs=0.5)


def test_git_info_reports_dirty_state(tmp_path: Path) -> None:
    if shutil.which("git") is None:
        pytest.skip("git not installed")
    env = {"GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@x", "GIT_COMMITTER_NAME": "t"}
    env |= {"GIT_COMMITTER_EMAIL": "t@x", "PATH": os.environ["PATH"], "HOME": str(tmp_path)}

    def git(*args: str) -> None:
        subprocess.run(["git", *args], cwd=tmp_path, check=True, env=env, capture_output=True)

    assert git_info(tmp_path)["available"] is False
    git("init", "-q")
    (tmp_path / "a.txt").write_text("1")
    git("add", "a.txt")
    git("commit", "-q", "-m", "init")
    clean = git_info(tmp_path)
    assert clean["available"] and not clean["dirty"] and len(clean["commit"]) == 40
    (tmp_path / "b.txt").write_text("untracked")
    assert git_info(tmp_path)["dirty"] is False and git_info(tmp_path)["untracked"] == 1
    (tmp_path / "a.txt").write_text("2")
    dirty = git_info(tmp_path)
    assert dirty["dirty"] and dirty["modified"] == ["a.txt"]


def test_generation_time_honours_source_date_epoch(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    assert generation_time().isoformat() == "2023-11-14T22:13:20+00:00"
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "soon")
    with pytest.raises(ReportInputError, match="SOURCE_DATE_EPOCH"):
        generation_time()


def test_benchmarks_and_seeds(tmp_path: Path) -> None:
    assert benchmarks(tmp_path / "none") == []
    (tmp_path / "sim").mkdir()
    header = "s\th:m:s\tmax_rss\n"
    (tmp_path / "a.tsv").write_text(header + "1.5\t0:00:01\t10\n2.5\t0:00:02\t30\n")
    (tmp_path / "sim" / "iris_8.tsv").write_text(header + "4.0\t0:00:04\t5\n")
    rows = benchmarks(tmp_path)
    assert [(r["rule"], r["job"]) for r in rows] == [("a", ""), ("sim", "sim/iris_8")]
    assert rows[0]["wall_s"] == 2.0 and rows[0]["repeats"] == 2 and rows[0]["max_rss_mib"] == 30
    (tmp_path / "bad.tsv").write_text("x\ty\n1\t2\n")
    with pytest.raises(ReportInputError, match=re.escape("bad.tsv")):
        benchmarks(tmp_path)
    cfg = {"a": {"seed": 3, "b": {"noise_seeds": [1, 2]}}, "seed_base": 7, "x": 1}
    assert find_seeds(cfg) == [
        {"key": "a.seed", "value": 3},
        {"key": "a.b.noise_seeds", "value": [1, 2]},
        {"key": "seed_base", "value": 7},
    ]


def test_packages_machine_manifest() -> None:
    pkgs = {r["package"]: r for r in package_versions()}
    assert pkgs["pandas"]["version"] == pd.__version__
    assert "weasyprint" in pkgs and "python" in pkgs
    m = machine_info()
    assert m["cpu_count"] >= 1 and m["ram_gib"] > 0 and m["os"]
    man = dataset_manifest(FIXTURE / "data" / "raw" / "MANIFEST.json")
    assert man["source"] == "mirror" and [e["name"] for e in man["files"]] == [
        "flights.zip",
        "parameters.csv",
    ]
    assert man["files"][1]["md5"] == "7daa897a1af7847b592ccb7a459477ee"


def test_mean_sd_and_spanning_headers() -> None:
    fmt = f.mean_sd(1)
    assert fmt((25.26, 2.34)) == "25.3 ± 2.3"
    assert fmt((25.26, float("nan"))) == "25.3" and fmt((float("nan"), 1.0)) == f.MISSING
    with pytest.raises(f.FormatError, match="pair"):
        fmt(3.0)
    cols = [
        f.Column("p", "P"),
        f.Column("a", "E", group="25 m"),
        f.Column("b", "n", group="25 m"),
        f.Column("c", "E", group="50 m"),
    ]
    tab = f.Table("tab:g", "c", cols, [{"p": 1, "a": 2, "b": 3, "c": 4}])
    assert tab.header_groups == [("", 1), ("25 m", 2), ("50 m", 1)]
    assert not tab.compact
    assert f.Table("tab:h", "c", cols[:1], []).header_groups is None


def test_figures_out_of_document_order_are_refused(tree: tuple[Path, Path, list[Section]]) -> None:
    root, templates, sections = tree
    (templates / "main" / "zz_test.html.j2").write_text(
        '{% import "macros.html.j2" as m %}{{ m.figure(fig, medium, "c") }}'
        '{{ m.table(table, "c") }}{{ m.figure(fig, medium, "c") }}'
    )
    with pytest.raises(RegistryError, match="once each, in the order"):
        _render(root, templates, sections)


# ---------------------------------------------------------------------------------------------
# the Snakemake rule, on the fixture tree (a Snakefile with only the report rule, so that the
# fixture files stand in for the outputs of the data rules)


def _snakemake(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    exe = Path(sys.executable).with_name("snakemake")
    return subprocess.run(
        [str(exe), "--cores", "1", "--snakefile", str(root / "Snakefile"), *args],
        cwd=root,
        capture_output=True,
        text=True,
        timeout=300,
    )


@pytest.fixture
def rule_tree(tmp_path: Path) -> Path:
    make_tree(tmp_path)
    shutil.copytree(REPO / "config", tmp_path / "config")
    rules = REPO / "workflow" / "rules"
    (tmp_path / "Snakefile").write_text(
        'configfile: "config/config.yaml"\n\n\n'
        f'include: "{rules / "common.smk"}"\n'
        f'include: "{rules / "report.smk"}"\n'
    )
    return tmp_path


def test_report_rule_renders_and_benchmarks(rule_tree: Path) -> None:
    res = _snakemake(rule_tree, "report")
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    out = rule_tree / CONFIG["paths"]["results"] / "report"
    assert (out / "report.html").stat().st_size > 10_000
    assert (out / "report.pdf").read_bytes().startswith(b"%PDF")
    assert (out / "supplement.pdf").read_bytes().startswith(b"%PDF")
    umask = os.umask(0)
    os.umask(umask)
    assert (out / "report.pdf").stat().st_mode & 0o777 == 0o666 & ~umask  # not mkstemp's 0600
    bench = rule_tree / CONFIG["paths"]["logs"] / "benchmarks" / "report.tsv"
    assert pd.read_csv(bench, sep="\t")["s"].iloc[0] > 0
    log = (rule_tree / CONFIG["paths"]["logs"] / "report.log").read_text()
    assert "rendered sections" in log


def test_report_rule_fails_naming_a_broken_or_missing_input(rule_tree: Path) -> None:
    kinds = rule_tree / CONFIG["paths"]["results"] / "data" / "flight_kinds.csv"
    kinds.write_text("")
    res = _snakemake(rule_tree, "report")
    assert res.returncode != 0
    log = (rule_tree / CONFIG["paths"]["logs"] / "report.log").read_text()
    assert f"CSV input is empty: {kinds}" in log
    assert not (rule_tree / CONFIG["paths"]["results"] / "report" / "report.html").exists()
    kinds.unlink()
    res = _snakemake(rule_tree, "report")
    assert res.returncode != 0
    assert "MissingInputException" in res.stderr + res.stdout
    assert "results/data/flight_kinds.csv" in res.stderr + res.stdout


def test_same_inputs_give_identical_outputs(
    tree: tuple[Path, Path, list[Section]], monkeypatch: pytest.MonkeyPatch
) -> None:
    root, templates, sections = tree
    monkeypatch.setenv("SOURCE_DATE_EPOCH", "1700000000")
    outputs = []
    for run in ("a", "b"):
        render_report(
            CONFIG,
            root=root,
            html_out=root / run / "r.html",
            pdf_out=root / run / "r.pdf",
            templates=templates,
            sections=sections,
        )
        outputs.append(((root / run / "r.html").read_bytes(), (root / run / "r.pdf").read_bytes()))
    assert outputs[0] == outputs[1]


# The experiment sections' tests are in tests/test_report_sections.py.
