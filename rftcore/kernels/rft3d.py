"""Numba kernels for the 3D resistive force theory of Agarwal, Goldman & Kamrin (PNAS 120, e2214017120, 2023;
arXiv 2205.14920) on triangle facets (docs/rft3d.md).

Frame (that of the 2D kernels, with the axle along y): x forward, y along the axle, z up, the free surface at
z = 0, gravity along g_hat = -z.  A facet counts when it is below the surface and leading, n . v >= 0 (n its
outward unit normal, v its velocity); its force is F = alpha |z| dA.

- Generic response (vector form, SI of the paper): alpha_gen = f1 n_p + f2 v_hat + f3 g_hat, with n_p the normal
  turned downward (n_p . g_hat > 0; a vertical facet's n is turned over, as the angle form's quadrant rules do),
  x1 = g_hat . v_hat, x2 = g_hat . n_p, x3 = n_p . v_hat, and f_i = sum_k c_ik T_k(x1, x2, x3) over the 20
  monomials of degree <= 3 in the order of :data:`MONOMIALS` (the coefficient table is
  :mod:`rftcore.model.media3d`).
- Angle form (the same law in the local frame z, r = horizontal direction of v, theta = z x r):
  x1 = sin gamma, x2 = cos beta, x3 = cos psi cos gamma sin beta + sin gamma cos beta;
  alpha_r = f1 sin beta cos psi + f2 cos gamma, alpha_theta = f1 sin beta sin psi,
  alpha_z = -f1 cos beta - f2 sin gamma - f3 (:func:`alpha_angles`, for the fit's maps).
- Material and interface: xi_n = rho_c g (894 mu^3 - 386 mu^2 + 89 mu) (taken as a number here); alpha_n the
  normal projection of alpha_gen made compressive (-|alpha_gen . n| n), alpha_t the rest, turned to oppose v;
  alpha = xi_n [alpha_n + min(mu_surf |alpha_n| / |alpha_t|, 1) alpha_t] (:func:`facet_stress`).

Every kernel here has a NumPy twin in ``tests/test_rft3d.py``.

States (rows of ``states``, columns ``Q3_*``): sinkage h (m: the axle sits at z = R_out - h), axle velocity
(v_x, v_y, v_z) (m/s, in the wheel's own frame: v_y is the side slip), rotation rate omega about +y (rad/s,
positive: the wheel drives toward +x, clockwise seen with x right and z up, as in 2D) and phase phi (rad, the
wheel's turn from its rest position).  A body point at rest position p sits at r = R_y(phi) p from the axle
(the rotation of eq. 1.9 about y) and moves at v = V + omega (r_z, 0, -r_x).

Loads (rows of ``out``, columns ``L3_*``): force (F_x, F_y, F_z) (N), moment about the axle M = sum r x F (N m),
the drive torque (N m, -M_y: the 2D kernels' (r x f)_z, CCW positive) and the facets in contact, each the mean
over ``n_phase`` phases phi + k period / n_phase.
"""

import math

import numpy as np
from numba import njit

from rftcore.kernels.integrator import (
    _A,
    _B,
    _C,
    _all_finite,
    _error_norm,
    _grow,
    _initial_step,
    _runaway,
    _shrink,
    _stage_sum,
    _step_end,
    _step_size,
)
from rftcore.kernels.layout import NON_FINITE, OK, RUNAWAY, SANK, STEP_BUDGET, STEP_UNDERFLOW

#: The 20 monomials T_k of the fits, as exponents of (x1, x2, x3), in the coefficient table's order
#: (1, x1, x2, x3, x1^2, x2^2, x3^2, x1x2, x2x3, x3x1, x1^3, x2^3, x3^3, x1x2^2, x2x1^2, x2x3^2, x3x2^2, x3x1^2,
#: x1x3^2, x1x2x3).
MONOMIALS = (
    (0, 0, 0),
    (1, 0, 0),
    (0, 1, 0),
    (0, 0, 1),
    (2, 0, 0),
    (0, 2, 0),
    (0, 0, 2),
    (1, 1, 0),
    (0, 1, 1),
    (1, 0, 1),
    (3, 0, 0),
    (0, 3, 0),
    (0, 0, 3),
    (1, 2, 0),
    (2, 1, 0),
    (0, 1, 2),
    (0, 2, 1),
    (2, 0, 1),
    (1, 0, 2),
    (1, 1, 1),
)
N_TERMS = 20

