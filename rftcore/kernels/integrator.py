"""Dormand-Prince 5(4) integrator for the wheel, in Numba.

The method and step control are those of MATLAB's ode45, which produced the
thesis' numbers (section 1.2.3): the DP5 tableau with FSAL, the max-norm error
``h * ||K E / max(|y|, |y_new|, atol/rtol)||_inf`` accepted when <= rtol,
the 0.8 (rtol/err)^(1/5) step rules (growth at most x5, a first rejection
shrinks by at most x10, later ones halve, no growth right after a rejection),
the initial step from f(t0, y0), MaxStep = 0.1 |t_end - t0|, the last step
stretched when within 10% of t_end, and the ``Refine = 4`` output: each step
also yields three points of the 4th-order continuous extension (ntrp45) at
1/4, 1/2 and 3/4 of the step.

Two kinds of period markers (section 1.2.4) are taken on the fly:
- ``lin``: where v_z goes from < 0 to > 0 between consecutive output points,
  with t, x and E linearly interpolated (eqs. 1.17-1.20): the thesis' method.
- ``ev``: the root of v_z on the continuous extension inside that interval
  (event location), with x and E from the same extension.

Markers go into ring buffers (marker n in row n % capacity), so a long run
keeps its latest ones.  Each row holds (t, x, E, int z dt, int depth dt); the last two are
trapezoid integrals over the output points of the axle height and of the
depth of the lowest body point, for mean sinkage.

The right-hand side is :func:`rftcore.kernels.forces.wheel_rhs`, called directly:
a jitted function passed as an argument would defeat Numba's cache.

:func:`integrate` is composed of small inlined helpers, as SciPy's ``_ivp/rk.py``
and numbakit-ode's ``runge_kutta/explicit.py`` are, with the Butcher tableau as
data (``_A, _B, _C, _E, _BI``): :func:`_stage_sum` (a stage's input and y_new)
and :func:`_step_end` for the DP step, whose loop over the stages and RHS calls
stay in :func:`integrate` (see the cost note above the helpers);
:func:`_error_norm`; :func:`_initial_step`, :func:`_step_size`, :func:`_shrink`
and :func:`_grow` (step control); :func:`_output_time` (the Refine points);
:func:`_advance` (the output stream and its integrals); :func:`_record_crossing`
(the period markers).

Shapes: a state is float64[5] = (v_x m/s, v_z m/s, x m, z m, E J); ``K`` is
float64[7, 5], the seven stage derivatives of the current step (K[0] = f(t, y),
K[6] = f(t + h, y_new)); ``h`` is the step (s), ``s`` a fraction of it.
"""

import math

import numpy as np
from numba import njit

from rftcore.kernels.forces import segment_chunks, wheel_rhs
from rftcore.kernels.layout import (
    M_E,
    M_IDEPTH,
    M_IZ,
    M_T,
    M_X,
    N_MARKER,
    NON_FINITE,
    OK,
    RUNAWAY,
    S_ATOL,
    S_MAX_STEP,
    S_MAX_STEPS,
    S_MIN_PERIOD,
    S_REFINE,
    S_RTOL,
    S_STOP_AFTER,
    S_STOP_CROSSING,
    S_STOP_P_FLOOR,
    S_STOP_PERIODS,
    S_STOP_RTOL,
    S_STOP_THESIS_FIRST,
    S_STOP_V_FLOOR,
    S_T_END,
    S_THESIS_T_END,
    S_TRANSIENT_RTOL,
    S_V_LIMIT,
    S_Z_FLOOR,
    SANK,
    SETTLED_STOP_FRACTIONS,
    STEP_BUDGET,
    STEP_UNDERFLOW,
    TIME_MARK_FRACTIONS,
)
from rftcore.kernels.steady import periodic_settled, settled_average, thesis_average, thesis_decided

