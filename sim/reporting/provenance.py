"""Provenance of a report: code version, configuration, software, data, seeds, timing, machine.

Each collector returns plain data (dicts/lists of str, int, float, bool) so that the result can be
rendered by a template or written as JSON. Collectors for things that may legitimately be absent
(no git checkout, e.g. a source tarball; no benchmark files yet) return that fact explicitly rather
than raising; the dataset manifest, which the report declares as an input, must be readable.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import importlib.metadata as metadata
import os
import platform
import re
import subprocess
import sys
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from sim.reporting.inputs import ReportInputError, check_file, read_json

DISTRIBUTION = "uav-energy"
BYTES_PER_MIB = 1024 * 1024
KIB = 1024
_REQ_NAME = re.compile(r"^\s*([A-Za-z0-9][A-Za-z0-9._-]*)")


def git_info(repo_root: str | Path) -> dict[str, Any]:
    """Commit, branch and dirty state of the git checkout at ``repo_root``.

    ``dirty`` is true when a tracked file differs from the commit; untracked files are counted
    separately (``untracked``) because they do not change what the commit reproduces.
    Returns ``{"available": False, "reason": ...}`` when git or the repository is unavailable.
    """

    def run(*args: str, strip: bool = True) -> str:
        out = subprocess.run(
            ["git", *args], cwd=repo_root, capture_output=True, text=True, check=True, timeout=30
        )
        return out.stdout.strip() if strip else out.stdout

    try:
        commit = run("rev-parse", "HEAD")
        branch = run("rev-parse", "--abbrev-ref", "HEAD")
        status = run("status", "--porcelain=v1", "--untracked-files=normal", strip=False)
        date = run("show", "-s", "--format=%cI", "HEAD")
    except FileNotFoundError:
        return {"available": False, "reason": "git is not installed"}
    except subprocess.CalledProcessError as exc:
        reason = (exc.stderr or "").strip().splitlines()
        return {"available": False, "reason": reason[-1] if reason else "git failed"}
    except subprocess.TimeoutExpired:
        return {"available": False, "reason": "git timed out"}
    lines = [ln for ln in status.splitlines() if ln]
    modified = [ln[3:] for ln in lines if not ln.startswith("??")]
    untracked = [ln[3:] for ln in lines if ln.startswith("??")]
    return {
        "available": True,
        "commit": commit,
        "short": commit[:12],
        "branch": branch,
        "commit_date": date,
        "dirty": bool(modified),
        "modified": modified,
        "untracked": len(untracked),
    }


def package_versions(distribution: str = DISTRIBUTION) -> list[dict[str, str]]:
    """Installed versions of the project and of every requirement it declares (incl. extras).

    A declared requirement that is not installed is listed with version ``"not installed"``.
    """
    try:
        dist = metadata.distribution(distribution)
    except metadata.PackageNotFoundError as exc:
        raise ReportInputError(
            f"distribution {distribution!r} is not installed (pip install -e .)"
        ) from exc
    rows = [{"package": distribution, "version": dist.version, "required": "(this project)"}]
    seen = {distribution}
    for req in dist.requires or []:
        m = _REQ_NAME.match(req)
        if not m:
            continue
        name = m.group(1)
        if name.lower() in seen:
            continue
        seen.add(name.lower())
        parts = [p.strip() for p in req[m.end() :].split(";")[0].split(",") if p.strip()]
        spec = ",".join(sorted(parts, key=lambda p: (not p.startswith(">"), p)))
        try:
            version = metadata.version(name)
        except metadata.PackageNotFoundError:
            version = "not installed"
        rows.append({"package": name, "version": version, "required": spec or "any"})
    rows.append(
        {"package": "python", "version": platform.python_version(), "required": "(interpreter)"}
    )
    return rows


def dataset_manifest(path: str | Path) -> dict[str, Any]:
    """Read ``data/raw/MANIFEST.json`` (written by the download rule) into a uniform shape:
    ``{"source", "dataset": {title, doi, ...}, "files": [{"name", "size_bytes", "md5", "sha256",
    "url"}], "extra": {other top-level entries}}``.

    Accepts ``files`` as a list of objects with a ``name`` (or ``file``/``path``) field or as a
    mapping from file name to object. Raises naming the file when it has no file entries.
    """
    data = read_json(path)
    if not isinstance(data, Mapping):
        raise ReportInputError(f"{path}: expected a JSON object")
    files_raw = data.get("files")
    entries: list[dict[str, Any]] = []
    if isinstance(files_raw, Mapping):
        items: Iterable[tuple[str, Any]] = files_raw.items()
    elif isinstance(files_raw, list):
        items = []
        for i, f in enumerate(files_raw):
            if not isinstance(f, Mapping):
                raise ReportInputError(f"{path}: files[{i}] is not an object")
            name = f.get("name") or f.get("file") or f.get("path")
            if not name:
                raise ReportInputError(f"{path}: files[{i}] has no name")
            items.append((str(name), f))
    else:
        raise ReportInputError(f"{path} lacks required key 'files' (a list or an object)")
    for name, f in items:
        if not isinstance(f, Mapping):
            raise ReportInputError(f"{path}: entry {name!r} is not an object")
        entries.append(
            {
                "name": Path(str(name)).name,
                "size_bytes": f.get("size_bytes", f.get("size")),
                "md5": f.get("md5", f.get("computed_md5")),
                "sha256": f.get("sha256"),
                "url": f.get("url", f.get("download_url")),
            }
        )
    if not entries:
        raise ReportInputError(f"{path} lists no files")
    meta = data.get("dataset", {})
    if not isinstance(meta, Mapping):
        raise ReportInputError(f"{path}: 'dataset' must be an object")
    extra = {k: v for k, v in data.items() if k not in ("files", "dataset", "source")}
    return {
        "source": data.get("source", "not stated"),
        "dataset": dict(meta),
        "files": sorted(entries, key=lambda e: e["name"]),
        "extra": {k: v for k, v in extra.items() if not isinstance(v, Mapping)},
    }


#: Kinds of report inputs by suffix, for the content listing.
_KINDS = {".csv": "table", ".json": "table", ".yaml": "table", ".png": "figure", ".svg": "figure"}
_HASH_CHUNK = 1 << 20


def sha256_file(path: str | Path) -> str:
    """Hex SHA-256 of a file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while chunk := fh.read(_HASH_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def content_hashes(
    inputs: Mapping[str, str | Path], root: str | Path, manifest: str | Path
) -> dict[str, Any]:
    """SHA-256 of every table and figure the report shows, and one digest over them all.

    ``inputs`` are the report's declared inputs (``{key: path relative to root}``); every file
    is hashed once. ``MANIFEST.json`` itself is left out (it records where the data came from,
    e.g. the mirror's absolute path, which differs between checkouts); the dataset enters
    through the checksums it records for the installed files (verified by the download).
    ``listing`` is in ``sha256sum`` format (``<sha256>  <path>``, sorted by path), so
    ``sha256sum -c`` checks it, and ``digest`` is the SHA-256 of the listing: equal for equal
    results whatever the run's wall times, machine, core count or checkout.
    """
    base = Path(root)
    hashes: dict[str, str] = {}
    for rel in sorted({str(v) for v in inputs.values()}):
        if Path(rel).name == "MANIFEST.json":
            continue
        check_file(base / rel, "report input")
        hashes[rel] = sha256_file(base / rel)
    man = Path(manifest)
    raw = man.parent.relative_to(base) if man.is_relative_to(base) else man.parent
    for f in dataset_manifest(man)["files"]:
        if f["sha256"]:
            hashes[str(raw / f["name"])] = str(f["sha256"])
    listing = "".join(f"{h}  {name}\n" for name, h in sorted(hashes.items()))
    rows = [
        {"path": name, "kind": _KINDS.get(Path(name).suffix, "data"), "sha256": h}
        for name, h in sorted(hashes.items())
    ]
    return {
        "files": rows,
        "listing": listing,
        "digest": hashlib.sha256(listing.encode("utf-8")).hexdigest(),
    }


def find_seeds(config: Mapping[str, Any], prefix: str = "") -> list[dict[str, Any]]:
    """Every configuration entry whose key contains ``seed`` (at any depth), as dotted paths."""
    out: list[dict[str, Any]] = []
    for key, value in config.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping):
            out.extend(find_seeds(value, path + "."))
        elif "seed" in str(key).lower():
            out.append({"key": path, "value": value})
    return out


