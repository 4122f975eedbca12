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

The right-hand side is :func:`rftcore.forces.wheel_rhs`, called directly:
a jitted function passed as an argument would defeat Numba's cache.
"""

import math

import numpy as np
from numba import njit

from rftcore.forces import segment_chunks, wheel_rhs

# Solver settings vector layout.
S_T_END = 0
S_RTOL = 1
S_ATOL = 2
S_MAX_STEP = 3  # <= 0: MATLAB's default 0.1 * |t_end - t0|
S_REFINE = 4  # output points per step (MATLAB default 4)
S_MAX_STEPS = 5  # budget of attempted steps
S_Z_FLOOR = 6  # the axle below this height (m) ends the run as SANK
S_STOP_AFTER = 7  # stop once this many lin markers are found (0: never)
N_SOLVER = 8

# Marker columns.
M_T = 0
M_X = 1
M_E = 2
M_IZ = 3
M_IDEPTH = 4
N_MARKER = 5

# Return codes of integrate() (same values as rftcore.status.Status).
_OK = 0
_SANK = 3
_UNDERFLOW = 4
_BUDGET = 5
_NONFINITE = 6

# Dormand-Prince 5(4), as in MATLAB's ode45.
_C2, _C3, _C4, _C5 = 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0
_A21 = 1.0 / 5.0
_A31, _A32 = 3.0 / 40.0, 9.0 / 40.0
_A41, _A42, _A43 = 44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0
_A51, _A52, _A53, _A54 = 19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0
_A61, _A62, _A63, _A64, _A65 = 9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0
_B1, _B3, _B4, _B5, _B6 = 35.0 / 384.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0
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


@njit(cache=True, error_model="numpy")
def matlab_eps(t):
    """MATLAB's eps(t): the spacing of doubles at |t|."""
    a = abs(t)
    if a == 0.0:
        return 5e-324
    _, e = math.frexp(a)
    return math.ldexp(1.0, e - 53)


@njit(cache=True, error_model="numpy")
def interpolate(y, h, K, s, out):
    """ntrp45 continuous extension at fraction s of the step from y (size h)."""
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
    """Depth below the surface of the lowest body vertex (0 when clear of the sand)."""
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    zmin = math.inf
    for i in range(body_x.shape[0]):
        rz = -s * body_x[i] + c * body_z[i]
        if rz < zmin:
            zmin = rz
    return max(0.0, -(state[3] + zmin))


@njit(cache=True, error_model="numpy")
def _vz_root(y, h, K, s_lo, s_hi, f_lo, f_hi, work):
    """Root of v_z on the continuous extension in [s_lo, s_hi] (Illinois method)."""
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
    """Store marker number n (0-based) in a ring buffer; returns the new count."""
    row = n % markers.shape[0]
    markers[row, M_T] = t
    markers[row, M_X] = x
    markers[row, M_E] = e
    markers[row, M_IZ] = iz
    markers[row, M_IDEPTH] = idepth
    return n + 1


