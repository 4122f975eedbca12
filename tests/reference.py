"""Plain NumPy/SciPy twins of the kernels, written from the thesis' equations.

Independent of rftcore's kernels: used by the tests and by the benchmark.
Follows A.1/A.2 literally: positions by the rotation matrix (eq. 1.9), beta
wrapped as in eq. 1.12, gamma from atan with the pi branch of eq. 1.13, the
double Fourier sums of eqs. 1.3-1.4 written as 2 pi (m beta / pi + n gamma / 2 pi).
"""

import numpy as np
from scipy.integrate import solve_ivp

# thesis Table 1.1, N/cm^3: (m, n) -> value
TABLE_1_1 = {
    "A": {(0, 0): 0.206, (1, 0): 0.169},
    "B": {(1, 1): 0.212, (0, 1): 0.358, (-1, 1): 0.055},
    "C": {(1, 1): -0.124, (0, 1): 0.253, (-1, 1): 0.007},
    "D": {(1, 0): 0.088},
}
ORDER_MAG = 1e6  # A.1: N/cm^3 -> N/m^3


def alpha_numpy(beta, gamma, gravity=9.81, table=TABLE_1_1, gamma_weight=1.0):
    """(alpha_x, alpha_z) in N/m^3, eqs. 1.3-1.4 with zeta = 2.576 g / 9.81 (A.1).

    ``gamma_weight`` multiplies the n = 1 terms (those linear in cos/sin gamma):
    the direction smoothing, |v| / sqrt(|v|^2 + eps^2); 1 in the thesis.
    """
    beta = np.asarray(beta, float)
    gamma = np.asarray(gamma, float)
    scale = 2.576 * (gravity / 9.81) * ORDER_MAG
    az = np.zeros(np.broadcast(beta, gamma).shape)
    ax = np.zeros_like(az)
    for m in (-1, 0, 1):
        for n in (0, 1):
            arg = 2 * np.pi * (m * beta / np.pi + n * gamma / (2 * np.pi))
            w = gamma_weight if n == 1 else 1.0
            az = az + w * (table["A"].get((m, n), 0.0) * np.cos(arg) + table["B"].get((m, n), 0.0) * np.sin(arg))
            ax = ax + w * (table["C"].get((m, n), 0.0) * np.cos(arg) + table["D"].get((m, n), 0.0) * np.sin(arg))
    return scale * ax, scale * az


def segment_state(t, state, geometry, omega):
    """Absolute positions, velocities, beta and gamma of every segment (eqs. 1.9-1.13)."""
    vx_axle, vz_axle, x_axle, z_axle = state[:4]
    c, s = np.cos(omega * t), np.sin(omega * t)
    x = x_axle + c * geometry.x + s * geometry.z
    z = z_axle - s * geometry.x + c * geometry.z
    vx = vx_axle + omega * (z - z_axle)
    vz = vz_axle - omega * (x - x_axle)
    beta = geometry.beta + omega * t
    beta = np.where(beta <= np.pi / 2, beta, beta - np.pi)  # eq. 1.12 (A.2), as printed
    with np.errstate(divide="ignore", invalid="ignore"):
        gamma = np.where(vx < 0, np.arctan(vz / vx), np.arctan(vz / vx) + np.pi)  # eq. 1.13
    return x, z, vx, vz, beta, gamma


def segment_forces_numpy(t, state, geometry, conditions, smoothing=0.0, direction_smoothing=0.0):
    x, z, vx, vz, beta, gamma = segment_state(t, state, geometry, conditions.omega)
    speed = np.hypot(vx, vz)
    weight = speed / np.sqrt(speed**2 + direction_smoothing**2) if direction_smoothing > 0 else 1.0
    ax, az = alpha_numpy(beta, gamma, conditions.gravity, gamma_weight=weight)
    ax = ax * conditions.medium.zeta_hat / (2.576 / 9.81)
    az = az * conditions.medium.zeta_hat / (2.576 / 9.81)
    depth = np.where(z <= 0, -z, 0.0)
    share = np.ones_like(z)
    if geometry.solid:
        c, s = np.cos(conditions.omega * t), np.sin(conditions.omega * t)
        nx = c * geometry.normal_x + s * geometry.normal_z
        nz = -s * geometry.normal_x + c * geometry.normal_z
        nv = nx * vx + nz * vz
        share = np.clip(nv / smoothing, 0, 1) if smoothing > 0 else (nv > 0).astype(float)
    fx = share * ax * geometry.length * conditions.width * depth
    fz = share * az * geometry.length * conditions.width * depth
    return x, z, fx, fz