# Columns of a state row.
Q3_SINKAGE = 0  # m
Q3_VX = 1  # m/s
Q3_VY = 2  # m/s, side slip
Q3_VZ = 3  # m/s
Q3_OMEGA = 4  # rad/s about +y
Q3_PHASE = 5  # rad
N_STATE3 = 6

# Columns of a load row.
L3_FX = 0
L3_FY = 1
L3_FZ = 2
L3_MX = 3
L3_MY = 4
L3_MZ = 5
L3_TORQUE = 6  # -M_y: the 2D convention (CCW positive seen with x right, z up)
L3_CONTACT = 7
N_LOAD3 = 8

#: A facet leads when n . v_hat >= -LEADING_TOLERANCE: a sidewall moving in its own plane (n . v = 0 up to
#: rounding) counts on both sides, as the rule n . v >= 0 says, whatever the rounding of its normal.
LEADING_TOLERANCE = 1e-9


@njit(cache=True, inline="always", error_model="numpy")
def _fits(coeffs, x1, x2, x3):
    """(f1, f2, f3) at (x1, x2, x3): the 20 monomials of :data:`MONOMIALS` against ``coeffs`` float64[3, 20]."""
    a2 = x1 * x1
    b2 = x2 * x2
    c2 = x3 * x3
    terms = (
        1.0,
        x1,
        x2,
        x3,
        a2,
        b2,
        c2,
        x1 * x2,
        x2 * x3,
        x3 * x1,
        a2 * x1,
        b2 * x2,
        c2 * x3,
        x1 * b2,
        x2 * a2,
        x2 * c2,
        x3 * b2,
        x3 * a2,
        x1 * c2,
        x1 * x2 * x3,
    )
    f1 = 0.0
    f2 = 0.0
    f3 = 0.0
    for k in range(N_TERMS):
        t = terms[k]
        f1 += coeffs[0, k] * t
        f2 += coeffs[1, k] * t
        f3 += coeffs[2, k] * t
    return f1, f2, f3


@njit(cache=True, inline="always", error_model="numpy")
def generic_response(nx, ny, nz, ux, uy, uz, coeffs):
    """alpha_gen (dimensionless) of a facet of outward unit normal n moving along the unit vector u = v_hat.

    g_hat = (0, 0, -1); n_p = n where n . g_hat > 0, else -n.  Returns (alpha_x, alpha_y, alpha_z).
    """
    if -nz > 0.0:
        px, py, pz = nx, ny, nz
    else:
        px, py, pz = -nx, -ny, -nz
    x1 = -uz
    x2 = -pz
    x3 = px * ux + py * uy + pz * uz
    f1, f2, f3 = _fits(coeffs, x1, x2, x3)
    return f1 * px + f2 * ux, f1 * py + f2 * uy, f1 * pz + f2 * uz - f3


@njit(cache=True, inline="always", error_model="numpy")
def facet_stress(nx, ny, nz, ux, uy, uz, coeffs, xi_n, mu_surf, ramp=0.0):
    """alpha (N/m^3) of a facet (outward unit normal n, unit velocity u): the interface rule on alpha_gen.

    alpha_n = -|alpha_gen . n| n (compressive), alpha_t = alpha_gen - (alpha_gen . n) n turned to oppose u,
    alpha = xi_n [alpha_n + min(mu_surf |alpha_n| / |alpha_t|, 1) alpha_t].  Returns (alpha_x, alpha_y, alpha_z).
    With ``ramp`` > 0 the turn is continuous: alpha_t times clip(-(t_hat . u) / ramp, -1, 1) instead of its sign
    (the step flips alpha_t wherever it crosses perpendicular to u, where it does no work: a jump the dynamics
    would chatter on).
    """
    ax, ay, az = generic_response(nx, ny, nz, ux, uy, uz, coeffs)
    an = ax * nx + ay * ny + az * nz
    tx = ax - an * nx
    ty = ay - an * ny
    tz = az - an * nz
    pressure = abs(an)
    t_norm = math.sqrt(tx * tx + ty * ty + tz * tz)
    along = tx * ux + ty * uy + tz * uz
    turn = -1.0 if along > 0.0 else 1.0
    if ramp > 0.0 and t_norm > 0.0:
        turn = min(1.0, max(-1.0, -along / (ramp * t_norm)))
    share = 1.0
    if t_norm > 0.0:
        share = turn * min(mu_surf * pressure / t_norm, 1.0)
    elif turn < 0.0:
        share = -1.0
    return (
        xi_n * (-pressure * nx + share * tx),
        xi_n * (-pressure * ny + share * ty),
        xi_n * (-pressure * nz + share * tz),
    )