@njit(cache=True, error_model="numpy")
def integrate(y0, solver, body_x, body_z, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs, lin, ev, traj_t, traj_y):
    """Integrate the wheel from t = 0 and state y0 (v_x, v_z, x, z, E).

    ``body_x, body_z`` are the body's vertices in the wheel frame (for sinkage).
    Writes period markers into ``lin`` and ``ev`` (float64[n_max, 5]) and, up
    to their capacity, the output points into ``traj_t`` / ``traj_y``.
    Returns (code, n_lin, n_ev, n_traj, n_steps, n_rhs, t_reached).
    """
    n_state = y0.shape[0]
    t_end = solver[S_T_END]
    rtol = solver[S_RTOL]
    atol = solver[S_ATOL]
    refine = int(solver[S_REFINE])
    max_steps = int(solver[S_MAX_STEPS])
    z_floor = solver[S_Z_FLOOR]
    stop_after = int(solver[S_STOP_AFTER])
    omega = params[0]
    hmax = solver[S_MAX_STEP]
    if hmax <= 0.0:
        hmax = 0.1 * t_end
    threshold = atol / rtol
    power = 1.0 / 5.0

    K = np.empty((7, n_state))
    y = y0.copy()
    ynew = np.empty(n_state)
    ystage = np.empty(n_state)
    yout = np.empty(n_state)
    work = np.empty(n_state)
    t = 0.0
    n_rhs = 1
    chunk_edges, chunk_bounds = segment_chunks(seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len)
    wheel_rhs(t, y, K[0], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
              chunk_edges, chunk_bounds, solid, params, coeffs)

    # Output stream state: the previous output point (t, v_z, x, z, E, depth) and running integrals.
    n_traj = 0
    if traj_t.shape[0] > 0:
        traj_t[0] = t
        traj_y[0, :] = y
        n_traj = 1
    prev_t = t
    prev_vz = y[1]
    prev_x = y[2]
    prev_z = y[3]
    prev_e = y[4]
    prev_depth = _lowest_depth(t, y, body_x, body_z, omega)
    int_z = 0.0
    int_depth = 0.0
    n_lin = 0
    n_ev = 0

    # Initial step (ode45).
    absh = min(hmax, abs(t_end))
    rh = 0.0
    for i in range(n_state):
        rh = max(rh, abs(K[0, i]) / max(abs(y[i]), threshold))
    rh /= 0.8 * rtol**power
    if absh * rh > 1.0:
        absh = 1.0 / rh
    absh = max(absh, 16.0 * matlab_eps(t))

    n_steps = 0
    done = False
    code = _OK
    while not done:
        hmin = 16.0 * matlab_eps(t)
        absh = min(hmax, max(hmin, absh))
        h = absh
        if 1.1 * absh >= abs(t_end - t):
            h = t_end - t
            absh = abs(h)
            done = True
        nofailed = True
        while True:
            n_steps += 1
            if n_steps > max_steps:
                return _BUDGET, n_lin, n_ev, n_traj, n_steps, n_rhs, t
            for i in range(n_state):
                ystage[i] = y[i] + h * (_A21 * K[0, i])
            wheel_rhs(t + _C2 * h, ystage, K[1], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            for i in range(n_state):
                ystage[i] = y[i] + h * (_A31 * K[0, i] + _A32 * K[1, i])
            wheel_rhs(t + _C3 * h, ystage, K[2], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            for i in range(n_state):
                ystage[i] = y[i] + h * (_A41 * K[0, i] + _A42 * K[1, i] + _A43 * K[2, i])
            wheel_rhs(t + _C4 * h, ystage, K[3], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            for i in range(n_state):
                ystage[i] = y[i] + h * (_A51 * K[0, i] + _A52 * K[1, i] + _A53 * K[2, i] + _A54 * K[3, i])
            wheel_rhs(t + _C5 * h, ystage, K[4], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            for i in range(n_state):
                ystage[i] = y[i] + h * (_A61 * K[0, i] + _A62 * K[1, i] + _A63 * K[2, i] + _A64 * K[3, i] + _A65 * K[4, i])
            wheel_rhs(t + h, ystage, K[5], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            for i in range(n_state):
                ynew[i] = y[i] + h * (_B1 * K[0, i] + _B3 * K[2, i] + _B4 * K[3, i] + _B5 * K[4, i] + _B6 * K[5, i])
            tnew = t + h
            if done:
                tnew = t_end
            h = tnew - t  # purify h, as ode45 does (after the stages, before f(tnew, ynew))
            wheel_rhs(tnew, ynew, K[6], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz,
                      chunk_edges, chunk_bounds, solid, params, coeffs)
            n_rhs += 6

            err = 0.0
            for i in range(n_state):
                e = 0.0
                for j in range(7):
                    e += K[j, i] * _E[j]
                wt = max(max(abs(y[i]), abs(ynew[i])), threshold)
                err = max(err, abs(e) / wt)
            err *= absh
            if not math.isfinite(err):
                err = math.inf  # a non-finite estimate is a rejection, never an acceptance

            if err > rtol:
                if absh <= hmin:
                    return _UNDERFLOW, n_lin, n_ev, n_traj, n_steps, n_rhs, t
                if nofailed:
                    nofailed = False
                    if math.isinf(err):
                        absh = max(hmin, 0.5 * absh)
                    else:
                        absh = max(hmin, absh * max(0.1, 0.8 * (rtol / err) ** power))
                else:
                    absh = max(hmin, 0.5 * absh)
                h = absh
                done = False
            else:
                break

        for i in range(n_state):
            if not math.isfinite(ynew[i]):
                return _NONFINITE, n_lin, n_ev, n_traj, n_steps, n_rhs, t

        # Output points of this step: refine - 1 interpolated ones, then the step end.
        for k in range(1, refine + 1):
            if k < refine:
                s_frac = k / refine
                t_out = t + h * s_frac
                interpolate(y, h, K, s_frac, yout)
            else:
                s_frac = 1.0
                t_out = tnew
                yout[:] = ynew
            depth = _lowest_depth(t_out, yout, body_x, body_z, omega)
            dt = t_out - prev_t
            new_int_z = int_z + 0.5 * dt * (prev_z + yout[3])
            new_int_depth = int_depth + 0.5 * dt * (prev_depth + depth)
            vz = yout[1]
            if prev_vz < 0.0 and vz > 0.0:
                # eqs. 1.17-1.20: linear interpolation between the two output points.
                w = -prev_vz / (vz - prev_vz)
                t0 = prev_t + w * dt
                n_lin = _record(lin, n_lin, t0, prev_x + w * (yout[2] - prev_x), prev_e + w * (yout[4] - prev_e),
                                int_z + w * (new_int_z - int_z), int_depth + w * (new_int_depth - int_depth))
                # Event location on the continuous extension, between the same two points.
                s_lo = (prev_t - t) / h
                s_root = _vz_root(y, h, K, s_lo, s_frac, prev_vz, vz, work)
                interpolate(y, h, K, s_root, work)
                t_root = t + h * s_root
                w = (t_root - prev_t) / dt
                n_ev = _record(ev, n_ev, t_root, work[2], work[4],
                               int_z + w * (new_int_z - int_z), int_depth + w * (new_int_depth - int_depth))
            if n_traj < traj_t.shape[0]:
                traj_t[n_traj] = t_out
                traj_y[n_traj, :] = yout
                n_traj += 1
            prev_t = t_out
            prev_vz = vz
            prev_x = yout[2]
            prev_z = yout[3]
            prev_e = yout[4]
            prev_depth = depth
            int_z = new_int_z
            int_depth = new_int_depth

        if ynew[3] < z_floor:
            return _SANK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
        if stop_after > 0 and n_lin >= stop_after:
            return _OK, n_lin, n_ev, n_traj, n_steps, n_rhs, tnew
        if done:
            break
        if nofailed:
            temp = 1.25 * (err / rtol) ** power
            if temp > 0.2:
                absh = absh / temp
            else:
                absh = 5.0 * absh
        t = tnew
        for i in range(n_state):
            y[i] = ynew[i]
            K[0, i] = K[6, i]
    return code, n_lin, n_ev, n_traj, n_steps, n_rhs, t_end