def rhs_numpy(t, state, geometry, conditions, smoothing=0.0, direction_smoothing=0.0):
    """eq. 1.16 / A.2: d/dt (v_x, v_z, x, z, E)."""
    x, z, fx, fz = segment_forces_numpy(t, state, geometry, conditions, smoothing, direction_smoothing)
    torque = np.sum((x - state[2]) * fz - (z - state[3]) * fx)
    m, g = conditions.mass, conditions.gravity
    return np.array(
        [
            (fx.sum() - conditions.drawbar) / m,
            (fz.sum() - m * g + conditions.spring_mass * g) / m,
            state[0],
            state[1],
            conditions.omega * torque,
        ]
    )


def average_scipy(geometry, conditions, duration, crossings=(3, 6), rtol=1e-4, atol=1e-7):
    """v_avg and P_avg between upward v_z crossings U and V found as solve_ivp events (RK45)."""

    def vz_up(t, y, *_):
        return y[1]

    vz_up.direction = 1.0
    sol = solve_ivp(
        rhs_numpy,
        (0.0, duration),
        np.array([0, 0, 0, conditions.initial_axle_height, 0.0]),
        method="RK45",
        rtol=rtol,
        atol=atol,
        events=vz_up,
        args=(geometry, conditions),
    )
    t_ev, y_ev = sol.t_events[0], sol.y_events[0]
    # drop a crossing at t = 0 (v_z starts at exactly 0)
    keep = t_ev > 0
    t_ev, y_ev = t_ev[keep], y_ev[keep]
    u, v = crossings[0] - 1, crossings[1] - 1
    dt = t_ev[v] - t_ev[u]
    return (y_ev[v, 2] - y_ev[u, 2]) / dt, (y_ev[v, 4] - y_ev[u, 4]) / dt, sol.nfev


# --- Steady-state checks (twins of rftcore.kernels.steady and the integrator's marker filter) ---


def accepted_crossings_numpy(times, min_period):
    """The period markers among upward v_z crossing times (s, in order): chatter removed.

    A crossing is kept when it is the first or at least ``min_period`` (s) after the last kept one; ``min_period``
    inf keeps none (a wheel with no rotational period), 0 keeps all.
    """
    kept = []
    if not np.isfinite(min_period):
        return np.array(kept)
    for t in times:
        if not kept or t - kept[-1] >= min_period:
            kept.append(t)
    return np.array(kept)


def settled_average_numpy(marks, steady_rtol, v_floor, p_floor):
    """Mean over the last quarter of a run against the quarter before, from the (t, x, E) at 1/2, 3/4 and 1 of it.

    ``marks`` : rows (t s, x m, E J, ...) at the three times.  Returns (status name, v m/s, P W, v_drift m/s,
    P_drift W): ``ok`` when |v_drift| <= steady_rtol (|v| + v_floor) and the same for P; otherwise ``runaway`` where
    the wheel goes backwards ever faster (v < 0 and v_drift < 0), else ``no_steady_state``.
    """
    marks = np.asarray(marks, float)
    t, x, e = marks[:, 0], marks[:, 1], marks[:, 2]
    v_prev, v = (x[1] - x[0]) / (t[1] - t[0]), (x[2] - x[1]) / (t[2] - t[1])
    p_prev, p = (e[1] - e[0]) / (t[1] - t[0]), (e[2] - e[1]) / (t[2] - t[1])
    dv, dp = v - v_prev, p - p_prev
    if abs(dv) <= steady_rtol * (abs(v) + v_floor) and abs(dp) <= steady_rtol * (abs(p) + p_floor):
        status = "ok"
    elif v < 0 and dv < 0:
        status = "runaway"
    else:
        status = "no_steady_state"
    return status, v, p, dv, dp


