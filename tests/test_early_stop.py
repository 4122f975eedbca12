"""Each point stops once its stored values are determined (issue 22), and the numbers stay those of the full run.

- the stop tests (kernels.steady.periodic_settled, and thesis_decided for thesis mode) against their NumPy twins;
- thesis-mode averages bit-identical with and without the early stop, exact-mode averages within steady_rtol;
- thesis mode stops as soon as its status is decided, ahead of the exact mode's K successive passes;
- points that share a geometry share its packed arrays, with the same numbers as unshared copies;
- the thread split (api.simulation.run_blocks) covers every point once; parallel_map keeps the items' order.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import threading

import numpy as np
import pytest
from conftest import DEG, integrate_point
from reference import periodic_settled_numpy, thesis_decided_numpy

from rftcore import Conditions, SolverSettings, Status, four_spoke, superball, sweep
from rftcore.api.packing import pack
from rftcore.api.simulation import parallel_map, run_blocks
from rftcore.kernels.layout import M_E, M_T, M_X, N_MARKER, S_RUN_T_END, S_T_END
from rftcore.kernels.steady import periodic_settled, thesis_decided

MARS = dict(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)  # Table 2.3


def _markers(t, x, e):
    m = np.zeros((64, N_MARKER))
    m[: t.size, M_T], m[: t.size, M_X], m[: t.size, M_E] = t, x, e
    return m


def _random_markers(rng, drift=0.0):
    """(n, periods, t, x, e): markers of v near 1 m/s and P near 5 W, noisy or not, v drifting by ``drift`` per s."""
    n = int(rng.integers(3, 30))
    periods = int(rng.integers(1, 5))
    t = np.cumsum(rng.uniform(0.5, 1.5, n))
    v = 1.0 + rng.choice([0.0, 1e-5, 1e-3]) * rng.normal(size=n) + drift * t
    p = 5.0 + rng.choice([0.0, 1e-5, 1e-3]) * rng.normal(size=n)
    x = np.concatenate([[0.0], np.cumsum(v[1:] * np.diff(t))])
    e = np.concatenate([[0.0], np.cumsum(p[1:] * np.diff(t))])
    return n, periods, t, x, e


def test_stop_test_matches_its_twin():
    rng = np.random.default_rng(22)
    outcomes = set()
    for _ in range(400):
        n, periods, t, x, e = _random_markers(rng, drift=rng.choice([0.0, 1e-4]))
        t_cap = t[-1] + rng.choice([0.0, 5.0, 50.0])
        got = periodic_settled(_markers(t, x, e), n, periods, 1e-3, 1e-3, 1e-2, t_cap)
        assert got == periodic_settled_numpy(t, x, e, periods, 1e-3, 1e-3, 1e-2, t_cap)
        outcomes.add(got)
    assert outcomes == {True, False}  # both branches exercised


def test_thesis_decision_matches_its_twin():
    rng = np.random.default_rng(2215)
    outcomes = set()
    for _ in range(600):
        n, periods, t, x, e = _random_markers(rng)
        # thesis windows off the settled values by about the transient threshold (1e-2), near it and far from it
        v_th, p_th = 1.0 * (1 + rng.choice([-1, 1]) * rng.uniform(0, 0.03)), 5.0 * (1 + rng.uniform(-0.03, 0.03))
        transient_rtol = float(rng.choice([0.0, 1e-2]))
        args = (periods, 1e-3, 1e-3, 1e-2, v_th, p_th, transient_rtol)
        got = thesis_decided(_markers(t, x, e), n, *args)
        assert got == thesis_decided_numpy(t, x, e, *args)
        outcomes.add(got)
    assert outcomes == {True, False}


def test_a_slow_drift_is_not_settled_however_small_per_window():
    # a window of short intervals (a polygon's segment crossings) drifting 2e-4 per window: 2e-4 < steady_rtol,
    # but at that rate the average moves 1e-2 by the end of the run
    t = np.arange(13) * 0.01
    v = 0.2 * (1.0 + 2e-4 * np.arange(13) / 4)
    x = np.concatenate([[0.0], np.cumsum(v[1:] * 0.01)])
    e = x * 10.0
    assert not periodic_settled(_markers(t, x, e), 13, 4, 1e-3, 0.0, 0.0, 2.0)
    assert periodic_settled(_markers(t, x, e), 13, 4, 1e-3, 0.0, 0.0, t[-1])  # at its cap the check alone decides


def test_thesis_mode_stops_once_its_status_is_decided():
    # the thesis window at crossings 1..2: in the start-up transient of the heavy wheel, settled for the light one
    g = four_spoke(150 * DEG, 0.1, segments_per_bar=15)
    conds = [Conditions(**{**MARS, "mass": m}) for m in (20.0, 120.0)]
    kw = dict(averaging="thesis", crossings=(1, 2))
    full = sweep(g, conds, SolverSettings(**kw, stop_early=False))
    stop = sweep(g, conds, SolverSettings(**kw))
    assert list(full["status"]) == list(stop["status"]) == [Status.OK, Status.TRANSIENT]
    for key in ("v_avg", "power_avg", "thesis_status", "thesis_v_avg", "thesis_power_avg", "t_first", "t_last"):
        np.testing.assert_array_equal(stop[key], full[key])
    # the exact mode's answer needs K successive passes; the thesis mode's status is decided at the first
    exact = sweep(g, conds, SolverSettings(averaging="exact", crossings=(1, 2)))
    assert (stop["n_rhs"] < exact["n_rhs"]).all() and (stop["n_rhs"] < 0.8 * full["n_rhs"]).all()


@pytest.mark.parametrize("averaging", ["thesis", "exact"])
def test_the_mars_point_stops_early_with_the_same_numbers(averaging):
    g, c = four_spoke(150 * DEG, 0.1, segments_per_bar=15), Conditions(**MARS)
    full = sweep(g, c, SolverSettings(averaging=averaging, stop_early=False))
    stop = sweep(g, c, SolverSettings(averaging=averaging))
    assert stop["n_rhs"][0] < 0.5 * full["n_rhs"][0] and stop["t_reached"][0] < 0.5 * full["t_reached"][0]
    for key in ("status", "thesis_status", "thesis_v_avg", "thesis_power_avg"):
        assert stop[key][0] == full[key][0]  # the thesis window: the same steps up to crossing 6
    if averaging == "thesis":
        assert stop["v_avg"][0] == full["v_avg"][0] and stop["power_avg"][0] == full["power_avg"][0]
    else:
        assert abs(stop["v_avg"][0] / full["v_avg"][0] - 1) <= 1e-3
        assert abs(stop["power_avg"][0] / full["power_avg"][0] - 1) <= 1e-3
        assert stop["v_avg"][0] != full["v_avg"][0]  # a different (earlier) window


def test_a_point_that_never_settles_runs_to_its_cap():
    # a runaway wheel (drawbar beyond what it can pull) gets no early answer
    g, c = four_spoke(150 * DEG, 0.1, segments_per_bar=15), Conditions(**{**MARS, "drawbar": 1e6})
    r = sweep(g, c, SolverSettings(averaging="exact"))
    assert r["status"][0] == Status.RUNAWAY


def test_shared_geometries_are_packed_once_with_the_same_numbers():
    g = four_spoke(160 * DEG, 0.1, segments_per_bar=10)
    conds = [Conditions(**{**MARS, "omega": w}) for w in (0.3, 0.45, 0.6)]
    solver = SolverSettings(averaging="exact")
    args = pack([g] * 3, conds, solver)
    assert args["seg_x"].size == g.n_segments and list(args["geometry_index"]) == [0, 0, 0]
    copies = [copy.deepcopy(g) for _ in conds]
    assert pack(copies, conds, solver)["seg_x"].size == 3 * g.n_segments
    shared, apart = sweep(g, conds, solver), sweep(copies, conds, solver)
    for key in shared:
        np.testing.assert_array_equal(shared[key], apart[key])
    mixed = [g, superball(1.5, 0.1, n_segments=40), g]
    assert list(pack(mixed, conds, solver)["geometry_index"]) == [0, 1, 0]


@pytest.mark.parametrize("threads, block", [(1, None), (2, None), (3, None), (2, 5)])
def test_the_thread_split_covers_every_point_once(threads, block):
    n = 203
    seen = np.zeros(n, dtype=int)
    lock = threading.Lock()

    def work(start, stop):
        assert 0 <= start < stop <= n and (block is None or stop - start <= block)
        with lock:
            seen[start:stop] += 1

    finish = run_blocks(n, threads, work, block)
    assert len(finish) == threads and all(math.isfinite(f) for f in finish)
    assert (seen == 1).all()


@pytest.mark.parametrize("threads", [1, 2, 3])
def test_parallel_map_returns_the_results_in_the_items_order(threads):
    items = list(range(7))
    done = []
    second_done = threading.Event()

    def work(i):
        if i == 0 and threads > 1:  # the first item finishes only after the second: they run side by side
            assert second_done.wait(10.0)
        done.append(i)
        if i == 1:
            second_done.set()
        return i * i

    assert parallel_map(work, items, threads) == [i * i for i in items]
    assert sorted(done) == items
    assert done.index(1) < done.index(0) if threads > 1 else done == items


def test_a_wheel_without_periods_stops_at_a_settled_checkpoint():
    # a round wheel with no period markers (symmetry 0): the settled check of the last quarter against the one
    # before, tried at 1/4 and 1/2 of the run (layout.SETTLED_STOP_FRACTIONS), where it passes here
    g = dataclasses.replace(superball(1.0, 0.25, n_segments=100), symmetry=0)
    c = Conditions(omega=3.0, mass=68.0, width=0.01)
    solver = dict(averaging="exact", contact_smoothing=1e-4, exact_turns=16.0)
    full = sweep(g, c, SolverSettings(**solver, stop_early=False))
    stop = sweep(g, c, SolverSettings(**solver))
    assert full["status"][0] == stop["status"][0] == Status.OK and stop["n_markers"][0] == 0
    t_cap = full["t_reached"][0]
    assert stop["t_last"][0] == pytest.approx(0.5 * t_cap) and stop["t_first"][0] == pytest.approx(0.375 * t_cap)
    assert stop["n_rhs"][0] < 0.6 * full["n_rhs"][0]
    for key in ("v_avg", "power_avg"):
        assert abs(stop[key][0] / full[key][0] - 1) <= 1e-3


def test_the_exact_stop_needs_k_consecutive_passes_replayed_against_its_twin():
    # The full run's ev markers, replayed: after each new marker the twin's periodicity test passes or not; the run
    # must stop at the first marker that completes K passes in a row (a failure resets the count), no sooner.
    # A long-spoked wheel at 0.6 and 1 rad/s, whose windows pass, fail and pass again as it settles (one at 1 rad/s,
    # 20 kg, never passes K times in a row and runs to its cap).
    g = four_spoke(100 * DEG, 0.5, segments_per_bar=12)
    conds = [Conditions(**{**MARS, "omega": w, "mass": m}) for w in (0.6, 1.0) for m in (20.0, 50.0, 90.0)]
    args = pack([g] * len(conds), conds, SolverSettings(averaging="exact"))
    interrupted = capped = 0
    for i in range(len(conds)):
        code, n_lin, n_ev, ev = integrate_point(args, i, stop_early=False)[:4]
        assert code == 0 and n_lin == n_ev
        k, last = int(args["periods"][i]), int(args["last"][i])
        t_cap = max(args["solver_rows"][i, S_T_END], args["solver_rows"][i, S_RUN_T_END])
        twin = dict(periods=k, steady_rtol=args["steady_rtol"][i], v_floor=args["v_floor"][i])
        twin.update(p_floor=args["p_floor"][i], t_cap=t_cap)
        expected, passes, verdicts = None, 0, []
        for n in range(last, n_ev + 1):  # the check runs once the thesis window's crossing V is found
            ok = periodic_settled_numpy(ev[:n, M_T], ev[:n, M_X], ev[:n, M_E], **twin)
            verdicts.append(ok)
            passes = passes + 1 if ok else 0
            if passes >= k:
                expected = n
                break
        seen = "".join("P" if v else "." for v in verdicts)
        interrupted += "P." in seen  # a pass that a failure reset before the stop
        code_s, _, n_ev_s, ev_s, _, t_s = integrate_point(args, i, stop_early=True)
        assert code_s == 0
        if expected is None:
            assert n_ev_s == n_ev, seen  # never K in a row: the run goes to its cap
            capped += 1
        else:
            assert n_ev_s == expected, seen
            np.testing.assert_array_equal(ev_s, ev[:expected])  # the same steps up to the stop
            assert ev[expected - 1, M_T] <= t_s and (expected == n_ev or t_s < ev[expected, M_T])
    assert interrupted >= 4 and capped == 1  # passes reset before the stop: the rule's "in a row" is what is tested
