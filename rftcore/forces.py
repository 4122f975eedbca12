"""Numba kernels for the RFT element forces and the wheel's equations of motion.

Pure functions over float64 arrays (thesis eqs. 1.3-1.4, 1.9-1.16, A.2, A.4).
Validation and unit conversion live in :mod:`rftcore.simulate`; every kernel
here has a plain NumPy twin in ``tests/reference.py``.

Conventions (A.1/A.2): x to the right, z up, the sand surface at z = 0, omega
positive clockwise.  A body point at rest position (x0, z0) in the wheel
frame sits at r = R(-omega t) (x0, z0) from the axle (eq. 1.9), moves at
v = V + omega (r_z, -r_x) (eqs. 1.10-1.11), and its attack angle grows as
beta0 + omega t (eq. 1.12).

Two reformulations avoid trigonometry per segment, with identical values:
- beta enters the fits only through 2 beta, so the thesis' wrapping of beta
  into [-pi/2, pi/2] (eq. 1.12) changes nothing; cos/sin(2 beta) follow from
  cos/sin(2 beta0) and cos/sin(2 omega t) by the angle-addition rule.
- gamma of eq. 1.13 (atan(v_z/v_x), plus pi where v_x >= 0) is the direction
  angle of -v, so cos(gamma) = -v_x/|v| and sin(gamma) = -v_z/|v|.  At |v| = 0
  MATLAB's atan(0/0) is NaN; we take gamma = pi (the v_x >= 0 branch with
  atan(0) = 0), a choice of measure zero.
"""

import math

import numpy as np
from numba import njit

# Layout of the per-point parameter vector passed to the kernels.
P_OMEGA = 0  # rad/s, clockwise positive
P_MASS = 1  # kg, inertial mass
P_GRAVITY = 2  # m/s^2
P_WIDTH = 3  # m, out-of-plane width D
P_DRAWBAR = 4  # N, opposing +x motion (eq. 1.16)
P_SPRING_MASS = 5  # kg, the rig spring's lift expressed as mass (A.2: Fspring * g)
P_SMOOTHING = 6  # m/s, ramp width of the solid-wheel contact rule (0 = thesis' step)
N_PARAMS = 7


@njit(cache=True, inline="always", error_model="numpy")
def alpha_from_trig(cos2b, sin2b, cos_g, sin_g, k):
    """(alpha_x, alpha_z) from cos/sin of 2 beta and of gamma (eqs. 1.3-1.4).

    ``k`` is the tuple of 24 coefficients from :func:`coefficient_tuple`: A,
    B, C, D as [m+1, n] row-major, already multiplied by zeta, in N/m^3.  A
    tuple, not an array, so that the values stay in registers across the
    caller's segment loop.
    """
    # cos/sin of (2 m beta + n gamma) for m = -1, 0, 1 and n = 0, 1.
    c_m1_0 = cos2b
    s_m1_0 = -sin2b
    c_m1_1 = cos2b * cos_g + sin2b * sin_g
    s_m1_1 = cos2b * sin_g - sin2b * cos_g
    c_p1_1 = cos2b * cos_g - sin2b * sin_g
    s_p1_1 = sin2b * cos_g + cos2b * sin_g
    az = (
        k[0] * c_m1_0 + k[1] * c_m1_1 + k[2] + k[3] * cos_g + k[4] * cos2b + k[5] * c_p1_1
        + k[6] * s_m1_0 + k[7] * s_m1_1 + k[9] * sin_g + k[10] * sin2b + k[11] * s_p1_1
    )
    ax = (
        k[12] * c_m1_0 + k[13] * c_m1_1 + k[14] + k[15] * cos_g + k[16] * cos2b + k[17] * c_p1_1
        + k[18] * s_m1_0 + k[19] * s_m1_1 + k[21] * sin_g + k[22] * sin2b + k[23] * s_p1_1
    )
    return ax, az


@njit(cache=True, inline="always", error_model="numpy")
def coefficient_tuple(coeffs):
    """The float64[24] coefficient vector as a tuple (see :func:`alpha_from_trig`)."""
    return (coeffs[0], coeffs[1], coeffs[2], coeffs[3], coeffs[4], coeffs[5], coeffs[6], coeffs[7],
            coeffs[8], coeffs[9], coeffs[10], coeffs[11], coeffs[12], coeffs[13], coeffs[14], coeffs[15],
            coeffs[16], coeffs[17], coeffs[18], coeffs[19], coeffs[20], coeffs[21], coeffs[22], coeffs[23])


@njit(cache=True, error_model="numpy")
def alpha_grid(beta, gamma, coeffs):
    """alpha_x, alpha_z (N/m^3) at each (beta, gamma) pair of two flat arrays."""
    k = coefficient_tuple(coeffs)
    n = beta.shape[0]
    ax = np.empty(n)
    az = np.empty(n)
    for i in range(n):
        ax[i], az[i] = alpha_from_trig(math.cos(2.0 * beta[i]), math.sin(2.0 * beta[i]), math.cos(gamma[i]), math.sin(gamma[i]), k)
    return ax, az