def exact_average_numpy(marks, periods, steady_rtol, v_floor, p_floor):
    """Mean over the last ``periods`` intervals between period markers against the ``periods`` before (eqs.
    1.17-1.20 over a whole-period window), from the markers' (t, x, E) rows in order, oldest first.

    Returns (status name, v m/s, P W, v_drift m/s, P_drift W, v_spread m/s, P_spread W): ``too_few_crossings``
    (NaN values) with fewer than 2 periods + 1 markers; ``ok`` when |v_drift| <= steady_rtol (|v| + v_floor) and
    the same for P, else ``no_steady_state``; spreads are max - min of the single intervals' means in the window.
    """
    marks = np.asarray(marks, float)
    if len(marks) < 2 * periods + 1:
        return ("too_few_crossings",) + (np.nan,) * 6
    t, x, e = marks[-2 * periods - 1 :, 0], marks[-2 * periods - 1 :, 1], marks[-2 * periods - 1 :, 2]
    mean = lambda y, a, b: (y[b] - y[a]) / (t[b] - t[a])  # noqa: E731
    v, p = mean(x, periods, 2 * periods), mean(e, periods, 2 * periods)
    dv, dp = v - mean(x, 0, periods), p - mean(e, 0, periods)
    single_v = [mean(x, i, i + 1) for i in range(periods, 2 * periods)]
    single_p = [mean(e, i, i + 1) for i in range(periods, 2 * periods)]
    ok = abs(dv) <= steady_rtol * (abs(v) + v_floor) and abs(dp) <= steady_rtol * (abs(p) + p_floor)
    spread_v, spread_p = max(single_v) - min(single_v), max(single_p) - min(single_p)
    return ("ok" if ok else "no_steady_state"), v, p, dv, dp, spread_v, spread_p


def thesis_check_numpy(v_thesis, p_thesis, settled_status, v_settled, p_settled, transient_rtol, v_floor, p_floor):
    """Status name of a thesis window against the settled average: the settled status unless ``ok``, then
    ``transient`` where v or P differs by more than transient_rtol (|settled| + floor), else ``ok``."""
    if settled_status != "ok":
        return settled_status
    if transient_rtol <= 0:
        return "ok"
    off_v = abs(v_thesis - v_settled) > transient_rtol * (abs(v_settled) + v_floor)
    off_p = abs(p_thesis - p_settled) > transient_rtol * (abs(p_settled) + p_floor)
    return "transient" if off_v or off_p else "ok"


def periodic_settled_numpy(t, x, e, periods, steady_rtol, v_floor, p_floor, t_cap):
    """The early-stop test of an exact-mode run (issue 22) from its ev markers (t s, x m, E J; oldest first).

    The last ``periods`` intervals against the ``periods`` before must agree within steady_rtol / 2 (|value| +
    floor), and the average, drifting on at that rate (difference / half the two windows' span) until ``t_cap``,
    must move less than that; for v and P both.  False with fewer than 2 periods + 1 markers.
    """
    t, x, e = (np.asarray(a, float) for a in (t, x, e))
    if t.size < 2 * periods + 1:
        return False
    a, m, b = t.size - 1 - 2 * periods, t.size - 1 - periods, t.size - 1
    reach = max(0.0, t_cap - t[b]) / (0.5 * (t[b] - t[a]))
    for q, floor in ((x, v_floor), (e, p_floor)):
        last = (q[b] - q[m]) / (t[b] - t[m])
        prev = (q[m] - q[a]) / (t[m] - t[a])
        tol = 0.5 * steady_rtol * (abs(last) + floor)
        if abs(last - prev) > tol or abs(last - prev) * reach > tol:
            return False
    return True