# Dormand-Prince 5(4), as in MATLAB's ode45 (and SciPy's RK45): stage s (0-based) is evaluated at t + C[s] h on
# y + h sum_j A[s, j] K[j]; the 5th-order solution is y + h sum_j B[j] K[j], and K[6] = f(t + h, y_new) is the
# first stage of the next step (FSAL).  E = B - B* over the seven stages, for the error estimate.
_C = np.array([0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0])
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0],
        [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0],
        [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0],
        [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0],
        [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0],
    ]
)
_B = np.array([35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0])
_E = np.array([71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0])
# ntrp45: y(t + s h) = y + h K @ (BI @ [s, s^2, s^3, s^4]).
_BI = np.array(
    [
        [1.0, -183.0 / 64.0, 37.0 / 12.0, -145.0 / 128.0],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 1500.0 / 371.0, -1000.0 / 159.0, 1000.0 / 371.0],
        [0.0, -125.0 / 32.0, 125.0 / 12.0, -375.0 / 64.0],
        [0.0, 9477.0 / 3392.0, -729.0 / 106.0, 25515.0 / 6784.0],
        [0.0, -11.0 / 7.0, 11.0 / 3.0, -55.0 / 28.0],
        [0.0, 3.0 / 2.0, -4.0, 5.0 / 2.0],
    ]
)

# The time markers' fractions of t_end as an array, for _record_fraction_marks.
_TIME_MARKS = np.array(TIME_MARK_FRACTIONS)
# The early settled stop (layout.SETTLED_STOP_FRACTIONS): the time marks it needs, as fractions of t_end in
# increasing order (checkpoint c needs c/2, 3c/4 and c), and each checkpoint's three rows among them.
_SETTLED_MARKS = np.array(sorted({f for c in SETTLED_STOP_FRACTIONS for f in (0.5 * c, 0.75 * c, c)}))
_SETTLED_ROWS = np.array(
    [[int(np.flatnonzero(_SETTLED_MARKS == f)[0]) for f in (0.5 * c, 0.75 * c, c)] for c in SETTLED_STOP_FRACTIONS]
)


@njit(cache=True, error_model="numpy")
def matlab_eps(t):
    """MATLAB's eps(t): the spacing of doubles at |t| (t : float, s; 5e-324 at 0)."""
    a = abs(t)
    if a == 0.0:
        return 5e-324
    _, e = math.frexp(a)
    return math.ldexp(1.0, e - 53)


@njit(cache=True, error_model="numpy")
def interpolate(y, h, K, s, out):
    """ntrp45 continuous extension at fraction s of the step from y (size h) into ``out``.

    ``y`` : float64[5], the state at the step's start; ``h`` : float, s; ``K`` : float64[7, 5], the step's stages;
    ``s`` : float, in [0, 1]; ``out`` : float64[5], written.
    """
    s2 = s * s
    s3 = s2 * s
    s4 = s3 * s
    for i in range(y.shape[0]):
        acc = 0.0
        for j in range(7):
            acc += K[j, i] * (_BI[j, 0] * s + _BI[j, 1] * s2 + _BI[j, 2] * s3 + _BI[j, 3] * s4)
        out[i] = y[i] + h * acc


@njit(cache=True, error_model="numpy")
def _lowest_depth(t, state, body_x, body_z, omega):
    """Depth (m) below the surface of the lowest body vertex (0 when clear of the sand).

    ``t`` : float, s; ``state`` : float64[5] (only z is read); ``body_x, body_z`` : float64[n_body], m, the body's
    vertices in the wheel frame at rest; ``omega`` : float, rad/s, clockwise positive.
    """
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    # Four running minima, not one: a single compare chain made this 13% of a 200-vertex superball's run.  A
    # minimum is exact, so the order in which the vertices are compared does not change it.
    m0 = m1 = m2 = m3 = math.inf
    n = body_x.shape[0]
    n4 = n - n % 4
    for i in range(0, n4, 4):
        r0 = -s * body_x[i] + c * body_z[i]
        r1 = -s * body_x[i + 1] + c * body_z[i + 1]
        r2 = -s * body_x[i + 2] + c * body_z[i + 2]
        r3 = -s * body_x[i + 3] + c * body_z[i + 3]
        m0 = r0 if r0 < m0 else m0
        m1 = r1 if r1 < m1 else m1
        m2 = r2 if r2 < m2 else m2
        m3 = r3 if r3 < m3 else m3
    for i in range(n4, n):
        r0 = -s * body_x[i] + c * body_z[i]
        m0 = r0 if r0 < m0 else m0
    zmin = min(min(m0, m1), min(m2, m3))
    return max(0.0, -(state[3] + zmin))


