"""Steady-state averages from the period markers (thesis section 1.2.4).

Two modes:
- ``thesis`` (eqs. 1.21-1.22): the linearly interpolated markers u and v
  (1-based, A.1 uses 3 and 6); v_avg = dx/dt and P_avg = dE/dt between them.
- ``exact``: event-located markers; the average over the last K marker
  intervals, accepted only if it agrees with the K intervals before it
  (a periodicity check) within ``steady_rtol`` of the value plus a small floor.

Both return the averages together with the mean axle height and the mean
depth of the lowest body point over the same window.

``markers`` is a ring buffer float64[n_max, N_MARKER] written by
:func:`rftcore.kernels.integrator.integrate` (marker n, 0-based, in row n % n_max), rows
(t s, x m, E J, int z dt m s, int depth dt m s) by the ``M_*`` columns of
:mod:`rftcore.kernels.layout`; ``n_markers`` is the number of markers found (it may exceed n_max, and then
only the last n_max are still held).

A third average needs no period: :func:`settled_average` takes the time markers at 1/2, 3/4 and 1 of the run
and accepts the mean over the last quarter if it agrees with the quarter before (a fixed point, v_z -> 0, has
no crossings to mark periods).  :func:`thesis_check` compares the thesis window with the settled average.
"""

import math

from numba import njit

from rftcore.kernels.layout import (
    M_E,
    M_IDEPTH,
    M_IZ,
    M_T,
    M_X,
    NO_STEADY_STATE,
    OK,
    RUNAWAY,
    TOO_FEW_CROSSINGS,
    TRANSIENT,
)


@njit(cache=True, error_model="numpy")
def _window(markers, i0, i1):
    """Averages between markers i0 < i1 (0-based counts into the ring buffer ``markers``).

    Returns (v m/s, P W, mean axle height m, mean depth m, t_i0 s, t_i1 s).
    """
    cap = markers.shape[0]
    a = i0 % cap
    b = i1 % cap
    dt = markers[b, M_T] - markers[a, M_T]
    v = (markers[b, M_X] - markers[a, M_X]) / dt
    p = (markers[b, M_E] - markers[a, M_E]) / dt
    axle_z = (markers[b, M_IZ] - markers[a, M_IZ]) / dt
    depth = (markers[b, M_IDEPTH] - markers[a, M_IDEPTH]) / dt
    return v, p, axle_z, depth, markers[a, M_T], markers[b, M_T]


@njit(cache=True, error_model="numpy")
def thesis_average(markers, n_markers, first, last):
    """eqs. 1.21-1.22 between 1-based markers ``first`` and ``last``.

    - ``markers`` : float64[n_max, N_MARKER], the lin markers (see the module docstring).
    - ``n_markers`` : int, markers found.
    - ``first, last`` : int, 1-based marker numbers u < v of the window (A.1: 3 and 6); the caller makes sure
      the ring buffer still holds marker ``first``.

    Returns (status, v m/s, p W, axle_z m, depth m, t_first s, t_last s, v_spread m/s, p_spread W, v_drift,
    p_drift): status ``OK`` or ``TOO_FEW_CROSSINGS`` (then all NaN); spreads are max - min over the single
    intervals of the window, drifts are NaN.
    """
    nan = math.nan
    if n_markers < last:
        return TOO_FEW_CROSSINGS, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan
    v, p, axle_z, depth, t0, t1 = _window(markers, first - 1, last - 1)
    v_lo, v_hi, p_lo, p_hi = math.inf, -math.inf, math.inf, -math.inf
    for i in range(first - 1, last - 1):
        vi, pi, _, _, _, _ = _window(markers, i, i + 1)
        v_lo, v_hi = min(v_lo, vi), max(v_hi, vi)
        p_lo, p_hi = min(p_lo, pi), max(p_hi, pi)
    return OK, v, p, axle_z, depth, t0, t1, v_hi - v_lo, p_hi - p_lo, nan, nan


