"""Quasi-static loads on a wheel held at prescribed states: many states in one call.

A state (one row of ``states``, float64[n, N_STATE]; columns ``Q_*``) is the sinkage h (m: depth of the lowest
point of a wheel of outer radius R_out whose axle sits at z = R_out - h), the axle velocity (v_x, v_z) (m/s),
the rotation rate omega (rad/s, clockwise positive) and the rotation phase phi (rad, clockwise: the turn of
the wheel from its rest position, what omega t is in :func:`rftcore.kernels.forces.wheel_loads`).

The force law is :func:`rftcore.kernels.forces.segment_load` (eqs. 1.9-1.15 and the solid-wheel rule), called
here segment by segment with the same chunk skipping as :func:`~rftcore.kernels.forces.wheel_loads`; this module
adds the loop over states and phases, the contact count and the per-segment output, no force law of its own.

Outputs per state (``out``, float64[n, N_LOAD]; columns ``L_*``): F_x (N, + toward +x: thrust), F_z (N, + up:
support), torque (N m, (r x f)_z about the axle, CCW positive: for omega > 0 the torque the drive supplies, so that
the power dissipated is omega torque, eq. 1.16) and the number of segments in contact (force non-zero), each the
mean over ``n_phase`` phases phi + k period / n_phase (k = 0 .. n_phase - 1).
"""

import math

from numba import njit

from rftcore.kernels.forces import direction_coefficients, fit_basis, rotated_basis, segment_load

# Columns of a state row.
Q_SINKAGE = 0  # m, h: depth of the lowest point of the wheel (axle at z = R_out - h)
Q_VX = 1  # m/s, axle velocity along +x
Q_VZ = 2  # m/s, axle velocity along +z (up)
Q_OMEGA = 3  # rad/s, clockwise positive
Q_PHASE = 4  # rad, clockwise turn of the wheel from its rest position
N_STATE = 5

# Columns of a load row.
L_FX = 0  # N
L_FZ = 1  # N
L_TORQUE = 2  # N m, CCW positive (the drive torque for omega > 0)
L_CONTACT = 3  # segments in contact (phase mean)
N_LOAD = 4


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def _phase_loads(
    phase,
    vx,
    vz,
    z_axle,
    omega,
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
    width,
    smoothing,
    direction_smoothing2,
    basis,
    seg_out,
    j,
    weight,
):
    """(F_x, F_z, torque, n_contact) at one phase; adds ``weight`` x each segment's load to ``seg_out[j]``
    when ``seg_out`` has rows (float64[n, n_seg, 3], or float64[0, 0, 3] for none)."""
    c = math.cos(phase)
    s = math.sin(phase)
    b = rotated_basis(basis, c * c - s * s, 2.0 * s * c)
    per_segment = seg_out.shape[0] > 0
    fx_tot = 0.0
    fz_tot = 0.0
    tq_tot = 0.0
    n_contact = 0.0
    for q in range(chunk_bounds.shape[0]):
        if z_axle + (-s * chunk_bounds[q, 0] + c * chunk_bounds[q, 1]) >= chunk_bounds[q, 2]:
            continue  # the whole chunk is above the surface
        lo = chunk_edges[q]
        hi = chunk_edges[q + 1]
        while lo < hi and z_axle + (-s * seg_x[lo] + c * seg_z[lo]) >= 0.0:
            lo += 1
        while hi > lo and z_axle + (-s * seg_x[hi - 1] + c * seg_z[hi - 1]) >= 0.0:
            hi -= 1
        if lo == hi:
            continue
        straight = chunk_bounds[q, 3] > 0.0
        k0 = direction_coefficients(b, seg_cos2b[lo], seg_sin2b[lo])  # a straight bar's, taken once
        for i in range(lo, hi):
            k = k0 if straight else direction_coefficients(b, seg_cos2b[i], seg_sin2b[i])
            fx, fz, tq = segment_load(
                c,
                s,
                seg_x[i],
                seg_z[i],
                seg_nx[i],
                seg_nz[i],
                seg_len[i] * width,
                vx,
                vz,
                z_axle,
                omega,
                solid,
                smoothing,
                direction_smoothing2,
                k,
            )
            fx_tot += fx
            fz_tot += fz
            tq_tot += tq
            n_contact += 1.0 if (fx != 0.0 or fz != 0.0) else 0.0
            if per_segment:
                seg_out[j, i, 0] += weight * fx
                seg_out[j, i, 1] += weight * fz
                seg_out[j, i, 2] += weight * tq
    return fx_tot, fz_tot, tq_tot, n_contact


@njit(cache=True, error_model="numpy")
def state_loads(
    states,
    outer_radius,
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
    width,
    smoothing,
    direction_smoothing,
    coeffs,
    n_phase,
    period,
    out,
    seg_out,
):
    """Loads at every state into ``out`` (float64[n, N_LOAD]), phase-averaged over ``n_phase`` phases.

    - ``states`` : float64[n, N_STATE] (columns ``Q_*``); ``outer_radius`` : float, m.
    - ``seg_*``, ``chunk_edges``, ``chunk_bounds``, ``solid``, ``coeffs`` : as for
      :func:`rftcore.kernels.forces.wheel_loads` (module docstring there).
    - ``width`` : m; ``smoothing`` : m/s, the solid rule's ramp (0: the thesis' step); ``direction_smoothing`` :
      m/s (0: the thesis).
    - ``n_phase`` : int >= 1; ``period`` : rad, the phases are phi + k period / n_phase.
    - ``seg_out`` : float64[n, n_seg, 3] (zeroed by the caller) receives each segment's phase-mean (f_x, f_z,
      torque), or float64[0, 0, 3] for none.

    Returns nothing.
    """
    basis = fit_basis(coeffs)
    direction_smoothing2 = direction_smoothing * direction_smoothing
    weight = 1.0 / n_phase
    for j in range(states.shape[0]):
        z_axle = outer_radius - states[j, Q_SINKAGE]
        vx = states[j, Q_VX]
        vz = states[j, Q_VZ]
        omega = states[j, Q_OMEGA]
        fx_sum = 0.0
        fz_sum = 0.0
        tq_sum = 0.0
        nc_sum = 0.0
        for p in range(n_phase):
            fx, fz, tq, nc = _phase_loads(
                states[j, Q_PHASE] + p * period / n_phase,
                vx,
                vz,
                z_axle,
                omega,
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
                width,
                smoothing,
                direction_smoothing2,
                basis,
                seg_out,
                j,
                weight,
            )
            fx_sum += fx
            fz_sum += fz
            tq_sum += tq
            nc_sum += nc
        out[j, L_FX] = fx_sum * weight
        out[j, L_FZ] = fz_sum * weight
        out[j, L_TORQUE] = tq_sum * weight
        out[j, L_CONTACT] = nc_sum * weight