@njit(cache=True, error_model="numpy")
def _vz_root(y, h, K, s_lo, s_hi, f_lo, f_hi, work):
    """Root of v_z on the continuous extension in [s_lo, s_hi] (Illinois method): a fraction of the step.

    ``y, h, K`` : the step, as for :func:`interpolate`; ``s_lo, s_hi`` : floats, fractions of the step around the
    root; ``f_lo, f_hi`` : floats, m/s, v_z there (opposite signs); ``work`` : float64[5], scratch.
    """
    side = 0
    s_root = s_hi
    for _ in range(100):
        s_new = (s_lo * f_hi - s_hi * f_lo) / (f_hi - f_lo)
        interpolate(y, h, K, s_new, work)
        f_new = work[1]
        s_root = s_new
        if f_new == 0.0 or abs(s_hi - s_lo) < 1e-15:
            break
        if (f_new < 0.0) == (f_lo < 0.0):
            s_lo, f_lo = s_new, f_new
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            s_hi, f_hi = s_new, f_new
            if side == 1:
                f_lo *= 0.5
            side = 1
    return s_root


@njit(cache=True, error_model="numpy")
def _record(markers, n, t, x, e, iz, idepth):
    """Store marker number n (0-based) in a ring buffer; returns the new count.

    ``markers`` : float64[n_max, N_MARKER], written in row n % n_max; ``t`` s, ``x`` m, ``e`` J, ``iz`` m s and
    ``idepth`` m s are its columns (see :mod:`rftcore.kernels.layout`).
    """
    row = n % markers.shape[0]
    markers[row, M_T] = t
    markers[row, M_X] = x
    markers[row, M_E] = e
    markers[row, M_IZ] = iz
    markers[row, M_IDEPTH] = idepth
    return n + 1


# The pieces of one ode45 step, composed by integrate() as SciPy's rk.py and numbakit-ode's explicit.py
# compose theirs.  Their floating-point operations are those of the hand-unrolled version they replaced, in the
# same order, so results are bit-identical to it.
#
# Cost rule, measured with benchmarks/bench_engine.py: ``inline="always"`` inlines at Numba's IR level, where each
# array argument becomes a new reference, an NRT incref/decref pair (an atomic update, ~8 ns).  LLVM's refcount
# pruning removes the pairs around the small loops below, but not around a helper that calls another jitted
# function (its error branches) nor where other references are released in between.  Measured on the hot path:
# a step helper taking the force-law arrays +5%, those arrays as one tuple +20%, a helper writing the output
# point (interpolate or copy) +4%, one storing it in the trajectory buffers +3%.  So the RHS calls, the
# interpolation and the stores stay in integrate(), and the helpers below take scalars or are plain loops; a
# helper that needs arrays and calls (_record_crossing) runs only at a crossing.


@njit(cache=True, inline="always", error_model="numpy")
def _stage_sum(y, h, K, coef, n, out):
    """``out = y + h * sum_{j < n} coef[j] K[j]``, the sum taken left to right: a stage's input or y_new.

    ``y`` : float64[5]; ``h`` : float, s; ``K`` : float64[7, 5]; ``coef`` : float64[>= n], a row of the tableau;
    ``n`` : int, the stages that enter; ``out`` : float64[5], written.  Zero coefficients are skipped (B[1] of
    DP5), as the hand-written stages did: 0 * K[j] would turn an Inf into a NaN and can flip the sign of a zero
    sum.  ``coef[0]`` is never zero in DP5.
    """
    for i in range(y.shape[0]):
        acc = coef[0] * K[0, i]
        for j in range(1, n):
            if coef[j] != 0.0:
                acc += coef[j] * K[j, i]
        out[i] = y[i] + h * acc


@njit(cache=True, inline="always", error_model="numpy")
def _step_end(t, h, done, t_end):
    """(t_new, h) of a step of size h from t: t_end exactly on the last step (``done``), and h purified to
    t_new - t, as ode45 does (after the stages, before f(t_new, y_new))."""
    tnew = t + h
    if done:
        tnew = t_end
    return tnew, tnew - t


@njit(cache=True, inline="always", error_model="numpy")
def _error_norm(y, ynew, K, threshold):
    """ode45's error estimate divided by |h|: max_i |(K^T E)_i| / max(|y_i|, |y_new,i|, threshold).

    ``y, ynew`` : float64[5], the step's start and 5th-order end; ``K`` : float64[7, 5]; ``threshold`` : float,
    atol / rtol.
    """
    err = 0.0
    for i in range(y.shape[0]):
        e = 0.0
        for j in range(7):
            e += K[j, i] * _E[j]
        wt = max(max(abs(y[i]), abs(ynew[i])), threshold)
        err = max(err, abs(e) / wt)
    return err


