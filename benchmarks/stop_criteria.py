"""How early could an exact-mode point stop?  Early-stop criteria replayed on points run to their cap.

Samples points of the superball and length-study sweeps (default settings: eight turns, steady_rtol 1e-3, K = 4
marker intervals per window), integrates each to its cap with ``stop_early`` off, and replays the window averages
of its ev markers under each criterion: where it would stop (fraction of the cap's time, the cost), how far its
answer lies from the capped run's, and how many statuses would change::

    python benchmarks/stop_criteria.py [N_POINTS] [SEED]

Criteria: ``current`` (the engine's: the periodicity check at half steady_rtol, and the last window difference as
a rate in time, extrapolated to the cap, within that too; K successive passes); ``plain`` (the check alone, K
passes: the issue's wording); ``long baseline f`` (the drift rate from the window at f of the time so far).
"""

from __future__ import annotations

import math
import sys

import numpy as np

from rftcore.api.packing import pack
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.trajectory import run_path
from rftcore.kernels.layout import M_E, M_T, M_X, S_T_END
from rftcore.kernels.steady import STOP_MARGIN
from rftcore.model.geometry import four_spoke, superball

PERIODS = 4
STEADY_RTOL = 1e-3
TURNS = 8.0
MASS, WIDTH = 68.0, 0.01  # the sweeps' defaults (config/config.yaml)
LENGTHS = (0.1, 0.25, 0.5, 0.75, 1.0, 1.25)


def ev_markers(geometry, conditions, solver):
    """The run's ev markers (time, x, energy), oldest first; the check's floors (v m/s, P W) and the cap (s), as
    the engine packs them."""
    ev = run_path(geometry, conditions, solver)[4]
    args = pack([geometry], [conditions], solver)
    floors = np.array([args["v_floor"][0], args["p_floor"][0]])
    return ev[:, [M_T, M_X, M_E]].copy(), floors, float(args["solver_rows"][0, S_T_END])


def sample(n: int, seed: int):
    """(name, markers, floors, cap) of n points, half superball and half length-study four-spoke."""
    rng = np.random.default_rng(seed)
    ball = SolverSettings(averaging="exact", exact_turns=TURNS, contact_smoothing=1e-4, stop_early=False)
    spoke = SolverSettings(averaging="exact", exact_turns=TURNS, stop_early=False)
    points = []
    for i in range(n):
        omega = 3.0 + 0.2 * rng.integers(0, 23)
        if i % 2 == 0:
            chi = 0.3 + 0.1 * rng.integers(0, 28)
            geometry, solver, name = superball(chi, 0.25, 200), ball, f"superball chi {chi:.1f}"
        else:
            theta, length = 5 * rng.integers(18, 72), LENGTHS[rng.integers(0, len(LENGTHS))]
            geometry, solver, name = four_spoke(math.radians(theta), length), spoke, f"four-spoke {theta} {length}"
        points.append((name, *ev_markers(geometry, Conditions(omega=omega, mass=MASS, width=WIDTH), solver)))
    return points


def _windows(markers):
    t, x, e = markers.T
    w = np.full((len(t), 2), np.nan)
    w[PERIODS:, 0] = (x[PERIODS:] - x[:-PERIODS]) / (t[PERIODS:] - t[:-PERIODS])
    w[PERIODS:, 1] = (e[PERIODS:] - e[:-PERIODS]) / (t[PERIODS:] - t[:-PERIODS])
    return t, w


def current(t, w, i, t_cap, tol):
    d = np.abs(w[i] - w[i - PERIODS])
    reach = max(0.0, t_cap - t[i]) / (0.5 * (t[i] - t[i - 2 * PERIODS]))
    return bool(np.all(d <= tol) and np.all(d * reach <= tol))


def plain(t, w, i, t_cap, tol):
    return bool(np.all(np.abs(w[i] - w[i - PERIODS]) <= tol))


def long_baseline(fraction):
    def criterion(t, w, i, t_cap, tol):
        if not plain(t, w, i, t_cap, tol):
            return False
        j = max(min(int(np.searchsorted(t, fraction * t[i])), i - PERIODS), 2 * PERIODS - 1)
        rate = np.abs(w[i] - w[j]) / (t[i] - t[j])
        return bool(np.all(rate * max(0.0, t_cap - t[i]) <= tol))

    return criterion


def _passes(w, i, floors) -> bool:
    """The exact-mode periodicity check (steady.exact_average) of the window ending at marker i."""
    return i >= 2 * PERIODS and bool(np.all(np.abs(w[i] - w[i - PERIODS]) <= STEADY_RTOL * (np.abs(w[i]) + floors)))


def replay(points, criterion) -> dict:
    fractions, errors, status_changes = [], [], 0
    for _, markers, floors, t_cap in points:
        t, w = _windows(markers)
        n = len(t)

        stop, streak = n - 1, 0
        for i in range(2 * PERIODS, n):
            tol = STOP_MARGIN * STEADY_RTOL * (np.abs(w[i]) + floors)
            streak = streak + 1 if criterion(t, w, i, t_cap, tol) else 0
            if streak >= PERIODS:
                stop = i
                break
        fractions.append(t[stop] / t_cap if stop < n - 1 else 1.0)
        if _passes(w, n - 1, floors) and _passes(w, stop, floors):
            errors.append(float(np.max(np.abs(w[stop] / w[n - 1] - 1))))
        status_changes += _passes(w, n - 1, floors) != _passes(w, stop, floors)
    fractions, errors = np.array(fractions), np.array(errors)
    return {
        "time": fractions.mean(),
        "time_superball": fractions[::2].mean(),
        "time_four_spoke": fractions[1::2].mean(),
        "max_change": errors.max(),
        "beyond_steady_rtol": int((errors > STEADY_RTOL).sum()),
        "status_changes": status_changes,
    }


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    n = int(argv[0]) if argv else 240
    seed = int(argv[1]) if len(argv) > 1 else 1
    points = sample(n, seed)
    print(f"{n} points (half superball, half four-spoke), run to {TURNS:g} turns; time = mean stop / cap")
    print(
        f"{'criterion':24s} {'time':>6s} {'superball':>9s} {'4-spoke':>8s} {'max change':>10s} {'> rtol':>6s} "
        f"{'status':>6s}"
    )
    criteria = [("current", current), ("plain", plain)]
    criteria += [(f"long baseline {f:g}", long_baseline(f)) for f in (0.25, 0.5, 0.75)]
    for name, criterion in criteria:
        r = replay(points, criterion)
        print(
            f"{name:24s} {r['time']:6.3f} {r['time_superball']:9.3f} {r['time_four_spoke']:8.3f} "
            f"{r['max_change']:10.2e} {r['beyond_steady_rtol']:6d} {r['status_changes']:6d}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
