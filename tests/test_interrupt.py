"""Interrupted runs: SIGKILL the whole Snakemake process group mid-sweep, then unlock, rerun and compare.

The interrupted run is killed once the first chunk file exists (the tiny
four-spoke sweep in chunks of two points: four chunk jobs at -c2) and before
the cube exists. Then: every NetCDF
under ``results/`` opens whole (atomic writes), a writer killed inside
``rftcore.output.files.atomic_path`` leaves only a hidden ``.NAME.*.part`` that no rule,
cube or archive reads, Snakemake refuses to start until ``--unlock``, the
rerun (``--rerun-incomplete``) runs only the missing chunks, and its chunk
files are byte-identical and its cubes identical to an uninterrupted run's
(global attributes with timestamps aside; that run goes on in a thread beside
this one). README.md, "Interrupted runs", states the procedure.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import xarray as xr
from workflow_runs import SNAKEMAKE, TINY, planned_jobs, snakemake, workdir

ROOT = Path(__file__).resolve().parents[1]
CONFIG = {**TINY, "chunk_size": 2}  # four_spoke: 8 points -> 4 chunks of 2
TARGETS = ["results/four_spoke/cube.nc"]
N_CHUNKS = 4
TIMESTAMP_ATTRS = ("history", "date_created")  # the only global attributes that differ between runs


def without_timestamps(ds: xr.Dataset) -> xr.Dataset:
    return ds.drop_attrs(deep=False).assign_attrs({k: v for k, v in ds.attrs.items() if k not in TIMESTAMP_ATTRS})


def chunk_files(path: Path) -> list[Path]:
    return sorted((path / "results").glob("*/chunks/[0-9][0-9][0-9][0-9].nc"))


@pytest.fixture
def reference(tmp_path_factory):
    """An uninterrupted run of the same config, in a thread: call the fixture's value to wait for it."""
    path = workdir(tmp_path_factory.mktemp("uninterrupted"), CONFIG)
    with ThreadPoolExecutor(1) as pool:
        job = pool.submit(snakemake, path, "-c2", *TARGETS)
        yield lambda: (job.result(), path)[1]


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def start_killable(path: Path) -> subprocess.Popen:
    env = dict(os.environ, NUMBA_CACHE_DIR=os.environ.get("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache")))
    return subprocess.Popen(
        [*SNAKEMAKE, "--directory", str(path), "--configfile", str(path / "tiny.yaml"), "-c2", *TARGETS],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=env,
        start_new_session=True,
    )  # its own process group: snakemake and every job it spawns


def kill_group(proc: subprocess.Popen):
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:  # every job of the group is gone: nothing writes after this
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
    raise AssertionError("processes of the killed group are still running")