@njit(cache=True, inline="always", error_model="numpy")
def _initial_step(t, t_end, hmax, y, f0, threshold, rtol, power):
    """ode45's first |h| (s) from f0 = f(t, y): 0.8 rtol^power / ||f0 / max(|y|, threshold)||_inf, at most hmax.

    ``y, f0`` : float64[5]; ``t, t_end, hmax`` : floats, s; ``threshold`` : atol / rtol; ``power`` : 1/5.
    """
    absh = min(hmax, abs(t_end))
    rh = 0.0
    for i in range(y.shape[0]):
        rh = max(rh, abs(f0[i]) / max(abs(y[i]), threshold))
    rh /= 0.8 * rtol**power
    if absh * rh > 1.0:
        absh = 1.0 / rh
    return max(absh, 16.0 * matlab_eps(t))


@njit(cache=True, inline="always", error_model="numpy")
def _step_size(t, t_end, absh, hmax):
    """|h| clipped to [hmin, hmax] at the start of a step, stretched onto t_end within 10%.

    All in s.  Returns (hmin, absh, h, done), done when the step ends on t_end.
    """
    hmin = 16.0 * matlab_eps(t)
    absh = min(hmax, max(hmin, absh))
    h = absh
    done = False
    if 1.1 * absh >= abs(t_end - t):
        h = t_end - t
        absh = abs(h)
        done = True
    return hmin, absh, h, done


@njit(cache=True, inline="always", error_model="numpy")
def _shrink(absh, hmin, err, rtol, power, first):
    """|h| (s) after a rejection: 0.8 (rtol/err)^power (at most x10 smaller) on the ``first`` one, else half."""
    if first and not math.isinf(err):
        return max(hmin, absh * max(0.1, 0.8 * (rtol / err) ** power))
    return max(hmin, 0.5 * absh)


@njit(cache=True, inline="always", error_model="numpy")
def _grow(absh, err, rtol, power):
    """|h| (s) after an acceptance that followed no rejection: absh / (1.25 (err/rtol)^power), at most x5."""
    temp = 1.25 * (err / rtol) ** power
    if temp > 0.2:
        return absh / temp
    return 5.0 * absh


@njit(cache=True, inline="always", error_model="numpy")
def _all_finite(y):
    """Whether every component of ``y`` (float64[n]) is finite."""
    for i in range(y.shape[0]):
        if not math.isfinite(y[i]):
            return False
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _runaway(state, v_limit):
    """Whether the axle's speed (state[0], state[1]: its two velocity components, m/s) exceeds ``v_limit``
    (0: no limit); the 2D and the 3D integrators end a run on it as ``RUNAWAY``."""
    return v_limit > 0.0 and math.sqrt(state[0] * state[0] + state[1] * state[1]) > v_limit


@njit(cache=True, inline="always", error_model="numpy")
def _output_time(k, refine, t, h, tnew):
    """Output point k (1 .. refine) of the step from t (s) of size h (s), as ode45's ``Refine``: (t_out s, frac).

    Points k < refine lie on the continuous extension at fraction k / refine; k = refine is the step end t_new.
    """
    if k < refine:
        s_frac = k / refine
        return t + h * s_frac, s_frac
    return tnew, 1.0


@njit(cache=True, inline="always", error_model="numpy")
def _advance(prev, t_out, vz, x, z, e, depth):
    """The output-stream state at a new output point (t_out s, v_z m/s, x m, z m, E J, depth m) from ``prev``.

    A stream state is a tuple (t, v_z, x, z, E, depth, int z dt, int depth dt): the output point, the depth of the
    lowest body point, and the trapezoid integrals (m s) of the axle height and of that depth from t = 0.
    """
    dt = t_out - prev[0]
    return (t_out, vz, x, z, e, depth, prev[6] + 0.5 * dt * (prev[3] + z), prev[7] + 0.5 * dt * (prev[5] + depth))