@njit(cache=True, error_model="numpy")
def exact_average(markers, n_markers, periods, steady_rtol, v_floor, p_floor):
    """Average over the last ``periods`` marker intervals, checked against the ones before.

    - ``markers`` : float64[n_max, N_MARKER], the ev markers (see the module docstring).
    - ``n_markers`` : int, markers found; the window needs 2 periods + 1 of them, all still held.
    - ``periods`` : int, marker intervals per window.
    - ``steady_rtol`` : float, relative tolerance of the periodicity check.
    - ``v_floor`` : float, m/s, and ``p_floor`` : float, W, absolute floors added to |v_last| and |P_last|.

    Steady when |v_last - v_prev| <= steady_rtol (|v_last| + v_floor), and the same for P.
    Returns the same tuple as :func:`thesis_average`, with drifts v_last - v_prev (m/s), P_last - P_prev (W);
    status ``NO_STEADY_STATE`` when the check fails (the values are still returned).
    """
    nan = math.nan
    cap = markers.shape[0]
    if n_markers < 2 * periods + 1 or 2 * periods + 1 > cap:
        return TOO_FEW_CROSSINGS, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan
    last = n_markers - 1
    mid = last - periods
    v, p, axle_z, depth, t0, t1 = _window(markers, mid, last)
    v_prev, p_prev, _, _, _, _ = _window(markers, mid - periods, mid)
    v_lo, v_hi, p_lo, p_hi = math.inf, -math.inf, math.inf, -math.inf
    for i in range(mid, last):
        vi, pi, _, _, _, _ = _window(markers, i, i + 1)
        v_lo, v_hi = min(v_lo, vi), max(v_hi, vi)
        p_lo, p_hi = min(p_lo, pi), max(p_hi, pi)
    v_drift = v - v_prev
    p_drift = p - p_prev
    status = OK
    if abs(v_drift) > steady_rtol * (abs(v) + v_floor) or abs(p_drift) > steady_rtol * (abs(p) + p_floor):
        status = NO_STEADY_STATE
    return status, v, p, axle_z, depth, t0, t1, v_hi - v_lo, p_hi - p_lo, v_drift, p_drift


@njit(cache=True, error_model="numpy")
def settled_average(tm, steady_rtol, v_floor, p_floor):
    """The mean over the last quarter of the run, checked against the quarter before.

    - ``tm`` : float64[N_TIME_MARKS, N_MARKER], the time markers at 1/2, 3/4 and 1 of t_end (M_* columns).
    - ``steady_rtol``, ``v_floor`` (m/s), ``p_floor`` (W): the test of :func:`exact_average`.

    Returns the tuple of :func:`exact_average` (spreads: |last - previous|).  Status ``OK`` when both quarters
    agree; ``RUNAWAY`` when they do not and the wheel moves backwards ever faster (v_last < 0, v_drift < 0: RFT
    forces do not grow with speed, so nothing stops it); otherwise ``NO_STEADY_STATE``; ``TOO_FEW_CROSSINGS``
    (all NaN) when a time marker is missing.
    """
    nan = math.nan
    for j in range(3):
        if not math.isfinite(tm[j, M_T]):
            return TOO_FEW_CROSSINGS, nan, nan, nan, nan, nan, nan, nan, nan, nan, nan
    v, p, axle_z, depth, t0, t1 = _window(tm, 1, 2)
    v_prev, p_prev, _, _, _, _ = _window(tm, 0, 1)
    v_drift = v - v_prev
    p_drift = p - p_prev
    status = OK
    if abs(v_drift) > steady_rtol * (abs(v) + v_floor) or abs(p_drift) > steady_rtol * (abs(p) + p_floor):
        status = NO_STEADY_STATE
        if v < 0.0 and v_drift < 0.0:
            status = RUNAWAY
    return status, v, p, axle_z, depth, t0, t1, abs(v_drift), abs(p_drift), v_drift, p_drift


@njit(cache=True, error_model="numpy")
def thesis_check(v_thesis, p_thesis, settled_status, v_settled, p_settled, transient_rtol, v_floor, p_floor):
    """Status of a thesis window (v_thesis m/s, p_thesis W) against the settled average of the same run.

    ``settled_status`` is the settled average's status: not ``OK`` means the window cannot be confirmed and that
    status is returned.  Otherwise ``TRANSIENT`` where |v_thesis - v_settled| > transient_rtol (|v_settled| +
    v_floor) or the same for P (``transient_rtol`` <= 0: no check), else ``OK``.
    """
    if settled_status != OK:
        return settled_status
    if transient_rtol <= 0.0:
        return OK
    if abs(v_thesis - v_settled) > transient_rtol * (abs(v_settled) + v_floor):
        return TRANSIENT
    if abs(p_thesis - p_settled) > transient_rtol * (abs(p_settled) + p_floor):
        return TRANSIENT
    return OK


# The early stop's share of steady_rtol, for the last drift and for where it would lead (periodic_settled).
STOP_MARGIN = 0.5