def benchmarks(directory: str | Path) -> list[dict[str, Any]]:
    """Wall time and peak memory per rule from Snakemake ``benchmark:`` TSV files.

    Convention: each rule writes ``<logs>/benchmarks/<rule>.tsv`` (or ``<rule>/<wildcards>.tsv``
    for rules with wildcards; the rule is then the folder name). Rows are sorted by rule name.
    ``recorded_utc`` is the file's modification time: each file is from the latest run of its job,
    which need not be the run that rendered the report. A file that exists but cannot be parsed
    raises naming it.
    """
    root = Path(directory)
    if not root.is_dir():
        return []
    rows = []
    for tsv in sorted(root.rglob("*.tsv")):
        check_file(tsv, "benchmark file")
        try:
            df = pd.read_csv(tsv, sep="\t")
        except (pd.errors.ParserError, pd.errors.EmptyDataError) as exc:
            raise ReportInputError(f"cannot parse benchmark file {tsv}: {exc}") from exc
        if "s" not in df.columns or df.empty:
            raise ReportInputError(f"benchmark file {tsv} lacks the wall-time column 's'")
        rel = tsv.relative_to(root)
        rule = rel.parts[0] if len(rel.parts) > 1 else tsv.stem
        job = str(rel.with_suffix("")) if len(rel.parts) > 1 else ""
        max_rss = pd.to_numeric(df.get("max_rss"), errors="coerce") if "max_rss" in df else None
        recorded = _dt.datetime.fromtimestamp(tsv.stat().st_mtime, _dt.UTC)
        rows.append(
            {
                "rule": rule,
                "job": job,
                "recorded_utc": recorded.strftime("%Y-%m-%d %H:%M"),
                "wall_s": float(df["s"].mean()),
                "repeats": len(df),
                "max_rss_mib": float(max_rss.max()) if max_rss is not None else float("nan"),
            }
        )
    return sorted(rows, key=lambda r: (r["rule"], r["job"]))


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown"


