"""Batched simulation kernel: many wheels and conditions in one Numba call.

:func:`run_points` integrates points ``start .. stop-1`` and writes one row
of results per point.  It releases the GIL (``nogil``), so the Python API
runs disjoint ranges on threads; each point is computed alone, so results do
not depend on the number of threads.
"""

import math

import numpy as np
from numba import njit

from rftcore.kernels.integrator import integrate
from rftcore.kernels.layout import (
    M_T,
    MODE_THESIS,
    N_MARKER,
    N_TIME_MARKS,
    O_AXLE_Z,
    O_N_MARKERS,
    O_N_RHS,
    O_N_STEPS,
    O_POWER_AVG,
    O_POWER_DRIFT,
    O_POWER_SPREAD,
    O_SINKAGE,
    O_STATUS,
    O_T_FIRST,
    O_T_LAST,
    O_T_REACHED,
    O_THESIS_POWER,
    O_THESIS_STATUS,
    O_THESIS_V,
    O_V_AVG,
    O_V_DRIFT,
    O_V_SPREAD,
    OK,
    S_RUN_T_END,
    S_STOP_AFTER,
    S_STOP_CROSSING,
    S_STOP_EARLY,
    S_STOP_P_FLOOR,
    S_STOP_PERIODS,
    S_STOP_RTOL,
    S_STOP_THESIS_FIRST,
    S_STOP_V_FLOOR,
    S_T_END,
    S_THESIS_T_END,
    S_TRANSIENT_RTOL,
    TOO_FEW_CROSSINGS,
    TRANSIENT,
)
from rftcore.kernels.steady import exact_average, settled_average, thesis_average, thesis_check

_NAN = math.nan
_TOO_FEW_ROW = (TOO_FEW_CROSSINGS, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN, _NAN)


@njit(cache=True, nogil=True, error_model="numpy")
def point_settings(solver_row, mode, first, last, periods, steady_rtol, v_floor, p_floor):
    """The settings row :func:`run_points` integrates one point with (a copy of ``solver_row``; the other arguments
    are that point's values of run_points' arrays): no S_STOP_AFTER, the later of S_T_END and S_RUN_T_END, and,
    with S_STOP_EARLY, the S_STOP_* columns of the early stop (:func:`rftcore.kernels.integrator.integrate`)."""
    settings = solver_row.copy()
    settings[S_STOP_AFTER] = 0
    if settings[S_RUN_T_END] > settings[S_T_END]:
        settings[S_T_END] = settings[S_RUN_T_END]
    # Early stop: once the periodicity check passes and the thesis window is complete (or void).
    settings[S_STOP_PERIODS] = periods if settings[S_STOP_EARLY] > 0.0 else 0
    settings[S_STOP_RTOL] = steady_rtol
    settings[S_STOP_V_FLOOR] = v_floor
    settings[S_STOP_P_FLOOR] = p_floor
    settings[S_STOP_CROSSING] = last
    settings[S_STOP_THESIS_FIRST] = first if mode == MODE_THESIS else 0
    return settings