@njit(cache=True, inline="always", error_model="numpy")
def _accepted(markers, n, t_marker, min_period):
    """Whether a crossing at ``t_marker`` (s) is a period marker: not chatter.

    ``min_period`` (s): 0 keeps every crossing, inf drops every one (a wheel with no rotational period); otherwise
    the crossing is kept when it is the first or at least ``min_period`` after the last accepted one (of
    ``markers``, n of them found).
    """
    if not min_period < math.inf:
        return False
    if n == 0:
        return True
    return t_marker - markers[(n - 1) % markers.shape[0], M_T] >= min_period


@njit(cache=True, error_model="numpy")
def _record_crossing(prev, cur, t, h, s_frac, y, K, lin, n_lin, ev, n_ev, work, min_period):
    """The period markers of the upward v_z crossing between stream states ``prev`` and ``cur``.

    Called only where prev v_z < 0 < cur v_z.  ``lin``: t, x, E and the integrals linearly interpolated between
    the two points (eqs. 1.17-1.20).  ``ev``: the root of v_z on the continuous extension of the step (t, h, y,
    K) between its fractions (prev_t - t) / h and ``s_frac``, with x and E from the extension there and the
    integrals interpolated linearly in time.  ``lin, ev`` : float64[n_max, N_MARKER], written;
    ``work`` : float64[5], scratch; ``min_period`` (s): a crossing closer than this to the last accepted marker
    of its kind is contact chatter and not recorded (see :func:`_accepted`).  Returns the new counts (n_lin, n_ev).
    """
    dt = cur[0] - prev[0]
    w = -prev[1] / (cur[1] - prev[1])
    t_lin = prev[0] + w * dt
    if _accepted(lin, n_lin, t_lin, min_period):
        n_lin = _record(
            lin,
            n_lin,
            t_lin,
            prev[2] + w * (cur[2] - prev[2]),
            prev[4] + w * (cur[4] - prev[4]),
            prev[6] + w * (cur[6] - prev[6]),
            prev[7] + w * (cur[7] - prev[7]),
        )
    s_root = _vz_root(y, h, K, (prev[0] - t) / h, s_frac, prev[1], cur[1], work)
    interpolate(y, h, K, s_root, work)
    t_root = t + h * s_root
    if _accepted(ev, n_ev, t_root, min_period):
        w = (t_root - prev[0]) / dt
        n_ev = _record(
            ev, n_ev, t_root, work[2], work[4], prev[6] + w * (cur[6] - prev[6]), prev[7] + w * (cur[7] - prev[7])
        )
    return n_lin, n_ev


@njit(cache=True, error_model="numpy")
def _record_fraction_marks(prev, cur, t_end, fractions, marks, j):
    """Markers (rows of ``marks``, float64[n, N_MARKER]) passed between stream states ``prev`` and ``cur``: t, x, E
    and the integrals linearly interpolated at the fractions ``fractions`` (float64[n], increasing) of ``t_end``.
    Returns the next row to fill."""
    while j < fractions.shape[0] and cur[0] >= fractions[j] * t_end:
        t_mark = fractions[j] * t_end
        dt = cur[0] - prev[0]
        w = (t_mark - prev[0]) / dt if dt > 0.0 else 1.0
        w = min(1.0, max(0.0, w))
        _record(
            marks,
            j,
            prev[0] + w * dt,
            prev[2] + w * (cur[2] - prev[2]),
            prev[4] + w * (cur[4] - prev[4]),
            prev[6] + w * (cur[6] - prev[6]),
            prev[7] + w * (cur[7] - prev[7]),
        )
        j += 1
    return j


