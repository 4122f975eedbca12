"""No confident nonsense (issue 15): ``ok`` means the averages of the settled motion, or the point is not ok.

- Contact chatter is no period: crossings closer than a small fraction of the rotational period are dropped, and
  a round wheel (no period) has none; where the markers cannot define a window the settled average of the last
  quarter of the run (against the quarter before) is the answer.
- A wheel that never settles is RUNAWAY; a thesis window in the start-up transient is TRANSIENT, numbers kept.
- A seeded battery of random wheels: no ok answer that a converged run contradicts.

The NumPy twins of the new kernel functions are in ``tests/reference.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import DEG, integrate_point
from reference import accepted_crossings_numpy, exact_average_numpy, settled_average_numpy, thesis_check_numpy

from rftcore import Conditions, SolverSettings, Status, cylinder, four_spoke, simulate, superball, sweep, triangle_wheel
from rftcore.api.packing import min_period, pack
from rftcore.kernels.batch import run_trajectory
from rftcore.kernels.layout import N_MARKER, N_TIME_MARKS, S_MIN_PERIOD
from rftcore.kernels.steady import exact_average, settled_average, thesis_check

# The converged reference: exact mode, the contact rule regularised, a tolerance 1000x tighter than A.1's.
REFERENCE = dict(averaging="exact", contact_smoothing=1e-4, rtol=1e-7)
# "Contradicts": |v - v_ref| > 2% |v_ref| + 0.2% omega R_outer, or |P - P_ref| > 2% |P_ref| + 0.2% omega m g R_outer,
# against a reference that is ok; or an ok answer where the reference runs away, sinks or blows up.
REL, FLOOR = 0.02, 2e-3
DEFINITE_FAILURES = {Status.RUNAWAY, Status.SANK, Status.NON_FINITE}


def contradicts(status, v, p, ref_status, v_ref, p_ref, geometry, conditions) -> bool:
    if status != Status.OK:
        return False
    if ref_status in DEFINITE_FAILURES:
        return True
    if ref_status != Status.OK:
        return False  # no converged run to contradict it (counted apart)
    scale = conditions.omega * geometry.outer_radius
    return bool(
        abs(v - v_ref) > REL * abs(v_ref) + FLOOR * scale
        or abs(p - p_ref) > REL * abs(p_ref) + FLOOR * scale * conditions.mass * conditions.gravity
    )


# --- the kernels against their NumPy twins ---

_NAMES = {s: s.name.lower() for s in Status}


def test_settled_average_and_thesis_check_match_their_twins():
    rng = np.random.default_rng(7)
    for _ in range(300):
        t = np.sort(rng.uniform(1.0, 10.0, 3))
        v = rng.normal(0.0, 0.2, 2) * rng.choice([1.0, 1e-3])
        p = rng.uniform(0.1, 10.0, 2) * rng.choice([1.0, 1e-4])  # near-zero power too, where p_floor decides
        x = np.array([0.0, v[0] * (t[1] - t[0]), v[0] * (t[1] - t[0]) + v[1] * (t[2] - t[1])])
        e = np.array([0.0, p[0] * (t[1] - t[0]), p[0] * (t[1] - t[0]) + p[1] * (t[2] - t[1])])
        tm = np.zeros((N_TIME_MARKS, N_MARKER))
        tm[:, 0], tm[:, 1], tm[:, 2] = t, x, e
        rtol, vf, pf = rng.choice([1e-3, 1e-1]), 1e-4, 1e-3
        k = settled_average(tm, rtol, vf, pf)
        name, tv, tp, tdv, tdp = settled_average_numpy(tm, rtol, vf, pf)
        assert _NAMES[Status(k[0])] == name
        np.testing.assert_allclose([k[1], k[2], k[9], k[10]], [tv, tp, tdv, tdp], rtol=1e-12, atol=1e-15)
        vt, pt = k[1] * (1 + rng.normal(0, 0.02)), k[2] * (1 + rng.normal(0, 0.02))
        for settled in (Status.OK, Status.NO_STEADY_STATE):
            got = thesis_check(vt, pt, int(settled), k[1], k[2], 0.01, vf, pf)
            assert _NAMES[Status(got)] == thesis_check_numpy(vt, pt, _NAMES[settled], k[1], k[2], 0.01, vf, pf)
    tm[1, 0] = math.nan  # a missing time marker (the run stopped first)
    assert settled_average(tm, 1e-3, 1e-4, 1e-3)[0] == Status.TOO_FEW_CROSSINGS


def test_exact_average_matches_its_twin_in_a_wrapped_ring_buffer():
    """The settled (exact-mode) average over whole periods, against the twin: near-zero speeds (where the floors
    decide), windows that agree and ones that do not, and a ring buffer that has wrapped."""
    rng = np.random.default_rng(11)
    for _ in range(300):
        periods = int(rng.integers(1, 6))
        n = int(rng.integers(2 * periods - 1, 4 * periods + 8))
        dt = rng.uniform(0.1, 1.0, n)
        t = np.cumsum(dt)
        v = rng.choice([0.2, 1e-5]) * (1.0 + rng.choice([1e-5, 1e-2]) * rng.normal(0, 1, n))
        p = rng.uniform(1.0, 10.0) * (1.0 + rng.choice([1e-5, 1e-2]) * rng.normal(0, 1, n))
        x, e = np.cumsum(v * dt), np.cumsum(p * dt)
        cap = int(rng.choice([n + 3, 2 * periods + 1]))  # the buffer holds all, or only the last 2 periods + 1
        ring = np.full((cap, N_MARKER), np.nan)
        for i in range(n):
            ring[i % cap, :3] = t[i], x[i], e[i]
            ring[i % cap, 3:5] = 0.1 * t[i], 0.01 * t[i]
        rtol, vf, pf = rng.choice([1e-3, 1e-1]), 1e-4, 1e-3
        k = exact_average(ring, n, periods, rtol, vf, pf)
        twin = exact_average_numpy(np.column_stack([t, x, e]), periods, rtol, vf, pf)
        assert _NAMES[Status(k[0])] == twin[0]
        if twin[0] != "too_few_crossings":
            got = [k[1], k[2], k[9], k[10], k[7], k[8]]
            np.testing.assert_allclose(got, twin[1:], rtol=1e-9, atol=1e-12)
            np.testing.assert_allclose(k[3:5], [0.1, 0.01], rtol=1e-9)  # mean axle height and depth of the window


def test_settled_average_calls_a_backwards_acceleration_runaway():
    t = np.array([5.0, 7.5, 10.0])
    tm = np.zeros((N_TIME_MARKS, N_MARKER))
    tm[:, 0] = t
    tm[:, 1] = -0.5 * 0.3 * t**2  # constant deceleration: v = -0.3 t
    tm[:, 2] = t
    assert settled_average(tm, 1e-3, 1e-4, 1e-3)[0] == Status.RUNAWAY
    assert settled_average_numpy(tm, 1e-3, 1e-4, 1e-3)[0] == "runaway"
    tm[:, 1] = 0.5 * 0.3 * t**2  # forwards: a wheel still speeding up, not a runaway
    assert settled_average(tm, 1e-3, 1e-4, 1e-3)[0] == Status.NO_STEADY_STATE


def _trajectory(geometry, conditions, solver, keep_all=False):
    a = pack([geometry], [conditions], solver)
    row = a["solver_rows"][0].copy()
    if keep_all:
        row[S_MIN_PERIOD] = 0.0
    args = [a[k] for k in ("body_x", "body_z", "seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx")]
    code, n, t, y, lin, n_lin, ev, n_ev = run_trajectory(
        a["y0"][0], row, *args, a["seg_nz"], a["solid"][0], a["params"][0], a["coeffs"][0], 4096, 2_000_000
    )
    assert n < 2_000_000 and n_lin <= 4096
    vz = y[:n, 1]
    up = np.nonzero((vz[:-1] < 0) & (vz[1:] > 0))[0]
    crossings = t[up] - vz[up] * (t[up + 1] - t[up]) / (vz[up + 1] - vz[up])  # eqs. 1.17-1.20
    return crossings, lin[:n_lin, 0], row[S_MIN_PERIOD]


def test_marker_filter_matches_its_twin_on_a_chattering_superball():
    # issue 15's superball under the thesis' step rule: v_z chatters about zero at t = 2.373 s, where the old
    # thesis window (crossings 3..6) lay, 4 microseconds long.  The steps of the thesis-mode run (duration 4 pi).
    g, c = superball(2.0, 0.1), Conditions(omega=1.0, mass=5.0, width=0.15)
    solver = SolverSettings(averaging="exact", duration=4 * math.pi, max_steps=340_000)
    crossings, markers, shortest = _trajectory(g, c, solver)
    assert shortest == pytest.approx(1e-3 * 2 * math.pi / 4)
    # a burst of crossings in about 11 microseconds: chatter (8 of them on one machine, 7 on another, whose numpy
    # rounds a few ulps differently)
    assert len(crossings) >= 5 and crossings[-1] - crossings[0] < 2e-5
    np.testing.assert_allclose(markers, accepted_crossings_numpy(crossings, shortest), rtol=1e-12)
    np.testing.assert_allclose(markers, crossings[:1], rtol=1e-12)  # one marker is left of them
    _, everything, _ = _trajectory(g, c, solver, keep_all=True)
    np.testing.assert_allclose(everything, crossings, rtol=1e-12)


def test_symmetry_and_shortest_period():
    assert four_spoke(150 * DEG, 0.1).symmetry == 4 and four_spoke(150 * DEG, 0.1, n_treads=3).symmetry == 3
    assert triangle_wheel(0.5, 1.0, 0.17).symmetry == 4 and superball(2.0, 0.1).symmetry == 4
    assert superball(1.0, 0.1).symmetry == 4  # the superball study's chi = 1 keeps its crossings (bit-identical)
    assert cylinder(0.1).symmetry == 0 and cylinder(0.1).scaled(2.0).symmetry == 0
    assert min_period(cylinder(0.1), 1.0, 1e-3) == math.inf
    assert min_period(four_spoke(150 * DEG, 0.1), 2.0, 1e-3) == pytest.approx(1e-3 * 2 * math.pi / 8)


# --- the wheels ---


def test_cylinder_is_never_ok_from_chatter():
    # issue 15: "ok" with v 2.8e-7 m/s over 4.6-7.2 microseconds, or NaN after 78,924 crossings
    g, c = cylinder(0.1), Conditions(omega=1.0, mass=5.0, width=0.15)
    budget = dict(max_steps=100_000)  # the step collapses (docs/model.md): a smaller budget fails the same way
    ref = simulate(g, c, SolverSettings(**REFERENCE, **budget))
    for mode in ("thesis", "exact"):
        r = simulate(g, c, SolverSettings(averaging=mode, **budget))
        assert r.n_markers == 0  # a round wheel has no period: no crossing is a period marker
        assert r.status != Status.OK or not contradicts(
            r.status, r.v_avg, r.power_avg, ref.status, ref.v_avg, ref.power_avg, g, c
        )
        if ref.status != Status.OK:
            assert r.status != Status.OK


def test_superball_without_smoothing_settles():
    # issue 15: "ok" over a 4-microsecond window; now the chatter is dropped and the periods define the window
    g, c = superball(2.0, 0.1), Conditions(omega=1.0, mass=5.0, width=0.15)
    r = simulate(g, c, SolverSettings(averaging="exact"))
    ref = simulate(g, c, SolverSettings(**REFERENCE))
    assert ref.status == Status.OK and r.status == Status.OK
    assert r.t_first > 0.5 * r.t_reached  # the last periods of the run, not microseconds
    assert not contradicts(r.status, r.v_avg, r.power_avg, ref.status, ref.v_avg, ref.power_avg, g, c)
    assert abs(r.v_avg / ref.v_avg - 1) < 2e-3
    # its thesis window (crossings 3..6) lies in the start-up: flagged, numbers kept
    assert r.thesis_status == Status.TRANSIENT and abs(r.thesis_v_avg / r.v_avg - 1) > 0.01


@pytest.mark.parametrize("averaging", ["thesis", "exact"])
def test_runaway_wheel(averaging):
    # issue 15: drawbar 1e6 N, "ok" with v -50333.9 m/s, slip 260549
    g, c = four_spoke(150 * DEG, 0.1), Conditions(omega=1.0, mass=50.0, width=0.2, drawbar=1e6)
    r = simulate(g, c, SolverSettings(averaging=averaging))
    assert r.status == Status.RUNAWAY and r.thesis_status == Status.RUNAWAY
    assert math.isnan(r.v_avg) and math.isnan(r.slip) and r.t_reached < 0.01


def test_the_runaway_limit_is_on_the_axle_speed_not_only_its_forward_part():
    # dropped from 2 m in Mars gravity the axle falls at up to 3.9 m/s while it moves forwards at under omega R,
    # 0.005 m/s: a user's limit of 1 m/s must end the fall; 5 m/s, above the fall's speed, must not
    g = four_spoke(150 * DEG, 0.1)
    c = Conditions(omega=0.05, mass=50.0, width=0.2, gravity=3.71, initial_axle_height=2.0)
    fell = simulate(g, c, SolverSettings(averaging="exact", runaway_speed=1.0))
    assert fell.status == Status.RUNAWAY and math.isnan(fell.v_avg)
    # ended in the air: after free fall reached 1 m/s (v / g, checked at step ends), before the spokes land (1.01 s)
    assert 1.0 / 3.71 < fell.t_reached < 1.0
    landed = simulate(g, c, SolverSettings(averaging="exact", runaway_speed=5.0))
    assert landed.status != Status.RUNAWAY and landed.t_reached > 1.0


def test_thesis_window_in_the_transient_is_flagged_with_its_numbers():
    g, c = four_spoke(250 * DEG, 0.1), Conditions(omega=1.0, mass=20.0, width=0.1)
    thesis = simulate(g, c, SolverSettings())
    exact = simulate(g, c, SolverSettings(averaging="exact"))
    assert thesis.status == Status.TRANSIENT and thesis.thesis_status == Status.TRANSIENT
    assert thesis.v_avg == thesis.thesis_v_avg and thesis.power_avg == thesis.thesis_power_avg  # kept
    assert math.isfinite(thesis.v_avg) and math.isfinite(thesis.slip)
    assert thesis.t_last < 4 * math.pi / c.omega  # the thesis' window, within its two turns
    # the drifts are the thesis window minus the settled average, which exact mode reports (ok)
    assert exact.status == Status.OK and exact.thesis_status == Status.TRANSIENT
    assert exact.thesis_v_avg == thesis.v_avg and exact.thesis_power_avg == thesis.power_avg
    settled_p = thesis.power_avg - thesis.power_drift
    assert abs(settled_p / exact.power_avg - 1) < 1e-3 and abs(thesis.power_drift) > 0.01 * abs(settled_p)


# --- the battery ---


def battery(seed=15, n=24):
    """n random wheels, the four designs in turn: 3-200 kg, 0.5-7 rad/s, Earth, Mars and Moon, drawbar <= 0.2 m g."""
    rng = np.random.default_rng(seed)
    wheels = []
    for i in range(n):
        design = ("four-spoke", "triangle", "superball", "cylinder")[i % 4]
        size = rng.uniform(0.05, 0.3)
        if design == "four-spoke":
            g = four_spoke(rng.uniform(90, 270) * DEG, size)
        elif design == "triangle":
            g = triangle_wheel(rng.uniform(0.1, 0.9) * size, size, rng.uniform(-0.3, 0.3) * size)
        elif design == "superball":
            g = superball(rng.uniform(0.5, 2.5), size)
        else:
            g = cylinder(size)
        mass = float(np.exp(rng.uniform(math.log(3.0), math.log(200.0))))
        gravity = (9.81, 3.71, 1.62)[i % 3]
        c = Conditions(
            omega=rng.uniform(0.5, 7.0),
            mass=mass,
            width=rng.uniform(0.05, 0.3),
            gravity=gravity,
            drawbar=rng.uniform(0.0, 0.2) * mass * gravity,
        )
        wheels.append((g, c))
    return wheels


def test_whole_period_windows_that_disagree_are_never_rescued_by_the_quarters():
    """Exact mode averages whole periods; the last-quarter average is the fallback only where a run has too few
    period markers.  Among these four-spokes some have their markers and last two period windows that disagree by
    more than steady_rtol, while their last quarters agree (132 deg on one machine; 126 and 129 deg on another, whose
    numpy rounds a few ulps differently): taking the quarters on any failed window check (a mutation test tried it)
    reports them ok."""
    c = Conditions(omega=3.0, mass=68.0, width=0.01)
    angles = np.arange(124.0, 135.0)
    geometries = [four_spoke(a * DEG, 0.5) for a in angles]
    args = pack(geometries, [c] * len(angles), SolverSettings(averaging="exact"))
    r = sweep(geometries, [c] * len(angles), SolverSettings(averaging="exact"))
    witnesses = 0
    for i in range(len(angles)):
        code, _, n_ev, ev, tm, _ = integrate_point(args, i, stop_early=True)
        markers = np.zeros((n_ev + 1, N_MARKER))
        markers[:n_ev] = ev
        check = (args["steady_rtol"][i], args["v_floor"][i], args["p_floor"][i])
        windows = exact_average(markers, n_ev, int(args["periods"][i]), *check)[0]
        quarters = settled_average(tm, *check)[0]
        if code == Status.OK and windows == Status.NO_STEADY_STATE and quarters == Status.OK:
            witnesses += 1
            assert r["status"][i] == Status.NO_STEADY_STATE and r["n_markers"][i] > 20
            assert math.isnan(r["v_avg"][i]) and math.isnan(r["power_avg"][i])
            assert abs(r["v_drift"][i]) > 0 and math.isfinite(r["thesis_v_avg"][i])  # diagnostics, thesis window kept
    assert witnesses >= 1


def test_battery_has_no_ok_answer_that_a_converged_run_contradicts():
    wheels = battery()
    geometries, conditions = [g for g, _ in wheels], [c for _, c in wheels]
    # solid wheels with the superball study's ramp (the step rule costs 1e6 steps a run); a 2e5-step budget keeps
    # the battery short: a point that needs more is STEP_BUDGET, which is never ok
    budget = dict(contact_smoothing=1e-4, max_steps=200_000)
    ref = sweep(geometries, conditions, SolverSettings(**{**REFERENCE, **budget}), threads=2, chunk=1)
    verified = 0
    for averaging in ("thesis", "exact"):
        r = sweep(geometries, conditions, SolverSettings(averaging=averaging, **budget), threads=2, chunk=1)
        for i, (g, c) in enumerate(wheels):
            status, ref_status = Status(int(r["status"][i])), Status(int(ref["status"][i]))
            args = (r["v_avg"][i], r["power_avg"][i], ref_status, ref["v_avg"][i], ref["power_avg"][i], g, c)
            assert not contradicts(status, *args), (averaging, i, g.design, c, status, *args[:5])
            verified += status == Status.OK and ref_status == Status.OK
            if status != Status.OK:
                assert math.isnan(r["v_avg"][i]) or status == Status.TRANSIENT
    assert verified >= 24  # of 48 answers, at least half are ok and checked against an ok reference
