"""Results archives: one deterministic .tar.gz of a run's cubes, tables, figures, config and versions.

Every member sits under one top folder named like the archive
(``<name>-<version>-<config hash>/``)::

    MANIFEST.sha256     sha256sum lines ("<64 hex>  <path>") for every other member
    config.yaml         the resolved config the results were made with
    medium.json         the medium of config["medium"] in full (coefficients, scale, source, what was checked)
    versions.txt        Python and every installed distribution, name==version
    results/...         the selected files of the results folder, paths kept

The same inputs give the same bytes: members are sorted, owners, modes and
times are fixed, and the gzip header carries no name or time.  After
``tar xzf``, ``sha256sum -c MANIFEST.sha256`` inside the top folder checks the
files; :func:`verify_archive` does that and more without extracting, and
:func:`open_archive` hands the NetCDF files back as xarray Datasets.
See ``docs/archive.md``.
"""

from __future__ import annotations

import contextlib
import fnmatch
import gzip
import hashlib
import io
import json
import os
import platform
import re
import sys
import tarfile
import tempfile
import zlib
from importlib import metadata
from pathlib import Path, PurePosixPath

from rftcore import __version__
from rftcore.model.media import medium
from rftcore.output.files import atomic_path, write_log
from rftcore.output.netcdf import host_numerics

MANIFEST = "MANIFEST.sha256"
CONFIG = "config.yaml"
MEDIUM = "medium.json"  # the run's medium in full (rftcore.model.media.Medium.record)
VERSIONS = "versions.txt"
RESULTS = "results"
#: File-name patterns packed by default: cubes and other NetCDF, tables, figures.
INCLUDE = ("*.nc", "*.csv", "*.md", "*.png", "*.pdf", "*.html")
#: Folders never packed: per-job chunks (merged into the cubes), logs and per-job timings (they differ run to run).
EXCLUDE_DIRS = ("chunks", "logs", "benchmarks")
_MTIME = 0  # fixed member times: the archive's bytes depend on content only
_LINE = re.compile(r"^([0-9a-f]{64}) [ *](.+)$")  # sha256sum's text and binary forms
_BLOCK = 1 << 20


def _plain(value):
    """The config as plain JSON/YAML types (tuples, NumPy scalars and arrays, paths)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    if hasattr(value, "tolist"):  # NumPy scalar or array
        return _plain(value.tolist())
    return value


def _medium_record(config: dict) -> bytes:
    return (json.dumps(medium(config["medium"]).record(), sort_keys=True, indent=1) + "\n").encode("utf-8")


def config_hash(config: dict) -> str:
    """sha256 of the config's canonical JSON (sorted keys, no spaces), first 12 hex digits."""
    text = json.dumps(_plain(config), sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:12]


def archive_name(config: dict, version: str, name: str = "rft-wheels") -> str:
    """``<name>-<version>-<config hash 12 hex>.tar.gz``."""
    return f"{name}-{version}-{config_hash(config)}.tar.gz"


def versions_text() -> str:
    """The interpreter and every installed distribution as ``name==version``, sorted by name."""
    seen = {}
    for dist in metadata.distributions():
        name = dist.metadata["Name"]
        if name:
            seen.setdefault(re.sub(r"[-_.]+", "-", name).lower(), f"{name}=={dist.version}")
    lines = [
        f"# python {platform.python_version()} ({platform.python_implementation()}) "
        f"on {sys.platform}-{platform.machine()}",
        f"# host numerics {json.dumps(host_numerics(), sort_keys=True)}",
        *(seen[k] for k in sorted(seen)),
    ]
    return "\n".join(lines) + "\n"


def _selected(results_dir: Path, include, skip: Path | None, only=None) -> list[tuple[str, Path]]:
    """(archive path, file) of every file to pack, sorted by archive path; ``only`` (paths) limits them to those."""
    keep = None if only is None else {Path(p).resolve() for p in only}
    picked = []
    for root, dirs, files in os.walk(results_dir):
        # Hidden entries include atomic_path's half-written ".name.part" files.
        dirs[:] = [d for d in dirs if d not in EXCLUDE_DIRS and not d.startswith(".")]
        for fname in files:
            path = Path(root) / fname
            if fname.startswith(".") or fname.endswith(".log") or not path.is_file():
                continue
            if (skip is not None and path.resolve() == skip) or (keep is not None and path.resolve() not in keep):
                continue
            if any(fnmatch.fnmatch(fname, pattern) for pattern in include):
                picked.append((f"{RESULTS}/{path.relative_to(results_dir).as_posix()}", path))
    return sorted(picked)


def _sha256_file(path: Path) -> tuple[str, int]:
    digest = hashlib.sha256()
    size = 0
    with open(path, "rb") as fh:
        while block := fh.read(_BLOCK):
            digest.update(block)
            size += len(block)
    return digest.hexdigest(), size