# Reassociation lets LLVM vectorise the sums over segments; no finite-math
# assumptions are made, so NaN and Inf still propagate to the integrator.
@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def wheel_loads(t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """Total resistive (F_x, F_z) and torque about the axle (z component, CCW positive).

    For each segment: rotate its rest position and normal by omega t (eq. 1.9),
    add the rotation to the axle velocity (eqs. 1.10-1.11), take the depth
    clipped at 0 (eq. 1.2: no force above the surface), and for a solid wheel
    keep the force only while the outward normal points into the velocity
    (section 2.2, A.4), or with ``smoothing`` > 0 (m/s) a share
    min(1, n.v / smoothing) of it.  f = alpha L_seg W depth (eqs. 1.14-1.15).

    Two passes: the first finds the buried segments (a cheap test; most of a
    wheel is above the sand), the second, branch-free, computes their forces.
    """
    omega = params[P_OMEGA]
    width = params[P_WIDTH]
    smoothing = params[P_SMOOTHING]
    vx_axle = state[0]
    vz_axle = state[1]
    z_axle = state[3]
    k = coefficient_tuple(coeffs)
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    c2 = c * c - s * s
    s2 = 2.0 * s * c
    fx_tot = 0.0
    fz_tot = 0.0
    torque = 0.0
    # Pass 1: which segments are below the surface (most of a wheel is above it).
    n = seg_x.shape[0]
    buried = np.empty(n, dtype=np.int64)
    n_buried = 0
    for i in range(n):
        if z_axle + (-s * seg_x[i] + c * seg_z[i]) < 0.0:
            buried[n_buried] = i
            n_buried += 1
    # Pass 2: forces on those only.
    for j in range(n_buried):
        i = buried[j]
        rx = c * seg_x[i] + s * seg_z[i]
        rz = -s * seg_x[i] + c * seg_z[i]
        depth = max(-(z_axle + rz), 0.0)
        vx = vx_axle + omega * rz
        vz = vz_axle - omega * rx
        area_depth = seg_len[i] * width * depth
        if solid:
            nv = (c * seg_nx[i] + s * seg_nz[i]) * vx + (-s * seg_nx[i] + c * seg_nz[i]) * vz
            if smoothing > 0.0:
                area_depth *= min(1.0, max(0.0, nv / smoothing))
            else:
                area_depth = area_depth if nv > 0.0 else 0.0  # A.4: (dot(n, v) > 0) multiplies the force
        speed2 = vx * vx + vz * vz
        inv_speed = 1.0 / math.sqrt(speed2) if speed2 > 0.0 else 0.0
        cos_g = -vx * inv_speed if speed2 > 0.0 else -1.0
        sin_g = -vz * inv_speed
        cos2b = seg_cos2b[i] * c2 - seg_sin2b[i] * s2
        sin2b = seg_sin2b[i] * c2 + seg_cos2b[i] * s2
        ax, az = alpha_from_trig(cos2b, sin2b, cos_g, sin_g, k)
        fx = ax * area_depth
        fz = az * area_depth
        fx_tot += fx
        fz_tot += fz
        torque += rx * fz - rz * fx  # (r x f)_z, A.2
    return fx_tot, fz_tot, torque


@njit(cache=True, error_model="numpy")
def wheel_rhs(t, state, out, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """Time derivative of (v_x, v_z, x, z, E) into ``out`` (eq. 1.16, A.2)."""
    fx, fz, torque = wheel_loads(t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs)
    mass = params[P_MASS]
    g = params[P_GRAVITY]
    out[0] = (fx - params[P_DRAWBAR]) / mass
    out[1] = (fz - mass * g + params[P_SPRING_MASS] * g) / mass
    out[2] = state[0]
    out[3] = state[1]
    out[4] = params[P_OMEGA] * torque  # dE/dt: power dissipated in the sand


@njit(cache=True, error_model="numpy")
def segment_forces(t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """Per-segment positions, velocities and forces at one instant (for plots and animations).

    Returns float64[n_seg, 6]: x, z (absolute), v_x, v_z, f_x, f_z.  Forces come
    from :func:`wheel_loads` on one segment at a time, so there is one force law.
    """
    n = seg_x.shape[0]
    out = np.empty((n, 6))
    omega = params[P_OMEGA]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    for i in range(n):
        rx = c * seg_x[i] + s * seg_z[i]
        rz = -s * seg_x[i] + c * seg_z[i]
        fx, fz, _ = wheel_loads(t, state, seg_x[i:i + 1], seg_z[i:i + 1], seg_cos2b[i:i + 1], seg_sin2b[i:i + 1],
                                seg_len[i:i + 1], seg_nx[i:i + 1], seg_nz[i:i + 1], solid, params, coeffs)
        out[i, 0] = state[2] + rx
        out[i, 1] = state[3] + rz
        out[i, 2] = state[0] + omega * rz
        out[i, 3] = state[1] - omega * rx
        out[i, 4] = fx
        out[i, 5] = fz
    return out


@njit(cache=True, error_model="numpy")
def loads_along(times, states, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """F_x, F_z and torque at each (t, state) of a trajectory: float64[n, 3]."""
    out = np.empty((times.shape[0], 3))
    for j in range(times.shape[0]):
        out[j, 0], out[j, 1], out[j, 2] = wheel_loads(times[j], states[j], seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len,
                                                      seg_nx, seg_nz, solid, params, coeffs)
    return out