@njit(cache=True, nogil=True, error_model="numpy")
def run_points(
    start,
    stop,
    y0,
    solver_rows,
    mode,
    first,
    last,
    periods,
    steady_rtol,
    v_floor,
    p_floor,
    geometry_index,
    body_offset,
    body_x,
    body_z,
    seg_offset,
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
    marker_capacity,
    out,
):
    """Simulate points [start, stop) of a batch of n points and write their result rows into ``out``.

    The arguments other than ``start``, ``stop`` and ``out`` are those of :func:`rftcore.api.packing.pack`.
    Per-point arrays have n rows; the segments (and body vertices) of the batch's distinct geometries are
    concatenated, geometry j owning ``seg_offset[j] .. seg_offset[j + 1] - 1`` (``body_offset`` likewise), positions in
    its wheel frame at rest; point i has geometry ``geometry_index[i]`` (points that share a geometry share its arrays).

    - ``start, stop`` : int, the range of points to run, 0 <= start <= stop <= n.
    - ``y0`` : float64[n, 5], initial states (v_x m/s, v_z m/s, x m, z m, E J).
    - ``solver_rows`` : float64[n, N_SOLVER], settings by the ``S_*`` columns of :mod:`rftcore.kernels.layout` (see
      :func:`rftcore.kernels.integrator.integrate`; S_STOP_AFTER is not used: every point runs to the later of
      S_T_END and S_RUN_T_END, and the thesis window's crossing V must lie before S_THESIS_T_END when that is > 0;
      with S_STOP_EARLY a point stops as soon as its stored values are determined: the S_STOP_* columns are filled
      from ``periods``, ``steady_rtol``, the floors and ``last``, see :func:`rftcore.kernels.integrator.integrate`).
    - ``mode`` : int64[n], averaging mode, ``MODE_THESIS`` (eqs. 1.21-1.22) or ``MODE_EXACT``.
    - ``first, last`` : int64[n], 1-based lin markers u < v of the thesis window (A.1: 3 and 6).
    - ``periods`` : int64[n], exact mode: marker intervals per window.
    - ``steady_rtol`` : float64[n], exact mode: relative tolerance of the periodicity check.
    - ``v_floor`` : float64[n], m/s, and ``p_floor`` : float64[n], W: absolute floors of that check.
    - ``geometry_index`` : int64[n], each point's geometry (0 .. n_geometries - 1).
    - ``body_offset`` : int64[n_geometries + 1], start of each geometry's body vertices in ``body_x, body_z``.
    - ``body_x, body_z`` : float64[n_body_total], m, body vertices (for the depth of the lowest point).
    - ``seg_offset`` : int64[n_geometries + 1], start of each geometry's segments in the ``seg_*`` arrays.
    - ``seg_x, seg_z`` : float64[n_seg_total], m, segment midpoints.
    - ``seg_cos2b, seg_sin2b`` : float64[n_seg_total], cos and sin of twice the rest attack angle beta0.
    - ``seg_len`` : float64[n_seg_total], m, segment lengths.
    - ``seg_nx, seg_nz`` : float64[n_seg_total], unit outward normals (read only for solid wheels).
    - ``solid`` : bool[n_geometries], apply the solid-wheel contact rule (A.4).
    - ``params`` : float64[n, N_PARAMS], wheel and conditions by the ``P_*`` columns (omega rad/s, mass kg,
      gravity m/s^2, width m, drawbar N, spring mass kg, contact smoothing m/s, direction smoothing m/s).
    - ``coeffs`` : float64[n, 24], N/m^3, fit coefficients times zeta (``Medium.kernel_coefficients``).
    - ``marker_capacity`` : int, rows of each point's lin and ev marker ring buffers.
    - ``out`` : float64[n, N_OUT], written for rows start .. stop - 1: the ``O_*`` columns (status, averages
      in m/s, W and m, window times in s, spreads and drifts, counts, time reached), NaN where not defined.
    """
    traj_t = np.empty(0)
    traj_y = np.empty((0, y0.shape[1]))
    for i in range(start, stop):
        j = geometry_index[i]
        a = seg_offset[j]
        b = seg_offset[j + 1]
        va = body_offset[j]
        vb = body_offset[j + 1]
        lin = np.empty((marker_capacity, N_MARKER))
        ev = np.empty((marker_capacity, N_MARKER))
        tm = np.empty((N_TIME_MARKS, N_MARKER))
        settings = point_settings(
            solver_rows[i], mode[i], first[i], last[i], periods[i], steady_rtol[i], v_floor[i], p_floor[i]
        )
        code, n_lin, n_ev, _, n_steps, n_rhs, t_reached = integrate(
            y0[i],
            settings,
            body_x[va:vb],
            body_z[va:vb],
            seg_x[a:b],
            seg_z[a:b],
            seg_cos2b[a:b],
            seg_sin2b[a:b],
            seg_len[a:b],
            seg_nx[a:b],
            seg_nz[a:b],
            solid[j],
            params[i],
            coeffs[i],
            lin,
            ev,
            tm,
            traj_t,
            traj_y,
        )
        row = out[i]
        row[:] = math.nan
        row[O_N_STEPS] = n_steps
        row[O_N_RHS] = n_rhs
        row[O_T_REACHED] = t_reached
        if mode[i] == MODE_THESIS:
            row[O_N_MARKERS] = n_lin
        else:
            row[O_N_MARKERS] = n_ev
        if code != 0:
            row[O_STATUS] = code
            row[O_THESIS_STATUS] = code
            continue
        # The settled average: periods of the markers where there are enough, else the last quarter of the run.
        ex = exact_average(ev, n_ev, periods[i], steady_rtol[i], v_floor[i], p_floor[i])
        if ex[0] == TOO_FEW_CROSSINGS:
            ex = settled_average(tm, steady_rtol[i], v_floor[i], p_floor[i])
        # The thesis window, unless the ring buffer has overwritten its first marker or its last one came after
        # the thesis' own duration (S_THESIS_T_END: the run goes on past it only to check the window).
        th = thesis_average(lin, n_lin, first[i], last[i]) if n_lin - lin.shape[0] < first[i] else _TOO_FEW_ROW
        t_thesis = solver_rows[i, S_THESIS_T_END]
        if th[0] == OK and t_thesis > 0.0 and lin[(last[i] - 1) % lin.shape[0], M_T] > t_thesis:
            th = _TOO_FEW_ROW
        th_status = th[0]
        if th_status == OK:
            th_status = thesis_check(
                th[1], th[2], ex[0], ex[1], ex[2], solver_rows[i, S_TRANSIENT_RTOL], v_floor[i], p_floor[i]
            )
            row[O_THESIS_V] = th[1]
            row[O_THESIS_POWER] = th[2]
        row[O_THESIS_STATUS] = th_status
        if mode[i] == MODE_THESIS and th[0] == OK:
            # the thesis' numbers, with the status of their check against the settled motion
            row[O_STATUS] = th_status
            row[O_V_SPREAD] = th[7]
            row[O_POWER_SPREAD] = th[8]
            if ex[0] == OK:
                row[O_V_DRIFT] = th[1] - ex[1]
                row[O_POWER_DRIFT] = th[2] - ex[2]
            if th_status != OK and th_status != TRANSIENT:
                continue
            res = th
        else:
            res = ex
            row[O_STATUS] = res[0]
            # Diagnostics are kept for a failed check; the averages are not.
            row[O_V_SPREAD] = res[7]
            row[O_POWER_SPREAD] = res[8]
            row[O_V_DRIFT] = res[9]
            row[O_POWER_DRIFT] = res[10]
            if res[0] != 0:
                continue
        row[O_V_AVG] = res[1]
        row[O_POWER_AVG] = res[2]
        row[O_AXLE_Z] = res[3]
        row[O_SINKAGE] = res[4]
        row[O_T_FIRST] = res[5]
        row[O_T_LAST] = res[6]