def thesis_decided_numpy(t, x, e, periods, steady_rtol, v_floor, p_floor, v_thesis, p_thesis, transient_rtol):
    """Thesis mode's early stop from the ev markers (t s, x m, E J; oldest first) and the thesis window (v, P).

    The periodicity check at steady_rtol / 2 (as :func:`periodic_settled_numpy`, without the drift to the cap)
    must pass, and the transient flag (:func:`thesis_status_numpy`) must be decided: |thesis - settled| more than
    2 steady_rtol (|settled| + floor) above transient_rtol (|settled| + floor) for v or P, or that much below it
    for both.
    """
    t, x, e = (np.asarray(a, float) for a in (t, x, e))
    if t.size < 2 * periods + 1:
        return False
    a, m, b = t.size - 1 - 2 * periods, t.size - 1 - periods, t.size - 1
    sides = []
    for q, floor, thesis in ((x, v_floor, v_thesis), (e, p_floor, p_thesis)):
        last = (q[b] - q[m]) / (t[b] - t[m])
        prev = (q[m] - q[a]) / (t[m] - t[a])
        scale = abs(last) + floor
        if abs(last - prev) > 0.5 * steady_rtol * scale:
            return False
        gap = abs(thesis - last) - transient_rtol * scale
        sides.append(1 if gap > 2 * steady_rtol * scale else -1 if gap < -2 * steady_rtol * scale else 0)
    if transient_rtol <= 0:
        return True
    return max(sides) > 0 or max(sides) < 0


def dynamic_segment_forces_numpy(t, state, geometry, conditions, radius, inertia, drop_factor, smoothing=0.0):
    """Dynamic RFT (Agarwal et al. 2021, eq. 4) per segment: (x, z, f_x, f_z), written from the paper's text.

    The rear half (by the angle at the axle) of the load-bearing contact zone feels the surface lowered by
    dh = drop_factor r (r omega^2 / g) (the zone's edges interpolated to where depth or n.v reaches 0, a segment
    straddling the split dropped by its arc's share behind it); elements below their surface moving into the
    sand (a bar: either face) get -n inertia v_n^2 dA, inertia = lambda rho (kg/m^3).
    """
    omega, g = conditions.omega, conditions.gravity
    x, z, vx, vz, beta, gamma = segment_state(t, state, geometry, omega)
    rx, rz = x - state[2], z - state[3]
    c, s = np.cos(omega * t), np.sin(omega * t)
    if geometry.solid:
        nx = c * geometry.normal_x + s * geometry.normal_z
        nz = -s * geometry.normal_x + c * geometry.normal_z
        nv = nx * vx + nz * vz
        share = np.clip(nv / smoothing, 0, 1) if smoothing > 0 else (nv > 0).astype(float)
    else:
        nx, nz = np.sin(beta), np.cos(beta)  # the bar's normal at its current attack angle (sign immaterial)
        nv = nx * vx + nz * vz
        share = np.ones_like(z)
    angle = np.arctan2(rx, -rz)
    depth0 = -z
    lead = nv if geometry.solid else np.ones_like(z)
    bearing = (depth0 > 0) & (lead > 0)
    dh = drop_factor * radius * radius * omega**2 / g
    drop = np.zeros_like(z)
    if dh > 0 and bearing.any():
        # the zone's edges: interpolated toward each next segment along the body that is out of contact
        n = z.size
        edges = list(angle[bearing])
        for i in np.flatnonzero(bearing):
            for j in ((i - 1) % n, (i + 1) % n):
                gap = np.hypot(geometry.x[i] - geometry.x[j], geometry.z[i] - geometry.z[j])
                if j == i or gap > 0.5 * (geometry.length[i] + geometry.length[j]) * (1 + 1e-9) or bearing[j]:
                    continue
                f = 1.0
                if depth0[j] <= 0:
                    f = min(f, depth0[i] / (depth0[i] - depth0[j]))
                if lead[j] <= 0:
                    f = min(f, lead[i] / (lead[i] - lead[j]))
                edges.append(angle[i] + f * (angle[j] - angle[i]))
        split = 0.5 * (min(edges) + max(edges))
        arc = geometry.length / np.maximum(np.hypot(geometry.x, geometry.z), 1e-12)
        drop = np.where(depth0 > 0, dh * np.clip((split - angle) / arc + 0.5, 0, 1), 0.0)
    z_eff = z + drop
    ax, az = alpha_numpy(beta, gamma, g)
    ax = ax * conditions.medium.zeta_hat / (2.576 / 9.81)
    az = az * conditions.medium.zeta_hat / (2.576 / 9.81)
    area = geometry.length * conditions.width
    depth = np.where(z_eff < 0, -z_eff, 0.0)
    fx = share * ax * area * depth
    fz = share * az * area * depth
    f = np.where(z_eff < 0, share * inertia * nv * np.abs(nv) * area, 0.0)
    return x, z, fx - nx * f, fz - nz * f