def killed_writer(target: Path):
    """A process killed by SIGKILL inside atomic_path, after writing half a NetCDF file."""
    code = (
        "import os, signal, sys\n"
        "from rftcore.output.files import atomic_path\n"
        "with atomic_path(sys.argv[1]) as tmp:\n"
        "    tmp.write_bytes(b'\\x89HDF\\r\\n\\x1a\\n' + bytes(512))\n"
        "    os.kill(os.getpid(), signal.SIGKILL)\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(target)], capture_output=True, cwd=ROOT)
    assert out.returncode == -signal.SIGKILL


def test_sigkill_mid_sweep_then_unlock_rerun_gives_the_uninterrupted_cubes(tmp_path, reference):
    path = workdir(tmp_path, CONFIG)
    proc = start_killable(path)
    deadline = time.monotonic() + 300
    while not chunk_files(path):
        assert proc.poll() is None, "snakemake ended before the first chunk was written"
        assert time.monotonic() < deadline, "no chunk file after 300 s"
        time.sleep(0.02)
    kill_group(proc)
    assert proc.returncode == -signal.SIGKILL
    done = chunk_files(path)
    assert 1 <= len(done) < N_CHUNKS
    assert not any((path / t).exists() for t in TARGETS), "killed too late: a cube exists"

    # 1. Nothing under results/ is a truncated NetCDF: every .nc opens whole; temporary files are hidden .part files.
    for nc in (path / "results").rglob("*.nc"):
        with xr.open_dataset(nc) as ds:
            assert ds.sizes["point"] == 2 and "status" in ds, nc
    real_parts = sorted(p.name for p in (path / "results").rglob("*.part"))
    assert all(name.startswith(".") for name in real_parts), real_parts

    # 2. A writer killed inside atomic_path: no cube.nc, only a hidden .part, which nothing downstream reads.
    cube = path / "results/four_spoke/cube.nc"
    killed_writer(cube)
    assert not cube.exists()
    (part,) = [p for p in cube.parent.glob(".cube.nc.*.part")]

    # 3. A plain rerun refuses to start: on the killed run's lock, or first (when the kill came after a chunk
    # file was renamed into place but before Snakemake recorded the job as done) on that "incomplete" file.
    plain = snakemake(path, "-c2", *TARGETS, check=False)
    text = plain.stdout + plain.stderr
    assert plain.returncode != 0
    if "Incomplete files:" in text:
        assert "--rerun-incomplete" in text
        incomplete = [line.strip() for line in text.split("Incomplete files:")[1].splitlines() if line.strip()]
        assert set(incomplete) <= {str(p.relative_to(path)) for p in done}, incomplete
    else:
        assert "Directory cannot be locked" in text and "--unlock" in text, text[-2000:]
        incomplete = []
    snakemake(path, "--unlock", "-c1")  # a core count is needed: the experiments rule takes workflow.cores

    # 4. The rerun keeps the finished chunks and runs the rest (incomplete ones included), then the cube.
    rerun = snakemake(path, "-c2", "--rerun-incomplete", *TARGETS)
    assert planned_jobs(rerun.stdout + rerun.stderr) == {
        "sweep_chunk": N_CHUNKS - len(done) + len(incomplete),
        "sweep_cube": 1,
    }

    # 5. Identical to the uninterrupted run: every chunk file byte for byte, every cube but for timestamps.
    reference = reference()
    assert [p.relative_to(path) for p in chunk_files(path)] == [
        p.relative_to(reference) for p in chunk_files(reference)
    ]
    for p in chunk_files(reference):
        assert sha256(p) == sha256(path / p.relative_to(reference)), p
    for target in TARGETS:
        with xr.open_dataset(reference / target) as a, xr.open_dataset(path / target) as b:
            xr.testing.assert_identical(without_timestamps(a), without_timestamps(b))
            assert set(a.attrs) == set(b.attrs)
        log = (path / target).parent.parent / "logs" / Path(target).parts[1] / "cube.log"
        assert "ok:" in log.read_text()

    # The stale .part is still there, hidden: never an output, never archived.
    from rftcore.output.archive import INCLUDE, _selected

    assert part.exists() and part.name.startswith(".")
    archived = [name for name, _ in _selected(path / "results", INCLUDE, None)]
    assert "results/four_spoke/cube.nc" in archived and not any(name.endswith(".part") for name in archived)
    assert sorted(p.name for p in (path / "results").rglob("*.part")) == sorted([part.name, *real_parts])


def test_ctrl_c_stops_a_threaded_sweep_at_the_next_points_and_writes_nothing(tmp_path):
    # SIGINT (Ctrl-C) into `rft sweep --threads 2` once points are running: the threads take no further points,
    # the command says so in one line (exit 130, no traceback), and no cube or part file is left
    import threading

    out = tmp_path / "cube.nc"
    cmd = [sys.executable, "-m", "rftcore.cli", "sweep", "grousered", "--radius", "0.1", "--grousers", "12",
           "--grouser-height", "0.01", "--grouser-thickness", "0.005", "--tread-width", "0.15", "--mass",
           "5,10,20,40", "--omega", "1:4:0.1", "--threads", "2", "--output", str(out)]  # fmt: skip
    # SIGINT as a terminal delivers it, even where this test runs in the background (which ignores SIGINT, and a
    # Python started that way keeps ignoring it)
    restore = lambda: signal.signal(signal.SIGINT, signal.SIG_DFL)  # noqa: E731
    proc = subprocess.Popen(
        cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path, preexec_fn=restore
    )
    err, started = [], threading.Event()

    def read():
        for chunk in iter(lambda: proc.stderr.read(1), ""):
            err.append(chunk)
            if "points" in "".join(err[-12:]):
                started.set()

    reader = threading.Thread(target=read)
    reader.start()
    assert started.wait(timeout=300), "".join(err)
    proc.send_signal(signal.SIGINT)
    proc.wait(timeout=300)
    reader.join()
    text = "".join(err)
    counts = [int(c.split("/")[0]) for c in text.replace("\r", "\n").split() if c.endswith("/124")]
    assert proc.returncode == 130 and text.rstrip().endswith("rft sweep: interrupted"), text[-500:]
    assert "Traceback" not in text and counts and max(counts) < 124
    assert list(tmp_path.iterdir()) == []