@njit(cache=True, nogil=True, error_model="numpy")
def run_trajectory(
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
    marker_capacity,
    capacity,
):
    """One point with its output points kept (up to ``capacity``).

    ``y0`` float64[5], ``solver_row`` float64[N_SOLVER], ``body_x, body_z`` float64[n_body], the ``seg_*``
    float64[n_seg], ``solid`` bool, ``params`` float64[N_PARAMS] and ``coeffs`` float64[24] are one point's
    values, as the arguments of :func:`rftcore.kernels.integrator.integrate` (S_STOP_AFTER is used as given).
    ``marker_capacity`` : int, rows of the marker ring buffers; ``capacity`` : int, output points kept.

    Returns (code, n_traj, traj_t float64[capacity] s, traj_y float64[capacity, 5], lin float64[marker_capacity,
    N_MARKER], n_lin, ev float64[marker_capacity, N_MARKER], n_ev): the status code, the output points stored
    (only the first n_traj rows are set; n_traj == capacity means some were dropped) and the markers found.
    """
    traj_t = np.empty(capacity)
    traj_y = np.empty((capacity, y0.shape[0]))
    lin = np.empty((marker_capacity, N_MARKER))
    ev = np.empty((marker_capacity, N_MARKER))
    tm = np.empty((N_TIME_MARKS, N_MARKER))
    code, n_lin, n_ev, n_traj, _, _, _ = integrate(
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
    )
    return code, n_traj, traj_t, traj_y, lin, n_lin, ev, n_ev