def _ram_bytes() -> int | None:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) * KIB
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def _os_name() -> str:
    try:
        info = platform.freedesktop_os_release()
        return info.get("PRETTY_NAME", platform.platform())
    except OSError:
        return platform.platform()


def machine_info() -> dict[str, Any]:
    """CPU count and model, RAM, operating system, kernel and Python of this machine."""
    ram = _ram_bytes()
    return {
        "cpu_count": os.cpu_count(),
        "cpu_model": _cpu_model(),
        "ram_gib": ram / BYTES_PER_MIB / KIB if ram else float("nan"),
        "os": _os_name(),
        "kernel": f"{platform.system()} {platform.release()}",
        "arch": platform.machine(),
        "python": f"{platform.python_implementation()} {platform.python_version()}",
        "executable": sys.executable,
    }


def generation_time() -> _dt.datetime:
    """Now (UTC, whole seconds), or ``SOURCE_DATE_EPOCH`` when set (reproducible-builds.org
    convention), so that a rerun on the same inputs can produce an identical report."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is not None:
        try:
            return _dt.datetime.fromtimestamp(int(epoch), _dt.UTC)
        except ValueError as exc:
            raise ReportInputError(f"SOURCE_DATE_EPOCH={epoch!r} is not an integer") from exc
    return _dt.datetime.now(_dt.UTC).replace(microsecond=0)


def collect_provenance(
    *,
    repo_root: str | Path,
    config: Mapping[str, Any],
    manifest: str | Path,
    benchmark_dir: str | Path,
    inputs: Mapping[str, str | Path] | None = None,
) -> dict[str, Any]:
    """Everything the Provenance section shows, as plain data.

    ``content`` (:func:`content_hashes` of ``inputs``, the report's declared inputs) is the
    reproducible part; the rest is measured (times, machine, checkout) and may differ by run.
    """
    return {
        "content": content_hashes(inputs, repo_root, manifest) if inputs is not None else None,
        "generated_utc": generation_time().isoformat(),
        "git": git_info(repo_root),
        "config_yaml": yaml.safe_dump(
            dict(config), sort_keys=False, allow_unicode=True, default_flow_style=None, width=1000
        ),
        "packages": package_versions(),
        "dataset": dataset_manifest(manifest),
        "seeds": find_seeds(config),
        "benchmarks": benchmarks(benchmark_dir),
        "machine": machine_info(),
    }
