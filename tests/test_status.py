"""Failed points are NaN plus a status, never an exception; sweeps are deterministic."""

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import DEG

from rftcore import Conditions, SolverSettings, Status, cylinder, four_spoke, simulate, sweep


@pytest.fixture(scope="module")
def wheel():
    return four_spoke(150 * DEG, 0.1), Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)


def assert_failed(result, status):
    assert result.status == status
    assert math.isnan(result.v_avg) and math.isnan(result.power_avg)


def test_too_short_for_the_crossings(wheel):
    # thesis mode: crossing V is not reached within its 5 s, so there is no thesis window; the run goes on to the
    # exact mode's duration (to check the window), and the settled average of that run is the answer
    r = simulate(*wheel, SolverSettings(duration=5.0))
    assert r.status == Status.OK and r.thesis_status == Status.TOO_FEW_CROSSINGS
    assert math.isnan(r.thesis_v_avg) and r.t_first > 5.0 and math.isfinite(r.v_avg)
    # exact mode, 20 s: five crossings, too few for two windows of four periods; the quarters of the run (the
    # fallback) disagree: the wheel is still in its start-up
    assert_failed(simulate(*wheel, SolverSettings(averaging="exact", duration=20.0)), Status.NO_STEADY_STATE)


def test_wheel_sinks_below_the_limit(wheel):
    g, c = wheel
    heavy = Conditions(omega=c.omega, mass=5000.0, width=0.2, gravity=3.71)
    assert_failed(simulate(g, heavy, SolverSettings(sink_limit=0.05)), Status.SANK)


def test_step_budget(wheel):
    assert_failed(simulate(*wheel, SolverSettings(max_steps=50)), Status.STEP_BUDGET)


def test_cylinder_under_the_leading_edge_rule_gets_no_traction():
    # at the edge midpoints of a regular polygon rotation is tangential, so n.v depends on the axle velocity
    # alone (section 2.2 rule): the spinning cylinder digs in place and cannot push itself along (docs/model.md)
    g = cylinder(0.08, 200)
    c = Conditions(omega=30 * DEG, mass=4.0, width=0.15, drawbar=2.0, initial_axle_height=-0.02)
    # It used to be "ok" (v 3e-7 m/s) from a thesis window of 3.5 microseconds: crossings of contact chatter.
    # A round wheel has no period, so no crossing is a period marker; resolving its settled motion under the step
    # rule collapses the step (issue 15): never ok.
    r = simulate(g, c, SolverSettings(duration=20.0, max_steps=100_000))
    assert_failed(r, Status.STEP_BUDGET)
    assert r.thesis_status == Status.STEP_BUDGET and r.n_markers == 0


def test_no_steady_state_when_windows_disagree(wheel):
    # a transient window judged with an impossible tolerance
    r = simulate(*wheel, SolverSettings(averaging="exact", steady_rtol=1e-12))
    assert_failed(r, Status.NO_STEADY_STATE)
    assert math.isfinite(r.v_drift)


def test_sweep_mixes_good_and_failed_points_and_is_thread_independent(wheel):
    g, c = wheel
    conds = [c, Conditions(omega=c.omega, mass=5000.0, width=0.2, gravity=3.71), c]
    geoms = [g, g, four_spoke(200 * DEG, 0.1)]
    solver = SolverSettings(sink_limit=0.05)
    one = sweep(geoms, conds, solver, threads=1, chunk=1)
    two = sweep(geoms, conds, solver, threads=2, chunk=1)
    np.testing.assert_array_equal(one["status"], [0, Status.SANK, 0])
    for key in one:
        np.testing.assert_array_equal(one[key], two[key])
    assert np.isnan(one["v_avg"][1]) and np.isfinite(one["v_avg"][[0, 2]]).all()


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"rtol": 0.0}, "rtol"),
        ({"rtol": 1.0}, "rtol"),
        ({"atol": -1.0}, "atol"),
        ({"crossings": (6, 3)}, "crossings"),
        ({"averaging": "mean"}, "averaging"),
        ({"duration": float("nan")}, "duration"),
        ({"refine": 0}, "refine"),
        ({"steady_rtol": 2.0}, "steady_rtol"),
        ({"contact_smoothing": -1.0}, "contact_smoothing"),
        ({"direction_smoothing": float("nan")}, "direction_smoothing"),
    ],
)
def test_bad_solver_settings_name_the_field(wheel, kwargs, field):
    with pytest.raises(ValueError, match=field):
        simulate(*wheel, SolverSettings(**kwargs))


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"mass": -1.0}, "mass"),
        ({"mass": float("nan")}, "mass"),
        ({"width": 0.0}, "width"),
        ({"omega": float("inf")}, "omega"),
        ({"gravity": 0.0}, "gravity"),
        ({"spring_mass": -1.0}, "spring_mass"),
    ],
)
def test_bad_conditions_name_the_field(wheel, kwargs, field):
    g, c = wheel
    bad = Conditions(**{**c.__dict__, **kwargs})
    with pytest.raises(ValueError, match=field):
        simulate(g, bad)


_RUN_ONE = """
import json, math
from rftcore import Conditions, SolverSettings, four_spoke, simulate, superball
deg = math.pi / 180
mars = Conditions(omega=25 * deg, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
runs = [simulate(four_spoke(150 * deg, 0.1), mars),
        simulate(superball(1.5, 0.1, 80), Conditions(omega=1.0, mass=5.0, width=0.15),
                 SolverSettings(duration=8.0, contact_smoothing=1e-3))]
print(json.dumps([[r.n_steps, r.v_avg.hex(), r.power_avg.hex()] for r in runs]))
"""


def test_compiled_and_cached_kernels_give_identical_numbers(tmp_path):
    """A fresh compile (first run of a clean clone) and the cached machine code (every later run) agree bit for bit.

    Vectorised, reassociated sums could differ between two compilations of the same source; this catches it.
    """
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"))
    root = Path(__file__).resolve().parents[1]
    runs = [
        subprocess.run([sys.executable, "-c", _RUN_ONE], env=env, cwd=root, capture_output=True, text=True, check=True)
        for _ in range(2)
    ]
    fresh, cached = (json.loads(r.stdout) for r in runs)
    assert fresh == cached
    assert any((tmp_path / "cache").rglob("*.nbi"))  # the second run did load a cache