class _HashingReader:
    """A file wrapper that hashes what tarfile reads, to catch a file changed while being packed."""

    def __init__(self, fh):
        self.fh = fh
        self.digest = hashlib.sha256()

    def read(self, n=-1):
        data = self.fh.read(n)
        self.digest.update(data)
        return data


def _info(name: str, size: int) -> tarfile.TarInfo:
    info = tarfile.TarInfo(name)
    info.size = size
    info.mtime = _MTIME
    info.mode = 0o644
    info.uid = info.gid = 0
    info.uname = info.gname = ""
    return info


def write_archive(
    results_dir, out_path, config: dict, name: str = "rft-wheels", include=INCLUDE, log=None, only=None
) -> Path:
    """Pack ``results_dir`` into a deterministic .tar.gz at ``out_path``; returns its path.

    ``out_path`` may be an existing folder: the archive then gets
    :func:`archive_name` inside it.  ``include`` lists file-name patterns;
    ``chunks/``, ``logs/`` and ``benchmarks/`` folders, ``*.log`` and hidden files are skipped.
    ``only`` (paths; the workflow's: its products) packs those of the files alone, so that a file left over from
    an earlier config (an entry renamed since) is not archived as if this run had made it.
    The archive is written atomically.
    """
    results_dir = Path(results_dir)
    if not results_dir.is_dir():
        raise ValueError(f"results_dir = {str(results_dir)!r}: not a folder")
    if not isinstance(config, dict):
        raise ValueError(f"config = {config!r}: must be a dict (the resolved config)")
    out_path = Path(out_path)
    if out_path.is_dir():
        out_path = out_path / archive_name(config, __version__, name)
    if not out_path.name.endswith(".tar.gz"):
        raise ValueError(f"out_path = {str(out_path)!r}: must end in .tar.gz")
    top = out_path.name[: -len(".tar.gz")]
    files = _selected(results_dir, tuple(include), out_path.resolve(), only)
    if not files:
        raise ValueError(f"results_dir = {str(results_dir)!r}: no files matching {list(include)}")

    import yaml

    extra = {
        CONFIG: yaml.safe_dump(_plain(config), sort_keys=False, allow_unicode=True).encode("utf-8"),
        VERSIONS: versions_text().encode("utf-8"),
        **({MEDIUM: _medium_record(config)} if "medium" in config else {}),
    }
    digests = {k: (hashlib.sha256(v).hexdigest(), len(v)) for k, v in extra.items()}
    for arcname, path in files:
        digests[arcname] = _sha256_file(path)
    order = [*extra, *(a for a, _ in files)]
    manifest = "".join(f"{digests[a][0]}  {a}\n" for a in order).encode("utf-8")
    with atomic_path(out_path) as tmp, open(tmp, "wb") as raw:
        with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=_MTIME, compresslevel=6) as gz:
            with tarfile.open(fileobj=gz, mode="w", format=tarfile.PAX_FORMAT) as tar:
                # The manifest first, so that a reader streaming the archive knows every checksum in advance.
                for arcname, data in ((MANIFEST, manifest), *extra.items()):
                    tar.addfile(_info(f"{top}/{arcname}", len(data)), io.BytesIO(data))
                for arcname, path in files:
                    with open(path, "rb") as fh:
                        reader = _HashingReader(fh)
                        tar.addfile(_info(f"{top}/{arcname}", digests[arcname][1]), reader)
                    if reader.digest.hexdigest() != digests[arcname][0]:
                        raise RuntimeError(f"{path}: changed while being archived")
    if log is not None:
        write_log(log, f"{out_path}: {len(order) + 1} files, {out_path.stat().st_size / 1e6:.1f} MB\n")
    return out_path


def _parse_manifest(text: str, problems: list) -> dict[str, str]:
    listed = {}
    for number, line in enumerate(text.splitlines(), 1):
        match = _LINE.match(line)
        if not match:
            problems.append(f"{MANIFEST}: line {number} is not '<sha256>  <path>'")
        elif match.group(2) in listed:
            problems.append(f"{match.group(2)}: listed twice in {MANIFEST}")
        else:
            listed[match.group(2)] = match.group(1)
    return listed


def _relative(member_name: str, top: str | None):
    """(top folder, path inside it) of a member, or None for a name that escapes the archive."""
    parts = PurePosixPath(member_name).parts
    if not parts or member_name.startswith("/") or ".." in parts or (top is not None and parts[0] != top):
        return None
    return parts[0], "/".join(parts[1:])