@njit(cache=True, error_model="numpy")
def _periodic_stop(lin, n_lin, ev, n_ev, t, solver_row):
    """Whether a run may stop at time t (s): the values it stores are determined (issue 22, early stop).

    Returns 0 (go on), 1 (a pass: stop after S_STOP_PERIODS successive ones) or 2 (stop now).
    The thesis window must need no more markers: its crossing V (S_STOP_CROSSING lin markers) is found, or t is
    past S_THESIS_T_END (> 0), where V may not lie.  A pass: the ev markers' average over the last S_STOP_PERIODS
    intervals is settled (:func:`rftcore.kernels.steady.periodic_settled`: it passes the periodicity check and
    would stay within steady_rtol up to the run's end, S_T_END).  Successive passes are asked for because a single
    one can be a transient's (measured on the default sweeps: it turned 4% of the length study's no_steady_state
    points ok).  Stop now: thesis mode (S_STOP_THESIS_FIRST > 0) with the window complete, where the stored
    averages are the window's and the settled one only decides their status, once that decision is made
    (:func:`rftcore.kernels.steady.thesis_decided`).
    """
    periods = int(solver_row[S_STOP_PERIODS])
    thesis_t_end = solver_row[S_THESIS_T_END]
    last = int(solver_row[S_STOP_CROSSING])
    if n_lin < last and not (thesis_t_end > 0.0 and t > thesis_t_end):
        return 0
    first = int(solver_row[S_STOP_THESIS_FIRST])
    rtol, v_floor, p_floor = solver_row[S_STOP_RTOL], solver_row[S_STOP_V_FLOOR], solver_row[S_STOP_P_FLOOR]
    if first > 0 and n_lin >= last and n_lin - lin.shape[0] < first:
        th = thesis_average(lin, n_lin, first, last)
        if th[0] == OK and not (thesis_t_end > 0.0 and th[6] > thesis_t_end):
            transient_rtol = solver_row[S_TRANSIENT_RTOL]
            if thesis_decided(ev, n_ev, periods, rtol, v_floor, p_floor, th[1], th[2], transient_rtol):
                return 2
    settled = periodic_settled(ev, n_ev, periods, rtol, v_floor, p_floor, solver_row[S_T_END])
    return 1 if settled else 0


@njit(cache=True, error_model="numpy")
def _settled_stop(marks, k, tm, solver_row):
    """Whether the settled check at checkpoint k (SETTLED_STOP_FRACTIONS[k]) passes; if so its three time marks
    (rows _SETTLED_ROWS[k] of ``marks``) are copied into ``tm``, where the caller's settled average reads them."""
    check_marks = np.empty((3, N_MARKER))
    for r in range(3):
        check_marks[r, :] = marks[_SETTLED_ROWS[k, r], :]
    check = settled_average(
        check_marks, solver_row[S_STOP_RTOL], solver_row[S_STOP_V_FLOOR], solver_row[S_STOP_P_FLOOR]
    )
    if check[0] != OK:
        return False
    tm[:, :] = check_marks
    return True


