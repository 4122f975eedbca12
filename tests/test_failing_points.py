"""Failing points through the workflow: NaN plus the right status, counted in the logs, crossed on the figures.

Two tiny Snakemake runs with config overrides only (no kernel change):

- ``failing``: ``mass_study`` with ``drawbar: 1000`` N over mass [30, 300, 1e4] kg (30 kg is dragged backwards
  ever faster until the runaway speed limit stops it: ``runaway``; 300 kg still drives: ``ok``; 1e4 kg sinks ten
  outer radii, the default ``SolverSettings.sink_limit``: ``sank``), and ``superball`` with ``contact_smoothing: 0``
  (the thesis' step rule) and ``solver.max_steps: 20000`` (chi = 1 chatters: ``step_budget``; chi = 0.5 finishes,
  one of its thesis windows lying in the start-up transient: ``transient``).
- ``short``: ``four_spoke`` with ``solver.exact_turns: 1``, one turn where exact averaging needs
  2 periods + 1 = 9 crossings: the thesis window is ``too_few_crossings`` everywhere, the settled average falls back
  to the last quarter of the turn against the one before (one period each): ``ok`` at one point,
  ``no_steady_state`` at the others, and the study still writes its figures and tables.

The two runs go side by side (threads). Determinism: the failing run's chunks, rerun in this process with 1 and
2 threads and twice with 1, are bit-identical to each other and to the chunk files Snakemake wrote.
"""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from workflow_runs import TINY, snakemake, workdir

from rftcore.api.cubes import VARIABLES, run_chunk
from rftcore.model.status import Status
from rftcore.studies import products
from rftcore.studies.sweep_cubes import sweep_spec

FAILING = {
    **TINY,
    "chunk_size": 100,
    "solver": {"exact_turns": 5, "max_steps": 20000},
    "mass_study": {
        "bend_angle_deg": [150, 230],
        "omega": [4.0, 6.0],
        "length": 0.2,
        "mass": [30.0, 300.0, 10000.0],
        "drawbar": 1000.0,
    },
    "superball": {
        "chi": [0.5, 1.0],
        "omega": [4.0, 6.0],
        "radius": 0.15,
        "mass": 20.0,
        "n_segments": 40,
        "contact_smoothing": 0.0,
    },
}
SHORT = {**TINY, "chunk_size": 100, "solver": {"exact_turns": 1}}

# study -> (selection, expected statuses, expected thesis-window statuses): every point of the selection has one
EXPECTED = {
    "mass_study": [
        ({"mass": 30.0}, {Status.RUNAWAY}, {Status.RUNAWAY}),
        ({"mass": 300.0}, {Status.OK}, {Status.OK}),
        ({"mass": 10000.0}, {Status.SANK}, {Status.SANK}),
    ],
    "superball": [
        ({"chi": 0.5}, {Status.OK}, {Status.OK, Status.TRANSIENT}),
        ({"chi": 1.0}, {Status.STEP_BUDGET}, {Status.STEP_BUDGET}),
    ],
    "four_spoke": [({}, {Status.OK, Status.NO_STEADY_STATE}, {Status.TOO_FEW_CROSSINGS})],
}
THESIS_NUMBERS = {Status.OK, Status.TRANSIENT}  # thesis-window statuses whose numbers are kept
FAILED_VARIABLES = ("v_avg", "power_avg", "slip", "cost_of_transport", "sinkage_avg", "axle_height_avg")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    failing = workdir(tmp_path_factory.mktemp("failing"), FAILING)
    short = workdir(tmp_path_factory.mktemp("short"), SHORT)
    with ThreadPoolExecutor(2) as pool:  # snakemake raises unless the workflow succeeds
        jobs = [
            pool.submit(snakemake, failing, "-c2", "mass_study", "superball"),
            pool.submit(snakemake, short, "-c1", "four_spoke"),
        ]
        for job in jobs:
            job.result()
    return {"mass_study": failing, "superball": failing, "four_spoke": short}


def cube(runs, study) -> xr.Dataset:
    return xr.load_dataset(runs[study] / f"results/{study}/cube.nc")


@pytest.mark.parametrize("study", list(EXPECTED))
def test_workflow_finishes_every_output_of_a_study_with_failed_points(runs, study):
    config = json.loads(cube(runs, study).attrs["config_json"])  # the validated config the workflow ran
    for path in products(study, config, root=str(runs[study] / "results")):
        assert Path(path).stat().st_size > 0, path


@pytest.mark.parametrize("study", list(EXPECTED))
def test_failed_points_are_nan_with_their_status(runs, study):
    ds = cube(runs, study)
    found = set()
    for selection, statuses, thesis_statuses in EXPECTED[study]:
        part = ds.sel(selection)
        status = part["status"].values
        thesis_status = part["thesis_status"].values
        assert np.isin(status, list(statuses)).all(), (selection, status)
        assert np.isin(thesis_status, list(thesis_statuses)).all(), (selection, thesis_status)
        found |= set(np.unique(status))
        for name in FAILED_VARIABLES:  # NaN exactly where the point failed
            assert (np.isfinite(part[name].values) == (status == Status.OK)).all(), (selection, name)
        for name in ("thesis_v_avg", "thesis_power_avg"):  # the thesis window has its own status
            kept = np.isin(thesis_status, list(THESIS_NUMBERS))
            assert (np.isfinite(part[name].values) == kept).all(), (selection, name)
    assert found <= {s for _, ss, _ in EXPECTED[study] for s in ss} and Status.OK in found


