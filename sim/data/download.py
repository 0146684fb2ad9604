"""Acquire the Rodrigues et al. (2021) dataset: figshare API v2, or an offline mirror.

Online, the figshare API (``GET /v2/articles/<id>``) lists every file with its ``download_url`` and
``computed_md5``; each file is downloaded with :func:`pooch.retrieve`, which verifies the md5 and
writes atomically. Offline (network unreachable, ``source: mirror`` or the environment variable
``UAV_ENERGY_MIRROR``) the files are copied from a mirror directory and verified against the
mirror's ``SHA256SUMS``. Whatever the source, the copy is then validated (zip CRCs, one member
``<flight>.csv`` per row of ``parameters.csv``) in a staging directory and only then moved into
place; ``MANIFEST.json`` (source, url, size, md5, sha256 per file) is written last. On any failure
the staging directory is removed and the target directory is left as it was.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import tempfile
import urllib.error
import urllib.request
import zipfile
import zlib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pooch

from sim.data.errors import (
    ChecksumError,
    CorruptArchiveError,
    DatasetError,
    DatasetUnavailableError,
    FlightFormatError,
    MirrorIncompleteError,
    MissingMembersError,
)
from sim.io import write_json_atomic

#: Environment variable naming an offline mirror; overrides ``dataset.mirror`` and, under
#: ``source: auto``, makes the mirror the source without trying the network.
MIRROR_ENV_VAR = "UAV_ENERGY_MIRROR"
#: Flight members of flights.zip: ``<digits>.csv``, possibly inside a folder.
MEMBER_PATTERN = re.compile(r"(?:^|/)(\d+)\.csv$")
PARAMETERS_FILE = "parameters.csv"
FLIGHTS_FILE = "flights.zip"
SUMS_FILE = "SHA256SUMS"
_CHUNK = 1 << 20


@dataclass(frozen=True)
class DatasetConfig:
    """The ``dataset`` section of config/config.yaml (see the schema for meanings)."""

    figshare_article: int
    api_url: str
    files: tuple[str, ...]
    required_files: tuple[str, ...]
    mirror: str | None
    source: str
    timeout_s: float

    @classmethod
    def from_mapping(cls, cfg: Mapping[str, Any]) -> DatasetConfig:
        """Build from the config mapping; raises ``DatasetError`` on an unknown source."""
        source = str(cfg["source"])
        if source not in ("auto", "figshare", "mirror"):
            raise DatasetError(f"dataset.source must be auto, figshare or mirror, got {source!r}")
        required = tuple(cfg["required_files"])
        for name in (PARAMETERS_FILE, FLIGHTS_FILE):
            if name not in required:
                raise DatasetError(f"dataset.required_files must include {name!r}")
        return cls(
            figshare_article=int(cfg["figshare_article"]),
            api_url=str(cfg["api_url"]),
            files=tuple(cfg["files"]),
            required_files=required,
            mirror=None if cfg.get("mirror") in (None, "") else str(cfg["mirror"]),
            source=source,
            timeout_s=float(cfg["timeout_s"]),
        )


def file_hash(path: str | os.PathLike[str], algorithm: str) -> str:
    """Hex digest of a file (``algorithm`` is any :mod:`hashlib` name, e.g. md5, sha256)."""
    h = hashlib.new(algorithm)
    with open(path, "rb") as fh:
        while chunk := fh.read(_CHUNK):
            h.update(chunk)
    return h.hexdigest()


def read_sha256sums(path: str | os.PathLike[str]) -> dict[str, str]:
    """Parse a ``sha256sum``-style file (``<hex>  <name>`` per line, ``*`` binary marker ok)."""
    sums: dict[str, str] = {}
    for n, line in enumerate(Path(path).read_text(encoding="utf-8").splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        m = re.fullmatch(r"([0-9a-fA-F]{64})\s+\*?(.+)", line.strip())
        if not m:
            raise MirrorIncompleteError(f"{path}: line {n} is not '<sha256>  <file>': {line!r}")
        sums[m.group(2).strip()] = m.group(1).lower()
    return sums


def flight_members(zip_path: str | os.PathLike[str]) -> dict[int, str]:
    """Map flight id -> member name for every ``<digits>.csv`` member of ``zip_path``.

    Raises :class:`CorruptArchiveError` when the file is not a readable zip, a member fails its
    CRC check (``ZipFile.testzip``), or two members claim the same flight.
    """
    try:
        with zipfile.ZipFile(zip_path) as zf:
            bad = zf.testzip()
            if bad is not None:
                raise CorruptArchiveError(f"{zip_path}: member {bad!r} fails its CRC check")
            names = zf.namelist()
    except (zipfile.BadZipFile, EOFError, OSError, zlib.error) as exc:
        raise CorruptArchiveError(f"{zip_path}: not a readable zip archive ({exc})") from exc
    members: dict[int, str] = {}
    for name in names:
        m = MEMBER_PATTERN.search(name)
        if m is None or Path(name).name.startswith("._"):
            continue
        fid = int(m.group(1))
        if fid in members:
            raise CorruptArchiveError(
                f"{zip_path}: flight {fid} appears twice ({members[fid]!r}, {name!r})"
            )
        members[fid] = name
    return members


def parameter_flight_ids(parameters_path: str | os.PathLike[str]) -> list[int]:
    """Flight ids listed in parameters.csv (first column ``flight``), in file order."""
    text = Path(parameters_path).read_text(encoding="utf-8-sig")
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if not lines or lines[0].split(",")[0].strip() != "flight":
        raise FlightFormatError(f"{parameters_path}: first column must be 'flight'")
    ids = []
    for n, ln in enumerate(lines[1:], 2):
        field = ln.split(",")[0].strip()
        if not field.isdigit():
            raise FlightFormatError(f"{parameters_path}: line {n}: flight id {field!r} not an int")
        ids.append(int(field))
    if not ids:
        raise FlightFormatError(f"{parameters_path}: lists no flights")
    return ids


def validate_dataset(
    parameters_path: str | os.PathLike[str], zip_path: str | os.PathLike[str]
) -> dict[str, Any]:
    """Check that flights.zip is intact and holds every flight parameters.csv lists.

    Returns ``{"n_flights": int, "unlisted_members": [...]}``; raises
    :class:`CorruptArchiveError` or :class:`MissingMembersError`.
    """
    ids = parameter_flight_ids(parameters_path)
    members = flight_members(zip_path)
    missing = sorted(set(ids) - set(members))
    if missing:
        shown = ", ".join(f"{i}.csv" for i in missing[:20])
        more = f" (and {len(missing) - 20} more)" if len(missing) > 20 else ""
        raise MissingMembersError(
            f"{zip_path}: {len(missing)} of the {len(ids)} flights listed in "
            f"{Path(parameters_path).name} have no member: {shown}{more}"
        )
    return {"n_flights": len(ids), "unlisted_members": sorted(set(members) - set(ids))}


# --------------------------------------------------------------------------------------------
# figshare
# --------------------------------------------------------------------------------------------


def query_figshare(api_url: str, timeout_s: float) -> dict[str, dict[str, Any]]:
    """Return ``{name: {"url", "size", "md5"}}`` for the files of a figshare article.

    Raises :class:`DatasetUnavailableError` when the API cannot be reached or answers badly.
    """
    try:
        with urllib.request.urlopen(api_url, timeout=timeout_s) as resp:
            meta = json.load(resp)
    except (urllib.error.URLError, TimeoutError, ConnectionError, OSError) as exc:
        raise DatasetUnavailableError(f"figshare API {api_url} unreachable: {exc}") from exc
    except ValueError as exc:
        raise DatasetUnavailableError(f"figshare API {api_url} returned non-JSON: {exc}") from exc
    try:
        return {
            f["name"]: {"url": f["download_url"], "size": int(f["size"]), "md5": f["computed_md5"]}
            for f in meta["files"]
        }
    except (KeyError, TypeError) as exc:
        raise DatasetUnavailableError(f"figshare API {api_url}: unexpected answer ({exc})") from exc


def _download_figshare(cfg: DatasetConfig, staging: Path) -> dict[str, dict[str, Any]]:
    listing = query_figshare(cfg.api_url, cfg.timeout_s)
    missing = [f for f in cfg.required_files if f not in listing]
    if missing:
        raise DatasetUnavailableError(
            f"figshare article {cfg.figshare_article} lists no {missing} (has {sorted(listing)})"
        )
    records: dict[str, dict[str, Any]] = {}
    downloader = pooch.HTTPDownloader(timeout=cfg.timeout_s, progressbar=False)
    for name in cfg.files:
        if name not in listing:
            continue  # optional documentation file absent from this version of the article
        entry = listing[name]
        try:
            path = pooch.retrieve(
                entry["url"],
                known_hash=f"md5:{entry['md5']}",
                fname=name,
                path=staging,
                downloader=downloader,
            )
        except ValueError as exc:  # pooch: hash mismatch (the bad file is deleted by pooch)
            raise ChecksumError(name, "md5", entry["md5"], _actual_from_pooch(exc)) from exc
        except OSError as exc:  # requests' ConnectionError/Timeout derive from OSError
            raise DatasetUnavailableError(f"download of {entry['url']} failed: {exc}") from exc
        records[name] = {"url": entry["url"], "path": Path(path)}
    return records


def _actual_from_pooch(exc: Exception) -> str:
    m = re.search(r"\(([0-9a-f]{32})\)\s+of downloaded file", str(exc))
    return m.group(1) if m else f"unknown ({exc})"


# --------------------------------------------------------------------------------------------
# mirror
# --------------------------------------------------------------------------------------------


def resolve_mirror(
    cfg: DatasetConfig, base_dir: str | os.PathLike[str], env: Mapping[str, str]
) -> Path | None:
    """The mirror directory (env var first, then config); relative paths are on ``base_dir``."""
    raw = env.get(MIRROR_ENV_VAR) or cfg.mirror
    if not raw:
        return None
    p = Path(raw).expanduser()
    return (p if p.is_absolute() else Path(base_dir) / p).resolve()


def _copy_from_mirror(cfg: DatasetConfig, mirror: Path, staging: Path) -> dict[str, dict]:
    if not mirror.is_dir():
        raise DatasetUnavailableError(f"offline mirror {mirror} is not a directory")
    sums_path = mirror / SUMS_FILE
    if not sums_path.is_file():
        raise MirrorIncompleteError(f"offline mirror {mirror} has no {SUMS_FILE}")
    sums = read_sha256sums(sums_path)
    for name in cfg.required_files:
        if not (mirror / name).is_file():
            raise MirrorIncompleteError(f"offline mirror {mirror} lacks required file {name!r}")
        if name not in sums:
            raise MirrorIncompleteError(f"{sums_path} has no entry for required file {name!r}")
    records: dict[str, dict[str, Any]] = {}
    for name in cfg.files:
        src = mirror / name
        if not src.is_file():
            continue  # optional file (e.g. README.txt) not mirrored
        if name not in sums:
            raise MirrorIncompleteError(f"{sums_path} has no entry for {name!r}")
        dst = staging / name
        shutil.copyfile(src, dst)
        actual = file_hash(dst, "sha256")
        if actual != sums[name]:
            raise ChecksumError(name, "sha256", sums[name], actual)
        records[name] = {"url": src.resolve().as_uri(), "path": dst}
    return records


# --------------------------------------------------------------------------------------------
# entry point
# --------------------------------------------------------------------------------------------


def fetch_dataset(
    raw_dir: str | os.PathLike[str],
    dataset_cfg: Mapping[str, Any] | DatasetConfig,
    *,
    base_dir: str | os.PathLike[str] | None = None,
    env: Mapping[str, str] | None = None,
    log: Any = None,
) -> dict[str, Any]:
    """Download (or copy from the mirror), verify and install the dataset into ``raw_dir``.

    Writes ``parameters.csv``, ``flights.zip`` (and ``README.txt`` when available) and
    ``MANIFEST.json`` into ``raw_dir`` and returns the manifest. ``base_dir`` (default: the current
    directory, i.e. the repository root under Snakemake) anchors a relative mirror path; ``env``
    defaults to ``os.environ``. Raises a :class:`DatasetError` subclass on any failure, leaving
    ``raw_dir`` untouched.
    """
    cfg = (
        dataset_cfg
        if isinstance(dataset_cfg, DatasetConfig)
        else DatasetConfig.from_mapping(dataset_cfg)
    )
    env = os.environ if env is None else env
    base_dir = Path.cwd() if base_dir is None else Path(base_dir)
    say = log or (lambda msg: None)
    raw = Path(raw_dir)
    raw.mkdir(parents=True, exist_ok=True)
    mirror = resolve_mirror(cfg, base_dir, env)
    use_mirror_first = cfg.source == "mirror" or (cfg.source == "auto" and MIRROR_ENV_VAR in env)

    staging = Path(tempfile.mkdtemp(prefix=".staging-", dir=raw))
    try:
        if use_mirror_first:
            if mirror is None:
                raise DatasetUnavailableError("dataset.source is 'mirror' but no mirror is set")
            say(f"copying from offline mirror {mirror}")
            records, source = _copy_from_mirror(cfg, mirror, staging), "mirror"
        else:
            try:
                say(f"querying figshare {cfg.api_url} (timeout {cfg.timeout_s} s)")
                records, source = _download_figshare(cfg, staging), "figshare"
            except DatasetUnavailableError as exc:
                if cfg.source == "figshare":
                    raise
                if mirror is None or not mirror.is_dir():
                    raise DatasetUnavailableError(
                        f"{exc}; and no offline mirror to fall back to (dataset.mirror = "
                        f"{cfg.mirror!r} -> {mirror}; set {MIRROR_ENV_VAR} or dataset.mirror)"
                    ) from exc
                say(f"figshare unavailable ({exc}); falling back to mirror {mirror}")
                records, source = _copy_from_mirror(cfg, mirror, staging), "mirror"
        check = validate_dataset(records[PARAMETERS_FILE]["path"], records[FLIGHTS_FILE]["path"])
        files = {}
        for name, rec in sorted(records.items()):
            p = rec["path"]
            files[name] = {
                "url": rec["url"],
                "size": p.stat().st_size,
                "md5": file_hash(p, "md5"),
                "sha256": file_hash(p, "sha256"),
            }
        manifest = {
            "dataset": {
                "title": "Data Collected with Package Delivery Quadcopter Drone",
                "authors": "Rodrigues, T. A. et al.",
                "doi": "10.1184/R1/12683453",
                "paper_doi": "10.1038/s41597-021-00930-x",
                "figshare_article": cfg.figshare_article,
                "license": "CC BY 4.0",
            },
            "source": source,
            "api_url": cfg.api_url if source == "figshare" else None,
            "mirror": str(mirror) if source == "mirror" else None,
            "n_flights": check["n_flights"],
            "unlisted_members": check["unlisted_members"],
            "files": files,
        }
        for name, rec in records.items():
            os.replace(rec["path"], raw / name)
        write_json_atomic(raw / "MANIFEST.json", manifest)
        say(f"installed {sorted(records)} from {source}; {check['n_flights']} flights")
        return manifest
    finally:
        shutil.rmtree(staging, ignore_errors=True)


# --------------------------------------------------------------------------------------------
# versions: a failed re-download never touches the installed copy
# --------------------------------------------------------------------------------------------

#: Keys of the ``dataset`` section that do not change which files are retrieved.
_UNVERSIONED_KEYS = frozenset({"timeout_s"})
#: Sub-folder of the raw folder holding one verified download per dataset configuration.
VERSIONS_DIR = "versions"
MANIFEST_FILE = "MANIFEST.json"


def dataset_key(dataset_cfg: Mapping[str, Any], env: Mapping[str, str] | None = None) -> str:
    """Name of the version folder of a dataset configuration: ``<source>-<12 hex digits>``.

    The digits are the SHA-256 of the canonical JSON of the ``dataset`` section (without
    ``timeout_s``) and of :data:`MIRROR_ENV_VAR`; changing the mirror, the source or the file
    list gives a new folder, so the download into it cannot delete an earlier verified copy.
    """
    env = os.environ if env is None else env
    ident = {k: dataset_cfg[k] for k in sorted(dataset_cfg) if k not in _UNVERSIONED_KEYS}
    ident[MIRROR_ENV_VAR] = env.get(MIRROR_ENV_VAR)
    digest = hashlib.sha256(json.dumps(ident, sort_keys=True).encode("utf-8")).hexdigest()
    return f"{dataset_cfg['source']}-{digest[:12]}"


def install_dataset(version_dir: str | os.PathLike[str], raw_dir: str | os.PathLike[str]) -> dict:
    """Install a verified download (``version_dir``, written by :func:`fetch_dataset`) into
    ``raw_dir``: every file of its manifest is checked against the manifest's sha256 first, then
    hard-linked (copied across file systems) into place atomically, ``MANIFEST.json`` last.

    Raises:
        ChecksumError: a file of the version differs from its manifest; ``raw_dir`` untouched.
    """
    src, dst = Path(version_dir), Path(raw_dir)
    manifest = json.loads((src / MANIFEST_FILE).read_text(encoding="utf-8"))
    names = sorted(manifest["files"])
    for name in names:
        actual = file_hash(src / name, "sha256")
        if actual != manifest["files"][name]["sha256"]:
            raise ChecksumError(str(src / name), "sha256", manifest["files"][name]["sha256"], actual)
    dst.mkdir(parents=True, exist_ok=True)
    for name in [*names, MANIFEST_FILE]:
        tmp = dst / f".{name}.installing"
        tmp.unlink(missing_ok=True)
        try:
            os.link(src / name, tmp)
        except OSError:
            shutil.copy2(src / name, tmp)
        os.replace(tmp, dst / name)
    return manifest