@njit(cache=True, error_model="numpy")
def _stop_windows(markers, n_markers, periods, steady_rtol, v_floor, p_floor):
    """The periodicity check of :func:`exact_average` at STOP_MARGIN x steady_rtol, for the early stop.

    Returns (passes, v m/s, p W, |v drift|, |p drift|, v_tol, p_tol, t_last s, spacing s): the last window's
    averages, the drifts (last window minus the one before) and their tolerances STOP_MARGIN steady_rtol (|value|
    + floor), the last marker's time and the time between the two windows' centres.  ``passes`` is False with
    too few markers or where a drift exceeds its tolerance.
    """
    nan = math.nan
    cap = markers.shape[0]
    if n_markers < 2 * periods + 1 or 2 * periods + 1 > cap:
        return False, nan, nan, nan, nan, nan, nan, nan, nan
    last = n_markers - 1
    mid = last - periods
    v, p, _, _, t_mid, t_last = _window(markers, mid, last)
    v_prev, p_prev, _, _, t_first, _ = _window(markers, mid - periods, mid)
    v_tol = STOP_MARGIN * steady_rtol * (abs(v) + v_floor)
    p_tol = STOP_MARGIN * steady_rtol * (abs(p) + p_floor)
    v_drift = abs(v - v_prev)
    p_drift = abs(p - p_prev)
    passes = v_drift <= v_tol and p_drift <= p_tol
    return passes, v, p, v_drift, p_drift, v_tol, p_tol, t_last, 0.5 * (t_last - t_first)


@njit(cache=True, error_model="numpy")
def _drift_to_cap_ok(v_drift, p_drift, v_tol, p_tol, t_last, spacing, t_cap):
    """Whether the drifts, continued at their rate per window spacing up to ``t_cap``, stay within tolerance."""
    reach = max(0.0, t_cap - t_last) / spacing
    return v_drift * reach <= v_tol and p_drift * reach <= p_tol


@njit(cache=True, error_model="numpy")
def periodic_settled(markers, n_markers, periods, steady_rtol, v_floor, p_floor, t_cap):
    """Whether the average of :func:`exact_average` is settled, so that a run may stop at its last marker.

    - ``markers``, ``n_markers``, ``periods``, ``steady_rtol``, ``v_floor`` (m/s), ``p_floor`` (W): as for
      :func:`exact_average` (its window and the one before: 2 periods + 1 markers).
    - ``t_cap`` : float, s, where the run would end (its duration).

    True when the periodicity check of :func:`exact_average` passes at STOP_MARGIN x steady_rtol, and the average,
    drifting on at its last rate (last window minus the one before, per time between them) until ``t_cap``, would
    still move less than that, for v and P both.  The drift rate is measured in time, not per window: a window of
    short intervals (a polygon's segment crossings) cannot hide a slow approach.  The integrator stops only after
    ``periods`` successive markers pass (every shift of the window agrees), see integrator._periodic_stop.
    """
    passes, _, _, v_drift, p_drift, v_tol, p_tol, t_last, spacing = _stop_windows(
        markers, n_markers, periods, steady_rtol, v_floor, p_floor
    )
    return passes and _drift_to_cap_ok(v_drift, p_drift, v_tol, p_tol, t_last, spacing, t_cap)


#: How far (in steady_rtol x the settled value) the thesis window must lie from thesis_check's threshold for the
#: thesis-mode stop to take its TRANSIENT decision as made.
DECISION_MARGIN = 2.0


@njit(cache=True, error_model="numpy")
def _side(value_thesis, value, floor, transient_rtol, steady_rtol):
    """+1 where the thesis window is clearly transient in this quantity, -1 clearly not, 0 too close to tell."""
    scale = abs(value) + floor
    gap = abs(value_thesis - value) - transient_rtol * scale
    if gap > DECISION_MARGIN * steady_rtol * scale:
        return 1
    if gap < -DECISION_MARGIN * steady_rtol * scale:
        return -1
    return 0


@njit(cache=True, error_model="numpy")
def thesis_decided(markers, n_markers, periods, steady_rtol, v_floor, p_floor, v_thesis, p_thesis, transient_rtol):
    """Thesis mode: whether a run whose thesis window (``v_thesis`` m/s, ``p_thesis`` W) is complete may stop now.

    Its stored averages are the window's, already fixed; the settled average only confirms that the motion
    settles and decides :func:`thesis_check`'s TRANSIENT flag.  True when the periodicity check (arguments as for
    :func:`periodic_settled`) passes at STOP_MARGIN x steady_rtol and the window lies more than DECISION_MARGIN x
    steady_rtol of the settled value from the flag's threshold (for v or P transient; for both, not).
    """
    passes, v, p, _, _, _, _, _, _ = _stop_windows(markers, n_markers, periods, steady_rtol, v_floor, p_floor)
    if not passes:
        return False
    if transient_rtol <= 0.0:
        return True
    v_side = _side(v_thesis, v, v_floor, transient_rtol, steady_rtol)
    p_side = _side(p_thesis, p, p_floor, transient_rtol, steady_rtol)
    return v_side > 0 or p_side > 0 or (v_side < 0 and p_side < 0)