@njit(cache=True, error_model="numpy")
def generic_response_grid(normals, directions, coeffs):
    """alpha_gen at each (n, v_hat) pair: float64[n, 3] from unit ``normals`` and ``directions`` float64[n, 3]."""
    out = np.empty((normals.shape[0], 3))
    for i in range(normals.shape[0]):
        n = normals[i]
        u = directions[i]
        out[i, 0], out[i, 1], out[i, 2] = generic_response(n[0], n[1], n[2], u[0], u[1], u[2], coeffs)
    return out


@njit(cache=True, error_model="numpy")
def stress_grid(normals, directions, coeffs, xi_n, mu_surf):
    """alpha (N/m^3) at each (n, v_hat) pair, as :func:`generic_response_grid` with the interface rule."""
    out = np.empty((normals.shape[0], 3))
    for i in range(normals.shape[0]):
        n = normals[i]
        u = directions[i]
        out[i, 0], out[i, 1], out[i, 2] = facet_stress(n[0], n[1], n[2], u[0], u[1], u[2], coeffs, xi_n, mu_surf)
    return out


@njit(cache=True, error_model="numpy")
def alpha_angles(beta, gamma, psi, coeffs):
    """The angle form: (alpha_r, alpha_theta, alpha_z) of alpha_gen at each (beta, gamma, psi) (rad), flat arrays.

    beta: the plate's attack angle, gamma: the intrusion angle (pi/2 straight down), psi: the angle between the
    plate's horizontal normal and the horizontal direction of motion.
    """
    n = beta.shape[0]
    ar = np.empty(n)
    at = np.empty(n)
    az = np.empty(n)
    for i in range(n):
        sb = math.sin(beta[i])
        cb = math.cos(beta[i])
        sg = math.sin(gamma[i])
        cg = math.cos(gamma[i])
        cp = math.cos(psi[i])
        f1, f2, f3 = _fits(coeffs, sg, cb, cp * cg * sb + sg * cb)
        ar[i] = f1 * sb * cp + f2 * cg
        at[i] = f1 * sb * math.sin(psi[i])
        az[i] = -f1 * cb - f2 * sg - f3
    return ar, at, az


@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def _phase_loads(phase, vx, vy, vz, z_axle, omega, cx, cy, cz, nx, ny, nz, area, coeffs, xi_n, mu_surf, ramp, acc, w):
    """Adds ``w`` x (F, M, torque, contacts) at one phase to ``acc`` (float64[N_LOAD3]).

    ``ramp`` 0 is the rule n . v_hat >= 0 (a step); ``ramp`` > 0 weighs each facet's force by
    clip(1/2 + n . v_hat / (2 ramp), 0, 1): a facet and its opposite face (a plate's two sides) then share the
    force continuously as the motion turns through the plate's plane, instead of switching (a jump of the
    normal part, which the interface rule makes compressive on whichever face leads).  Dimensionless, on the
    direction of motion, so the loads stay rate independent."""
    c = math.cos(phase)
    s = math.sin(phase)
    fx_t = 0.0
    fy_t = 0.0
    fz_t = 0.0
    mx_t = 0.0
    my_t = 0.0
    mz_t = 0.0
    n_contact = 0.0
    for i in range(cx.shape[0]):
        rz = -s * cx[i] + c * cz[i]
        depth = -(z_axle + rz)
        if depth <= 0.0:
            continue
        rx = c * cx[i] + s * cz[i]
        ry = cy[i]
        ux = vx + omega * rz
        uy = vy
        uz = vz - omega * rx
        speed = math.sqrt(ux * ux + uy * uy + uz * uz)
        if speed == 0.0:
            continue  # no direction of motion: no resistive force
        ux /= speed
        uy /= speed
        uz /= speed
        mx = c * nx[i] + s * nz[i]
        my = ny[i]
        mz = -s * nx[i] + c * nz[i]
        lead = mx * ux + my * uy + mz * uz
        share = 1.0
        if ramp > 0.0:
            share = min(1.0, max(0.0, 0.5 + 0.5 * lead / ramp))
            if share == 0.0:
                continue  # trailing facet
        elif lead < -LEADING_TOLERANCE:
            continue  # trailing facet
        ax, ay, az = facet_stress(mx, my, mz, ux, uy, uz, coeffs, xi_n, mu_surf, ramp)
        scale = share * depth * area[i]
        fx = ax * scale
        fy = ay * scale
        fz = az * scale
        fx_t += fx
        fy_t += fy
        fz_t += fz
        mx_t += ry * fz - rz * fy
        my_t += rz * fx - rx * fz
        mz_t += rx * fy - ry * fx
        n_contact += 1.0 if (fx != 0.0 or fy != 0.0 or fz != 0.0) else 0.0
    acc[L3_FX] += w * fx_t
    acc[L3_FY] += w * fy_t
    acc[L3_FZ] += w * fz_t
    acc[L3_MX] += w * mx_t
    acc[L3_MY] += w * my_t
    acc[L3_MZ] += w * mz_t
    acc[L3_TORQUE] -= w * my_t
    acc[L3_CONTACT] += w * n_contact


