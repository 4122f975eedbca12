"""The workflow on a real single-node SLURM through `profiles/slurm` (snakemake-executor-plugin-slurm).

A module-scoped fixture starts munged, slurmctld and slurmd on this machine (tests/slurm_cluster.py;
Debian's slurm-wlm and munge, installed with apt-get when missing) and stops them afterwards. The tiny
config (tests/workflow_runs.py) then runs through the profile, with one broken chunk beside it and
--keep-going: the cubes must equal those of the session's local run (conftest's tiny_run, built in the
meantime), and the failed job must fail the workflow and be named with its logs (one run for both).

In CI (CI=true) these tests never skip: they install what is missing (CI runs as root) or fail.
Elsewhere they skip, saying why, where root or apt-get is missing.

This cluster has no accounting database, so `sacct` fails: the executor is told to query job states
with squeue (its default is sacct, which on such a cluster would never see a job finish), and to poll
soon after submitting so that the small jobs of the tiny config do not wait 40 s each.
"""

import json
import os
import re
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import xarray as xr
from slurm_cluster import install_packages, single_node_cluster, why_unavailable
from workflow_runs import ROOT, SWEEP_STUDIES, TINY, snakemake, workdir

IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
PROFILE = ROOT / "profiles/slurm"
CUBES = [f"results/{study}/cube.nc" for study in SWEEP_STUDIES]
BROKEN = "results/four_spoke/chunks/0099.nc"  # chunk 99 of a one-chunk sweep: the job raises IndexError
TEST_CLUSTER = (
    "--profile",
    str(PROFILE),
    "--slurm-status-command",
    "squeue",  # no slurmdbd here, so no sacct
    "--slurm-init-seconds-before-status-checks",
    "5",
)


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    reason = why_unavailable()
    if reason:
        if IN_CI:
            pytest.fail(f"CI=true, but no SLURM can be started on this machine: {reason}")
        pytest.skip(f"no single-node SLURM: {reason}")
    install_packages()
    with single_node_cluster(tmp_path_factory.mktemp("slurm")) as cluster:
        yield cluster


@pytest.fixture(scope="module")
def slurm_run(slurm, request, tmp_path_factory):
    """The tiny config's cubes and one broken chunk through the SLURM profile, with --keep-going; meanwhile the
    session's local run of the tiny config (``tiny_run``, -c2), which the SLURM cubes must equal."""
    remote = workdir(tmp_path_factory.mktemp("on_slurm"), TINY)
    started = time.monotonic()
    with ThreadPoolExecutor(1) as pool:  # the SLURM run mostly waits on squeue polls: overlap the two
        slurm_job = pool.submit(
            snakemake, remote, *TEST_CLUSTER, "--keep-going", "--retries", "0", *CUBES, BROKEN, check=False
        )
        local = request.getfixturevalue("tiny_run")  # built now unless an earlier module asked for it
        out = slurm_job.result()
    print(f"tiny cubes through SLURM beside the local run: {time.monotonic() - started:.0f} s")
    return local, remote, out


def test_a_failing_job_fails_the_workflow_and_names_its_logs(slurm_run):
    _, _, out = slurm_run
    text = out.stdout + out.stderr
    assert out.returncode != 0, text[-3000:]
    error = text[text.index("Error in rule sweep_chunk") :]
    assert "results/logs/four_spoke/chunk_0099.log" in error, error  # the rule's log
    slurm_log = re.search(r"\S*/slurm_logs/rule_sweep_chunk/four_spoke_0099/\d+\.log", error)
    assert slurm_log, error  # the SLURM job's log, kept because the job failed
    assert "IndexError" in Path(slurm_log.group()).read_text()  # the job's traceback


def test_every_other_job_ran_on_slurm_and_completed(slurm, slurm_run):
    _, _, out = slurm_run
    text = out.stdout + out.stderr
    jobs = re.findall(r"submitted with SLURM jobid (\d+)", text)
    # the cache warm-up, one chunk per study (chunk_size 5000 from the profile), one cube (group) job per
    # study, and the broken chunk
    assert len(jobs) == 1 + 2 * len(SWEEP_STUDIES) + 1, text[-3000:]
    states = slurm.run("squeue", "--noheader", "--states=all", "--format=%T", "--jobs", ",".join(jobs)).stdout
    assert sorted(states.split()) == ["COMPLETED"] * (len(jobs) - 1) + ["FAILED"], states


def test_cubes_on_slurm_equal_the_local_ones(slurm_run):
    local, remote, _ = slurm_run
    for study in SWEEP_STUDIES:
        cube = f"results/{study}/cube.nc"
        with xr.open_dataset(local / cube) as a, xr.open_dataset(remote / cube) as b:
            assert json.loads(b.attrs["config_json"])["chunk_size"] == 5000 and b.attrs["date_created"]
            xr.testing.assert_identical(a.drop_attrs(), b.drop_attrs())  # data and variable attributes