def _scan(path, on_netcdf=None):
    """Read every member once: (problems, manifest {path: sha256}, digests {path: sha256}, order).

    ``on_netcdf(rel, file)`` is called with a temporary copy of each .nc
    member; its return value (an error text or None) is kept per path.
    """
    problems, digests, order, nc_errors = [], {}, [], {}
    manifest_text, top = None, None
    try:
        tar = tarfile.open(path, "r:gz")
    except (OSError, tarfile.TarError, EOFError) as exc:
        return [f"{path}: not a readable .tar.gz ({exc})"], {}, {}, [], {}
    with tar, tempfile.TemporaryDirectory(prefix="rft-archive-") as scratch:
        try:
            for member in tar:
                names = _relative(member.name, top)
                if names is None:
                    problems.append(f"{member.name}: outside the archive's top folder")
                    continue
                top, rel = names
                if member.isdir():
                    continue
                if not member.isfile() or not rel:
                    problems.append(f"{rel or member.name}: not a regular file")
                    continue
                if rel in digests or (rel == MANIFEST and manifest_text is not None):
                    problems.append(f"{rel}: appears twice in the archive")
                    continue
                fh = tar.extractfile(member)
                if rel == MANIFEST:
                    manifest_text = fh.read().decode("utf-8", errors="replace")
                    continue
                digest = hashlib.sha256()
                copy = Path(scratch) / f"{len(order)}.nc" if rel.endswith(".nc") and on_netcdf is not None else None
                with open(copy, "wb") if copy is not None else contextlib.nullcontext() as out:
                    while block := fh.read(_BLOCK):
                        digest.update(block)
                        if out is not None:
                            out.write(block)
                digests[rel] = digest.hexdigest()
                order.append(rel)
                if copy is not None:  # NetCDF needs a real file to open
                    nc_errors[rel] = on_netcdf(rel, copy)
                    copy.unlink()
        except (OSError, tarfile.TarError, EOFError, zlib.error) as exc:
            problems.append(f"{path}: archive is damaged after {len(order)} members ({exc})")
    if manifest_text is None:
        problems.insert(0, f"{MANIFEST}: missing")
        return problems, {}, digests, order, nc_errors
    listed = _parse_manifest(manifest_text, problems)
    return problems, listed, digests, order, nc_errors


def _can_open(rel, copy):
    import xarray as xr

    try:
        with xr.open_dataset(copy, engine="netcdf4") as ds:
            ds.load()
    except Exception as exc:  # any failure to read is the finding
        return f"{type(exc).__name__}: {exc}"
    return None


def inspect_archive(path) -> tuple[list[str], list[str]]:
    """(problems, files listed in the manifest); see :func:`verify_archive`."""
    problems, listed, digests, order, nc_errors = _scan(path, _can_open)
    problems += _member_problems(order, listed, digests, nc_errors)
    problems += [f"{rel}: listed in {MANIFEST} but not in the archive" for rel in listed if rel not in digests]
    return problems, list(listed)


def _member_problems(members, listed, digests, nc_errors) -> list[str]:
    """Per member: unlisted in the manifest, checksum mismatch, or a .nc that does not open."""
    problems = []
    for rel in members:
        if rel not in listed:
            problems.append(f"{rel}: in the archive but not listed in {MANIFEST}")
        elif digests[rel] != listed[rel]:
            problems.append(f"{rel}: sha256 mismatch (manifest {listed[rel][:12]}..., content {digests[rel][:12]}...)")
        elif nc_errors.get(rel):
            problems.append(f"{rel}: does not open with xarray ({nc_errors[rel]})")
    return problems


def verify_archive(path) -> list[str]:
    """Every problem of an archive, each starting with the file it concerns; empty when all is well.

    Checks that it reads as a .tar.gz under one top folder, that every
    member's sha256 matches ``MANIFEST.sha256``, that every listed file is
    present and nothing unlisted is, and that every .nc opens with xarray.
    """
    return inspect_archive(path)[0]


def open_archive(path) -> dict:
    """The archive's NetCDF files as xarray Datasets loaded into memory, keyed by their path inside it.

    Each file's checksum is compared with the manifest; a mismatch, an
    unlisted or unreadable .nc, a missing manifest or a damaged archive raises
    ValueError (run :func:`verify_archive` for the full list).
    """
    import xarray as xr

    datasets = {}

    def load(rel, copy):
        try:
            datasets[rel] = xr.load_dataset(copy, engine="netcdf4")
        except Exception as exc:  # reported below, with the file's name
            return f"{type(exc).__name__}: {exc}"
        return None

    if not Path(path).is_file():
        raise OSError(f"{path}: no such file")
    problems, listed, digests, order, nc_errors = _scan(path, load)
    problems += _member_problems([rel for rel in order if rel.endswith(".nc")], listed, digests, nc_errors)
    if problems:
        raise ValueError(problems[0])
    return datasets