@njit(cache=True, error_model="numpy")
def mesh_loads(states, outer_radius, cx, cy, cz, nx, ny, nz, area, coeffs, xi_n, mu_surf, ramp, n_phase, period, out):
    """Loads at every state into ``out`` (float64[n, N_LOAD3]), phase-averaged over ``n_phase`` phases.

    - ``states`` : float64[n, N_STATE3] (columns ``Q3_*``); ``outer_radius`` : m, the axle at z = R_out - h.
    - ``cx, cy, cz`` : float64[n_facet], m, facet centroids at rest (axle at the origin); ``nx, ny, nz`` : their
      outward unit normals; ``area`` : m^2.
    - ``coeffs`` : float64[3, 20], the fits' coefficients; ``xi_n`` : N/m^3; ``mu_surf`` : interface friction.
    - ``ramp`` : the leading rule's ramp on n . v_hat (0: the step n . v_hat >= 0; see :func:`_phase_loads`).
    - ``n_phase`` : int >= 1; ``period`` : rad, the phases are phi + k period / n_phase.
    """
    w = 1.0 / n_phase
    for j in range(states.shape[0]):
        acc = out[j]
        acc[:] = 0.0
        z_axle = outer_radius - states[j, Q3_SINKAGE]
        for p in range(n_phase):
            _phase_loads(
                states[j, Q3_PHASE] + p * period / n_phase,
                states[j, Q3_VX],
                states[j, Q3_VY],
                states[j, Q3_VZ],
                z_axle,
                states[j, Q3_OMEGA],
                cx,
                cy,
                cz,
                nx,
                ny,
                nz,
                area,
                coeffs,
                xi_n,
                mu_surf,
                ramp,
                acc,
                w,
            )


# ---------------------------------------------------------------- planar dynamics under the 3D law
# The wheel drives straight in the x-z plane (its axle velocity (v_x, v_x tan a, v_z): a side-slip angle a is
# held as a kinematic constraint); F_y and the moments about x and z are recorded, not integrated.  The step
# control is ode45's (rftcore.kernels.integrator's helpers, called, not copied); the output stream is the step
# ends, stored in a ring buffer of rows (t, v_x, v_z, x, z, E, F_y, M_x, M_z).

# Columns of a dynamics parameter row.
D_OMEGA = 0  # rad/s
D_MASS = 1  # kg
D_GRAVITY = 2  # m/s^2
D_DRAWBAR = 3  # N, opposing +x
D_SPRING_MASS = 4  # kg, lift of the rig spring as mass
D_TAN_SLIP = 5  # tan of the side-slip angle
D_XI_N = 6  # N/m^3
D_MU_SURF = 7
D_RAMP = 8  # the leading rule's ramp (see _phase_loads)
D_V_LIMIT = 9  # m/s, an axle speed above this ends the run as RUNAWAY (0: no limit), as layout.S_V_LIMIT
N_DPARAMS = 10

# Columns of an output row.
T_T = 0
T_VX = 1
T_VZ = 2
T_X = 3
T_Z = 4
T_E = 5
T_FY = 6
T_MX = 7
T_MZ = 8
N_TRAJ3 = 9


@njit(cache=True, error_model="numpy")
def planar_rhs(t, y, out, cx, cy, cz, nx, ny, nz, area, coeffs, params, acc):
    """d/dt (v_x, v_z, x, z, E) into ``out`` (eq. 1.16 with the 3D loads); ``acc`` float64[N_LOAD3] receives
    the loads at (t, y)."""
    omega = params[D_OMEGA]
    acc[:] = 0.0
    _phase_loads(
        omega * t,
        y[0],
        y[0] * params[D_TAN_SLIP],
        y[1],
        y[3],
        omega,
        cx,
        cy,
        cz,
        nx,
        ny,
        nz,
        area,
        coeffs,
        params[D_XI_N],
        params[D_MU_SURF],
        params[D_RAMP],
        acc,
        1.0,
    )
    mass = params[D_MASS]
    g = params[D_GRAVITY]
    out[0] = (acc[L3_FX] - params[D_DRAWBAR]) / mass
    out[1] = (acc[L3_FZ] - mass * g + params[D_SPRING_MASS] * g) / mass
    out[2] = y[0]
    out[3] = y[1]
    out[4] = omega * acc[L3_TORQUE]