def test_each_failure_is_the_one_intended(runs):
    mass = cube(runs, "mass_study")
    dragged = mass.sel(mass=30.0)  # dragged backwards by the drawbar until the runaway limit ends the run
    assert (dragged["t_reached"] < 0.9 * 5 * 2 * np.pi / dragged["omega"]).all()  # stopped before its 5 turns
    assert (mass.sel(mass=300.0)["v_avg"] > 0).all()  # heavy enough to pull 1000 N forwards
    sunk = mass.sel(mass=10000.0)
    assert (sunk["t_reached"] < 0.5 * 5 * 2 * np.pi / sunk["omega"]).all()  # stopped early, not at 5 turns
    ball = cube(runs, "superball")
    assert (ball.sel(chi=1.0)["n_steps"] == 20001).all() and (ball.sel(chi=0.5)["n_steps"] < 20000).all()
    short = cube(runs, "four_spoke")
    assert (short["n_markers"] < 2 * 4 + 1).all()  # exact averaging needs 2 periods + 1 crossings
    np.testing.assert_allclose(short["t_reached"], 2 * np.pi / short["omega"].broadcast_like(short["t_reached"]))


@pytest.mark.parametrize(
    "study, counts",
    [
        ("mass_study", {"ok": 4, "runaway": 4, "sank": 4}),
        ("superball", {"ok": 2, "step_budget": 2}),
        ("four_spoke", {"ok": 1, "no_steady_state": 7}),
    ],
)
def test_run_log_counts_points_per_status(runs, study, counts):
    log = (runs[study] / f"results/logs/{study}/cube.log").read_text()
    for status in Status:
        assert f"  {status.name.lower()}: {counts.get(status.name.lower(), 0)}\n" in log, log
    chunk_log = (runs[study] / f"results/logs/{study}/chunk_0000.log").read_text()
    assert all(f"{name} {n}" in chunk_log for name, n in counts.items()), chunk_log


def crosses(ax):
    """The grey failed-cell markers of a panel: (x, y) arrays, or None."""
    lines = [line for line in ax.get_lines() if line.get_marker() == "x"]
    assert len(lines) <= 1
    return (lines[0].get_xdata(), lines[0].get_ydata(), lines[0].get_label()) if lines else None


@pytest.mark.parametrize(
    "study, group, x",
    [("mass_study", "mass", "bend_angle"), ("superball", None, "chi"), ("four_spoke", None, "bend_angle")],
)
@pytest.mark.parametrize("name, status_name", [("v_avg", "status"), ("thesis_v_avg", "thesis_status")])
def test_contour_panels_cross_exactly_the_failed_cells(runs, study, group, x, name, status_name):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rftcore.output.figures.contours import contour_panel
    from rftcore.output.figures.style import RAD_TO_DEG

    ds = cube(runs, study)
    for sub in [ds.sel({group: v}) for v in ds[group].values] if group else [ds]:
        fig, ax = plt.subplots()
        contour_panel(ax, sub, name, x, "omega")
        # a transient thesis window keeps its values (drawn, with a white dot): not crossed out
        failed = ~sub[status_name].isin([Status.OK, Status.TRANSIENT]).transpose(x, "omega").values
        found = crosses(ax)
        plt.close(fig)
        if not failed.any():
            assert found is None
            continue
        xs = sub[x].values * (RAD_TO_DEG if sub[x].attrs["units"] == "rad" else 1.0)
        xx, yy = np.meshgrid(xs, sub["omega"].values, indexing="ij")
        assert found is not None, "failed cells not marked"
        np.testing.assert_allclose(found[0], xx[failed])
        np.testing.assert_allclose(found[1], yy[failed])
        assert found[2] == f"failed ({int(failed.sum())})"


@pytest.mark.parametrize("study", ["mass_study", "superball"])
def test_chunks_are_bit_identical_across_threads_repeats_and_the_workflow(runs, study):
    config = json.loads(cube(runs, study).attrs["config_json"])  # the validated config the workflow ran
    spec = sweep_spec(study, config)
    assert config["chunk_size"] >= spec.n_points  # one chunk: 0000.nc
    one, again, two = (run_chunk(spec, 0, spec.n_points, threads=t, progress=False) for t in (1, 1, 2))
    stored = xr.load_dataset(runs[study] / f"results/{study}/chunks/0000.nc")
    for name in VARIABLES:
        ref = one[name].values
        for other in (again[name].values, two[name].values):
            assert other.dtype == ref.dtype and other.tobytes() == ref.tobytes(), name  # bit for bit, NaNs included
        assert stored[name].dtype == ref.dtype, name
        np.testing.assert_array_equal(stored[name].values, ref, err_msg=name)  # exact; NaN where NaN
    assert (one["status"] != 0).any()  # failing points are part of what is compared