@njit(cache=True, error_model="numpy")
def integrate(
    y0,
    solver_row,
    body_x,
    body_z,
    seg_x,
    seg_z,
    seg_cos2b,
    seg_sin2b,
    seg_len,
    seg_nx,
    seg_nz,
    solid,
    params,
    coeffs,
    lin,
    ev,
    tm,
    traj_t,
    traj_y,
):
    """Integrate the wheel from t = 0 and state y0 over [0, t_end] with ode45's method and step control.

    Parameters (n_seg segments, n_body body vertices; all positions in the wheel frame at rest, t = 0):

    - ``y0`` : float64[5], the initial state (v_x m/s, v_z m/s, x m, z m, E J): axle velocity, axle position
      (z = 0 on the sand surface, up positive) and the energy dissipated in the sand.
    - ``solver_row`` : float64[N_SOLVER], settings by the ``S_*`` columns of :mod:`rftcore.kernels.layout`: t_end (s),
      rtol, atol, max step (s, <= 0: 0.1 t_end), refine (output points per step), step budget, z floor (m, the
      axle below it ends the run as SANK), stop after this many lin markers (0: never), the minimum period (s:
      closer crossings are chatter, not markers), the runaway speed limit (m/s, 0: none); S_STOP_PERIODS > 0
      stops the run (OK) as soon as its answers are determined (:func:`_periodic_stop`; a run that can have no
      markers, min period inf, at the first checkpoint of SETTLED_STOP_FRACTIONS whose settled check passes,
      its time marks then those of that checkpoint).
    - ``body_x, body_z`` : float64[n_body], m, the body's vertices (for the depth of its lowest point).
    - ``seg_x, seg_z`` : float64[n_seg], m, each segment's midpoint.
    - ``seg_cos2b, seg_sin2b`` : float64[n_seg], cos and sin of twice each segment's rest attack angle beta0.
    - ``seg_len`` : float64[n_seg], m, segment lengths.
    - ``seg_nx, seg_nz`` : float64[n_seg], each segment's unit outward normal (used only when ``solid``).
    - ``solid`` : bool, apply the solid-wheel contact rule (A.4).
    - ``params`` : float64[N_PARAMS], the wheel and conditions by the ``P_*`` columns (omega rad/s, mass kg,
      gravity m/s^2, width m, drawbar N, spring mass kg, contact smoothing m/s, direction smoothing m/s).
    - ``coeffs`` : float64[24], N/m^3, the medium's fit coefficients times zeta
      (:meth:`rftcore.model.media.Medium.kernel_coefficients`).
    - ``lin, ev`` : float64[n_max, N_MARKER], written: ring buffers of the lin and ev period markers, rows
      (t s, x m, E J, int z dt m s, int depth dt m s) by the ``M_*`` columns; marker n goes in row n % n_max.
    - ``tm`` : float64[N_TIME_MARKS, N_MARKER], written: the same columns at the fractions TIME_MARK_FRACTIONS of
      t_end (NaN rows where the run stopped first).
    - ``traj_t`` : float64[n_cap], written: times (s) of the output points, up to n_cap (0 keeps none).
    - ``traj_y`` : float64[n_cap, 5], written: the states at those times.

    Returns (code, n_lin, n_ev, n_traj, n_steps, n_rhs, t_reached): a status code (``OK``, ``SANK``,
    ``STEP_UNDERFLOW``, ``STEP_BUDGET``, ``NON_FINITE``, ``RUNAWAY``), the markers found (may exceed n_max), the
    output points stored, the steps attempted, the RHS evaluations and the time reached (s).
    """
    t_end = solver_row[S_T_END]
    rtol = solver_row[S_RTOL]
    atol = solver_row[S_ATOL]
    refine = int(solver_row[S_REFINE])
    max_steps = int(solver_row[S_MAX_STEPS])
    z_floor = solver_row[S_Z_FLOOR]
    stop_after = int(solver_row[S_STOP_AFTER])
    min_period = solver_row[S_MIN_PERIOD]
    v_limit = solver_row[S_V_LIMIT]
    stop_early = solver_row[S_STOP_PERIODS] > 0.0
    settled_stop = stop_early and not min_period < math.inf  # no period markers possible: the settled check
    omega = params[0]
    hmax = solver_row[S_MAX_STEP]
    if hmax <= 0.0:
        hmax = 0.1 * t_end
    threshold = atol / rtol
    power = 1.0 / 5.0

    n_state = y0.shape[0]
    K = np.empty((7, n_state))
    y = y0.copy()
    ynew = np.empty(n_state)
    ystage = np.empty(n_state)
    yout = np.empty(n_state)
    work = np.empty(n_state)
    chunk_edges, chunk_bounds = segment_chunks(seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len)
    t = 0.0
    wheel_rhs(
        t,
        y,
        K[0],
        seg_x,
        seg_z,
        seg_cos2b,
        seg_sin2b,
        seg_len,
        seg_nx,
        seg_nz,
        chunk_edges,
        chunk_bounds,
        solid,
        params,
        coeffs,
    )
    n_rhs = 1

    n_traj = 0
    if traj_t.shape[0] > 0:
        traj_t[0] = t
        traj_y[0, :] = y
        n_traj = 1
    prev = (t, y[1], y[2], y[3], y[4], _lowest_depth(t, y, body_x, body_z, omega), 0.0, 0.0)  # see _advance
    # The counters the callees take are int64 from the start, not the literal 0: Numba's type inference would
    # first compile each callee for Literal[int](0) too, a second compilation of each that no run uses.
    n_lin = np.int64(0)
    n_ev = np.int64(0)
    tm[:, :] = math.nan
    j_tm = np.int64(0)
    settled_marks = np.full((_SETTLED_MARKS.shape[0], N_MARKER), math.nan)
    j_sm = np.int64(0)  # settled marks recorded
    k_sm = np.int64(0)  # settled checkpoints tried
    n_lin_checked = 0
    n_ev_checked = 0
    n_passes = 0

    absh = _initial_step(t, t_end, hmax, y, K[0], threshold, rtol, power)
    n_steps = 0
    done = False
    while not done:
        hmin, absh, h, done = _step_size(t, t_end, absh, hmax)
        nofailed = True
        while True:
            n_steps += 1
            if n_steps > max_steps:
                return STEP_BUDGET, n_lin, n_ev, n_traj, n_steps, n_rhs, t
            # One DP5 step: stages 2-6, y_new, and f(t_new, y_new), the next step's K[0] (FSAL).  The RHS calls
            # stay here: a _dp_step(..., seg_x, ...) helper costs 5% (NRT increfs of its twelve force-law arrays,
            # once per step), and these arrays grouped in a tuple cost 20% (increfs of the tuple at each call).
            for s in range(1, 6):
                _stage_sum(y, h, K, _A[s], s, ystage)
                wheel_rhs(
                    t + _C[s] * h,
                    ystage,
                    K[s],
                    seg_x,
                    seg_z,
                    seg_cos2b,
                    seg_sin2b,
                    seg_len,
                    seg_nx,
                    seg_nz,
                    chunk_edges,
                    chunk_bounds,
                    solid,
                    params,
                    coeffs,
                )
            _stage_sum(y, h, K, _B, 6, ynew)
            tnew, h = _step_end(t, h, done, t_end)
            wheel_rhs(
                tnew,
                ynew,
                K[6],
                seg_x,
                seg_z,
                seg_cos2b,
                seg_sin2b,
                seg_len,
                seg_nx,
                seg_nz,
                chunk_edges,
                chunk_bounds,
                solid,
                params,
                coeffs,
            )
            n_rhs += 6
            err = _error_norm(y, ynew, K, threshold) * absh
            if not math.isfinite(err):
                err = math.inf  # a non-finite estimate is a rejection, never an acceptance
            if err > rtol:
                if absh <= hmin:
                    return STEP_UNDERFLOW, n_lin, n_ev, n_traj, n_steps, n_rhs, t
                absh = _shrink(absh, hmin, err, rtol, power, nofailed)
                nofailed = False
                h = absh
                done = False
            else:
                break

        if not _all_finite(ynew):
            return NON_FINITE, n_lin, n_ev, n_traj, n_steps, n_rhs, t

        # Output points of this step: refine - 1 interpolated ones, then the step end.
        for k in range(1, refine + 1):
            t_out, s_frac = _output_time(k, refine, t, h, tnew)
            if k < refine:
                interpolate(y, h, K, s_frac, yout)
            else:
                yout[:] = ynew
            cur = _advance(
                prev, t_out, yout[1], yout[2], yout[3], yout[4], _lowest_depth(t_out, yout, body_x, body_z, omega)
            )
            if prev[1] < 0.0 and cur[1] > 0.0:  # v_z crosses upwards: a period marker
                n_lin, n_ev = _record_crossing(prev, cur, t, h, s_frac, y, K, lin, n_lin, ev, n_ev, work, min_period)
            if j_tm < tm.shape[0] and cur[0] >= TIME_MARK_FRACTIONS[j_tm] * t_end:
                j_tm = _record_fraction_marks(prev, cur, t_end, _TIME_MARKS, tm, j_tm)
            if settled_stop and j_sm < _SETTLED_MARKS.shape[0] and cur[0] >= _SETTLED_MARKS[j_sm] * t_end:
                j_sm = _record_fraction_marks(prev, cur, t_end, _SETTLED_MARKS, settled_marks, j_sm)
            if n_traj < traj_t.shape[0]:  # written here, not by a helper: see the cost rule above
                traj_t[n_traj] = t_out
                traj_y[n_traj, :] = yout
                n_traj += 1
            prev = cur

        if ynew[3] < z_floor:
            return SANK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
        if _runaway(ynew, v_limit):
            return RUNAWAY, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
        if stop_after > 0 and n_lin >= stop_after:
            return OK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
        if stop_early and not done:
            if n_ev != n_ev_checked or n_lin != n_lin_checked:
                n_ev_checked, n_lin_checked = n_ev, n_lin
                verdict = _periodic_stop(lin, n_lin, ev, n_ev, tnew, solver_row)
                if verdict == 2:
                    return OK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
                if verdict == 1:
                    n_passes += 1  # successive passes: every shift of the window agrees
                    if n_passes >= int(solver_row[S_STOP_PERIODS]):
                        return OK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
                else:
                    n_passes = 0
            while settled_stop and k_sm < _SETTLED_ROWS.shape[0] and j_sm > _SETTLED_ROWS[k_sm, 2]:
                if _settled_stop(settled_marks, k_sm, tm, solver_row):
                    return OK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
                k_sm += 1
        if done:
            break
        if nofailed:
            absh = _grow(absh, err, rtol, power)
        t = tnew
        for i in range(n_state):
            y[i] = ynew[i]
            K[0, i] = K[6, i]
    return OK, n_lin, n_ev, n_traj, n_steps, n_rhs, t_end