@njit(cache=True, error_model="numpy")
def _store(traj, n, t, y, acc):
    row = n % traj.shape[0]
    traj[row, T_T] = t
    traj[row, T_VX] = y[0]
    traj[row, T_VZ] = y[1]
    traj[row, T_X] = y[2]
    traj[row, T_Z] = y[3]
    traj[row, T_E] = y[4]
    traj[row, T_FY] = acc[L3_FY]
    traj[row, T_MX] = acc[L3_MX]
    traj[row, T_MZ] = acc[L3_MZ]
    return n + 1


@njit(cache=True, nogil=True, error_model="numpy")  # nogil: api.rft3d.sweep runs points on threads
def integrate_planar(y0, t_end, rtol, atol, max_step, max_steps, z_floor, cx, cy, cz, nx, ny, nz, area, coeffs,
                     params, traj):  # fmt: skip
    """Integrate (v_x, v_z, x, z, E) from t = 0 over [0, t_end] with ode45's method and step control.

    ``traj`` float64[n_cap, N_TRAJ3] is a ring buffer of output rows (the step ends, with the loads F_y, M_x,
    M_z there).  The run ends early as ``SANK`` below ``z_floor`` and as ``RUNAWAY`` where the axle's speed
    exceeds ``params[D_V_LIMIT]``.  Returns (status code of :mod:`rftcore.kernels.layout`, rows written,
    steps, t reached).
    """
    n_state = 5
    K = np.empty((7, n_state))
    y = y0.copy()
    ynew = np.empty(n_state)
    ystage = np.empty(n_state)
    acc = np.empty(N_LOAD3)
    hmax = max_step if max_step > 0.0 else 0.1 * t_end
    threshold = atol / rtol
    power = 0.2
    v_limit = params[D_V_LIMIT]
    t = 0.0
    planar_rhs(t, y, K[0], cx, cy, cz, nx, ny, nz, area, coeffs, params, acc)
    n_out = _store(traj, np.int64(0), t, y, acc)  # int64 as in the loop: one compilation of _store, not two
    absh = _initial_step(t, t_end, hmax, y, K[0], threshold, rtol, power)
    n_steps = 0
    done = False
    while not done:
        hmin, absh, h, done = _step_size(t, t_end, absh, hmax)
        nofailed = True
        while True:
            n_steps += 1
            if n_steps > max_steps:
                return STEP_BUDGET, n_out, n_steps, t
            for s in range(1, 6):
                _stage_sum(y, h, K, _A[s], s, ystage)
                planar_rhs(t + _C[s] * h, ystage, K[s], cx, cy, cz, nx, ny, nz, area, coeffs, params, acc)
            _stage_sum(y, h, K, _B, 6, ynew)
            tnew, h = _step_end(t, h, done, t_end)
            planar_rhs(tnew, ynew, K[6], cx, cy, cz, nx, ny, nz, area, coeffs, params, acc)
            err = _error_norm(y, ynew, K, threshold) * absh
            if not math.isfinite(err):
                err = math.inf
            if err > rtol:
                if absh <= hmin:
                    return STEP_UNDERFLOW, n_out, n_steps, t
                absh = _shrink(absh, hmin, err, rtol, power, nofailed)
                nofailed = False
                h = absh
                done = False
            else:
                break
        if not _all_finite(ynew):
            return NON_FINITE, n_out, n_steps, t
        n_out = _store(traj, n_out, tnew, ynew, acc)  # acc: the loads of the last evaluation, f(t_new, y_new)
        if ynew[3] < z_floor:
            return SANK, n_out, n_steps, tnew
        if _runaway(ynew, v_limit):
            return RUNAWAY, n_out, n_steps, tnew
        if done:
            break
        if nofailed:
            absh = _grow(absh, err, rtol, power)
        t = tnew
        for i in range(n_state):
            y[i] = ynew[i]
            K[0, i] = K[6, i]
    return OK, n_out, n_steps, t_end
