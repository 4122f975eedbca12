"""Numba kernels for the RFT element forces and the wheel's equations of motion.

Pure functions over float64 arrays (thesis eqs. 1.3-1.4, 1.9-1.16, A.2, A.4).
Validation and unit conversion live in :mod:`rftcore.api.simulation`; every kernel
here has a plain NumPy twin in ``tests/reference.py``.

Conventions (A.1/A.2): x to the right, z up, the sand surface at z = 0, omega
positive clockwise.  A body point at rest position (x0, z0) in the wheel
frame sits at r = R(-omega t) (x0, z0) from the axle (eq. 1.9), moves at
v = V + omega (r_z, -r_x) (eqs. 1.10-1.11), and its attack angle grows as
beta0 + omega t (eq. 1.12).

Two reformulations avoid trigonometry per segment, with identical values
(up to rounding):
- beta enters the fits only through 2 beta, so the thesis' wrapping of beta
  into [-pi/2, pi/2] (eq. 1.12) changes nothing; the angle-addition rule
  moves the rotation by 2 omega t onto the fit coefficients, once per call
  (:func:`rotated_basis`), so segments keep their rest cos/sin(2 beta0).
- gamma of eq. 1.13 (atan(v_z/v_x), plus pi where v_x >= 0) is the direction
  angle of -v, so cos(gamma) = -v_x/|v| and sin(gamma) = -v_z/|v|.  At |v| = 0
  MATLAB's atan(0/0) is NaN; we take gamma = pi (the v_x >= 0 branch with
  atan(0) = 0), a choice of measure zero.

Parameters shared by the kernels (n_seg segments; positions in the wheel frame at rest, t = 0, axle at the
origin), as :func:`rftcore.api.packing.pack` builds them from a :class:`rftcore.model.geometry.WheelGeometry`:

- ``t`` : float, s, time since the start (the wheel has turned by omega t, clockwise).
- ``state`` : float64[5], (v_x m/s, v_z m/s, x m, z m, E J): axle velocity, axle position (z up, 0 on the
  surface) and the energy dissipated in the sand.
- ``seg_x, seg_z`` : float64[n_seg], m, each segment's midpoint.
- ``seg_cos2b, seg_sin2b`` : float64[n_seg], cos and sin of twice each segment's rest attack angle beta0.
- ``seg_len`` : float64[n_seg], m, segment lengths.
- ``seg_nx, seg_nz`` : float64[n_seg], each segment's unit outward normal (read only when ``solid``).
- ``chunk_edges, chunk_bounds`` : int64[m + 1] and float64[m, 4], the segments' chunks from
  :func:`segment_chunks`.
- ``solid`` : bool, apply the solid-wheel contact rule (section 2.2, A.4).
- ``params`` : float64[N_PARAMS], the ``P_*`` columns of :mod:`rftcore.kernels.layout`: omega (rad/s,
  clockwise positive), mass (kg), gravity (m/s^2), width D (m), drawbar (N), spring mass (kg), contact
  smoothing (m/s), direction smoothing (m/s), and the dynamic-RFT terms (lambda rho kg/m^3, surface-drop
  factor, wheel radius m; :func:`dynamic_wheel_loads`).
- ``coeffs`` : float64[24], N/m^3, the medium's fit coefficients A, B, C, D times zeta
  (:meth:`rftcore.model.media.Medium.kernel_coefficients`).
"""

import math

import numpy as np
from numba import njit

from rftcore.kernels.layout import (
    P_DIRECTION_SMOOTHING,
    P_DRAWBAR,
    P_DRFT_INERTIA,
    P_DRFT_RADIUS,
    P_DRFT_SURFACE_DROP,
    P_GRAVITY,
    P_MASS,
    P_OMEGA,
    P_SMOOTHING,
    P_SPRING_MASS,
    P_WIDTH,
)


@njit(cache=True, inline="always", error_model="numpy")
def fit_basis(coeffs):
    """Eqs. 1.3-1.4 regrouped as alpha = a0 + a1 c + a2 s + cos(gamma) (a3 + a4 c + a5 s)
    + sin(gamma) (a6 + a7 c + a8 s).

    ``coeffs`` is float64[24] from :meth:`rftcore.model.media.Medium.kernel_coefficients`:
    A, B, C, D as [m+1, n] row-major (m = -1, 0, 1; n = 0, 1), times zeta, in
    N/m^3.  c, s are cos/sin(2 beta).  Expanding cos/sin(2 m beta + n gamma)
    by the angle-addition rule gives the nine (a0..a8) of alpha_z, then the
    nine of alpha_x, as one tuple: values, not an array, so that they stay in
    registers across the segment loop.  B and D at m = n = 0 multiply sin(0) = 0 and drop out.
    """
    k = coeffs
    return (
        k[2],
        k[0] + k[4],
        k[10] - k[6],
        k[3],
        k[1] + k[5],
        k[11] - k[7],
        k[9],
        k[7] + k[11],
        k[1] - k[5],
        k[14],
        k[12] + k[16],
        k[22] - k[18],
        k[15],
        k[13] + k[17],
        k[23] - k[19],
        k[21],
        k[19] + k[23],
        k[13] - k[17],
    )


@njit(cache=True, inline="always", error_model="numpy")
def rotated_basis(b, c2, s2):
    """:func:`fit_basis` for attack angles advanced by an angle w, given cos/sin(2 w) = (c2, s2).

    With cos/sin(2 beta0 + 2 w) = (c c2 - s s2, s c2 + c s2), each pair
    (a1, a2) becomes (a1 c2 + a2 s2, a2 c2 - a1 s2) on the rest values c, s:
    the segment loop then needs no per-segment rotation of beta.

    ``b`` : tuple of 18 floats (N/m^3), a :func:`fit_basis` result; ``c2, s2`` : floats, cos and sin of 2 w.
    Returns the rotated tuple of 18 floats.
    """
    return (
        b[0],
        b[1] * c2 + b[2] * s2,
        b[2] * c2 - b[1] * s2,
        b[3],
        b[4] * c2 + b[5] * s2,
        b[5] * c2 - b[4] * s2,
        b[6],
        b[7] * c2 + b[8] * s2,
        b[8] * c2 - b[7] * s2,
        b[9],
        b[10] * c2 + b[11] * s2,
        b[11] * c2 - b[10] * s2,
        b[12],
        b[13] * c2 + b[14] * s2,
        b[14] * c2 - b[13] * s2,
        b[15],
        b[16] * c2 + b[17] * s2,
        b[17] * c2 - b[16] * s2,
    )


@njit(cache=True, inline="always", error_model="numpy")
def direction_coefficients(b, cos2b, sin2b):
    """At one attack angle: alpha_z = z0 + z_c cos(gamma) + z_s sin(gamma), the same for alpha_x.

    ``b`` : tuple of 18 floats (N/m^3) from :func:`fit_basis` (or :func:`rotated_basis`); ``cos2b, sin2b`` :
    floats, cos/sin(2 beta) of the segment.  Returns (z0, z_c, z_s, x0, x_c, x_s) in N/m^3: what is left of
    eqs. 1.3-1.4 for one segment.
    """
    return (
        b[0] + b[1] * cos2b + b[2] * sin2b,
        b[3] + b[4] * cos2b + b[5] * sin2b,
        b[6] + b[7] * cos2b + b[8] * sin2b,
        b[9] + b[10] * cos2b + b[11] * sin2b,
        b[12] + b[13] * cos2b + b[14] * sin2b,
        b[15] + b[16] * cos2b + b[17] * sin2b,
    )


@njit(cache=True, inline="always", error_model="numpy")
def alpha_from_direction(k, cos_g, sin_g):
    """(alpha_x, alpha_z) in N/m^3 from a :func:`direction_coefficients` tuple ``k`` and cos/sin(gamma) (floats)."""
    return k[3] + k[4] * cos_g + k[5] * sin_g, k[0] + k[1] * cos_g + k[2] * sin_g


@njit(cache=True, error_model="numpy")
def alpha_grid(beta, gamma, coeffs):
    """alpha_x, alpha_z (N/m^3) at each (beta, gamma) pair of two flat arrays.

    ``beta, gamma`` : float64[n], rad, attack and intrusion angles; ``coeffs`` : float64[24], N/m^3 (as for the
    other kernels).  Returns (alpha_x, alpha_z), each float64[n] in N/m^3.
    """
    b = fit_basis(coeffs)
    n = beta.shape[0]
    ax = np.empty(n)
    az = np.empty(n)
    for i in range(n):
        k = direction_coefficients(b, math.cos(2.0 * beta[i]), math.sin(2.0 * beta[i]))
        ax[i], az[i] = alpha_from_direction(k, math.cos(gamma[i]), math.sin(gamma[i]))
    return ax, az


# Chunks of consecutive segments, each with a bounding circle, let the force
# loop skip whole bars that are clear of the sand (most of a wheel, most of the time).
CHUNK_MIN = 16  # segments: a chunk ends where the bar ends (direction or length changes) once this long ...
CHUNK_MAX = 64  # ... and always at this length (curved bodies change direction at every segment)


@njit(cache=True, error_model="numpy")
def segment_chunks(seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len):
    """Split the segments into chunks: (edges int64[m + 1], bounds float64[m, 4]).

    ``seg_x, seg_z`` : float64[n_seg], m, midpoints; ``seg_cos2b, seg_sin2b`` : float64[n_seg], cos/sin(2 beta0);
    ``seg_len`` : float64[n_seg], m (see the module docstring).

    Chunk q holds segments edges[q] .. edges[q + 1] - 1; bounds[q, :3] is the
    centre (x, z) and radius of a circle holding all their midpoints, widened
    by 1e-12 of the coordinates' size so that rounding can never make the
    test skip a buried midpoint; bounds[q, 3] is 1 where all its segments
    share one attack angle and length (a straight bar), else 0.  Centres and radii are in m.
    """
    n = seg_x.shape[0]
    edges = np.empty(n + 1, dtype=np.int64)
    edges[0] = 0
    m = 0
    start = 0
    for i in range(1, n + 1):
        size = i - start
        bar_ends = i < n and (
            seg_cos2b[i] != seg_cos2b[i - 1] or seg_sin2b[i] != seg_sin2b[i - 1] or seg_len[i] != seg_len[i - 1]
        )
        if i == n or size >= CHUNK_MAX or (size >= CHUNK_MIN and bar_ends):
            m += 1
            edges[m] = i
            start = i
    bounds = np.empty((m, 4))
    for q in range(m):
        a = edges[q]
        b = edges[q + 1]
        cx = 0.5 * (seg_x[a:b].min() + seg_x[a:b].max())
        cz = 0.5 * (seg_z[a:b].min() + seg_z[a:b].max())
        radius = 0.0
        for i in range(a, b):
            radius = max(radius, math.hypot(seg_x[i] - cx, seg_z[i] - cz))
        bounds[q, 0] = cx
        bounds[q, 1] = cz
        bounds[q, 2] = radius + 1e-12 * (abs(cx) + abs(cz) + radius)
        straight = True
        for i in range(a + 1, b):
            straight = (
                straight and seg_cos2b[i] == seg_cos2b[a] and seg_sin2b[i] == seg_sin2b[a] and seg_len[i] == seg_len[a]
            )
        bounds[q, 3] = 1.0 if straight else 0.0
    return edges[: m + 1].copy(), bounds


@njit(cache=True, inline="always", error_model="numpy", fastmath={"reassoc", "contract"})
def segment_load(
    c,
    s,
    x,
    z,
    normal_x,
    normal_z,
    len_width,
    vx_axle,
    vz_axle,
    z_axle,
    omega,
    solid,
    smoothing,
    direction_smoothing2,
    k,
):
    """(f_x, f_z, torque) of one segment at rest position (x, z), the wheel turned by (c, s) = cos/sin(omega t).

    ``k`` is the segment's :func:`direction_coefficients` tuple and
    ``len_width`` its length times the width D.  Rotate (eq. 1.9), add the
    rotation to the axle velocity (eqs. 1.10-1.11), depth clipped at 0
    (eq. 1.2: no force above the surface), the solid-wheel rule (section 2.2,
    A.4: force only while the outward normal points into the velocity, or
    with ``smoothing`` > 0 m/s a share min(1, n.v / smoothing) of it), and
    f = alpha L_seg W depth (eqs. 1.14-1.15).  ``direction_smoothing2`` (m^2/s^2,
    0 in the thesis) is added to |v|^2 where v is normalised for gamma.

    - ``c, s`` : floats, cos and sin of omega t.
    - ``x, z`` : floats, m, the segment midpoint at rest (wheel frame).
    - ``normal_x, normal_z`` : floats, its unit outward normal at rest (read only when ``solid``).
    - ``len_width`` : float, m^2, segment length times the width D.
    - ``vx_axle, vz_axle`` : floats, m/s, axle velocity; ``z_axle`` : float, m, axle height.
    - ``omega`` : float, rad/s, clockwise positive.
    - ``solid`` : bool; ``smoothing`` : float, m/s, the contact-rule ramp (0: the thesis' step).
    - ``direction_smoothing2`` : float, m^2/s^2; ``k`` : tuple of 6 floats, N/m^3.

    Returns (f_x N, f_z N, torque N m about the axle, CCW positive).
    """
    rx = c * x + s * z
    rz = -s * x + c * z
    depth = max(-(z_axle + rz), 0.0)
    vx = vx_axle + omega * rz
    vz = vz_axle - omega * rx
    area_depth = len_width * depth
    if solid:
        nv = (c * normal_x + s * normal_z) * vx + (-s * normal_x + c * normal_z) * vz
        if smoothing > 0.0:
            area_depth *= min(1.0, max(0.0, nv / smoothing))
        else:
            area_depth = area_depth if nv > 0.0 else 0.0  # A.4: (dot(n, v) > 0) multiplies the force
    speed2 = vx * vx + vz * vz + direction_smoothing2
    inv_speed = 1.0 / math.sqrt(speed2) if speed2 > 0.0 else 0.0
    cos_g = -vx * inv_speed if speed2 > 0.0 else -1.0
    sin_g = -vz * inv_speed
    ax, az = alpha_from_direction(k, cos_g, sin_g)
    fx = ax * area_depth
    fz = az * area_depth
    return fx, fz, rx * fz - rz * fx  # torque: (r x f)_z, A.2


@njit(cache=True, error_model="numpy")
def dynamic_wheel_loads(t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """(F_x, F_z, torque) by dynamic RFT: the sum over segments of :func:`dynamic_segment_loads`; N, N, N m.

    Called by :func:`wheel_loads` when ``params[P_DRFT_INERTIA]`` or ``params[P_DRFT_SURFACE_DROP]`` is
    non-zero; arguments as there, without chunks (every segment is visited: the contact zone needs them all).
    """
    per = dynamic_segment_loads(
        t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs
    )
    fx_tot = 0.0
    fz_tot = 0.0
    torque = 0.0
    for i in range(per.shape[0]):  # in segment order, as the engine has always summed them
        fx_tot += per[i, 0]
        fz_tot += per[i, 1]
        torque += per[i, 2]
    return fx_tot, fz_tot, torque


@njit(cache=True, error_model="numpy")
def dynamic_segment_loads(t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """Each segment's (F_x, F_z, torque) by dynamic RFT (Agarwal, Karsai, Goldman & Kamrin 2021, eq. 4): float64[n, 3]
    (N, N, N m; zero above the surface).

    t = alpha(beta, gamma) H(-z~) |z~| - n lambda rho v_n^2, z~ = z + dh, per segment:

    - structural term: segments in the rear half of the contact zone feel the free surface lowered by
      dh = psi r (r omega^2 / g) (the paper's fit has psi = 1, r the wheel radius), i.e. their RFT load is
      :func:`segment_load` with the axle raised by dh.  The contact zone is the segments below the undisturbed
      surface that carry load (for a solid wheel: leading, n.v > 0); it is halved by the angle it subtends at
      the axle (Materials and Methods: "the division was based on the angle subtended by the contact region at
      the wheel center"); rear is the -x side (omega > 0 drives to +x).  So that the load stays continuous in
      the state, the zone's edges are interpolated to where depth or n.v of the next segment reaches 0, and a
      segment straddling the split gets the drop in proportion to its arc behind it (docs/model.md).
    - inertial term: each segment below its (lowered) surface and moving into the medium (a solid wheel's
      leading face, n.v > 0, with the contact-rule ramp when ``smoothing`` > 0; either face of a thin bar)
      gets -n lambda rho v_n^2 times its area, n its normal (a bar's from its attack angle).

    The contact zone is the whole wheel's, so a segment's load is its share of :func:`dynamic_wheel_loads`
    (per-segment plots draw what the simulation integrates).
    """
    omega = params[P_OMEGA]
    width = params[P_WIDTH]
    smoothing = params[P_SMOOTHING]
    direction_smoothing2 = params[P_DIRECTION_SMOOTHING] ** 2
    inertia = params[P_DRFT_INERTIA]
    radius = params[P_DRFT_RADIUS]
    drop = params[P_DRFT_SURFACE_DROP] * radius * (radius * omega * omega / params[P_GRAVITY])
    vx_axle = state[0]
    vz_axle = state[1]
    z_axle = state[3]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    b = rotated_basis(fit_basis(coeffs), c * c - s * s, 2.0 * s * c)
    n = seg_x.shape[0]
    depth = np.empty(n)
    lead = np.ones(n)  # n.v of a solid wheel's segment (contact needs > 0); 1 for a bar
    angle = np.empty(n)
    for i in range(n):
        rx = c * seg_x[i] + s * seg_z[i]
        rz = -s * seg_x[i] + c * seg_z[i]
        depth[i] = -(z_axle + rz)
        angle[i] = math.atan2(rx, -rz)  # from straight down, + toward +x
        if solid:
            lead[i] = (c * seg_nx[i] + s * seg_nz[i]) * (vx_axle + omega * rz) + (-s * seg_nx[i] + c * seg_nz[i]) * (
                vz_axle - omega * rx
            )
    lowest = math.inf
    highest = -math.inf
    if drop > 0.0:
        # The contact zone's angular extent, its edges interpolated toward the first neighbour out of contact
        # (where depth or n.v reaches 0), so that it moves continuously with the state.
        for i in range(n):
            if depth[i] <= 0.0 or lead[i] <= 0.0:
                continue
            lowest = min(lowest, angle[i])
            highest = max(highest, angle[i])
            for j in (i - 1 if i > 0 else n - 1, i + 1 if i < n - 1 else 0):
                reach = 0.5 * (seg_len[i] + seg_len[j]) * (1.0 + 1e-9)
                if j == i or (seg_x[i] - seg_x[j]) ** 2 + (seg_z[i] - seg_z[j]) ** 2 > reach * reach:
                    continue  # not the next segment along the body
                if depth[j] > 0.0 and lead[j] > 0.0:
                    continue
                f = 1.0
                if depth[j] <= 0.0:
                    f = min(f, depth[i] / (depth[i] - depth[j]))
                if lead[j] <= 0.0:
                    f = min(f, lead[i] / (lead[i] - lead[j]))
                edge = angle[i] + f * (angle[j] - angle[i])
                lowest = min(lowest, edge)
                highest = max(highest, edge)
    split = 0.5 * (lowest + highest)
    out = np.zeros((n, 3))
    for i in range(n):
        if depth[i] <= 0.0:
            continue  # above the undisturbed surface (the drop only lowers it)
        rx = c * seg_x[i] + s * seg_z[i]
        rz = -s * seg_x[i] + c * seg_z[i]
        z_eff = z_axle
        if drop > 0.0 and lowest <= highest:
            # the share of the segment's arc (len / r seen from the axle) behind the split feels the drop
            arc = seg_len[i] / max(math.hypot(seg_x[i], seg_z[i]), 1e-12)
            z_eff += drop * min(1.0, max(0.0, (split - angle[i]) / arc + 0.5))
        len_width = seg_len[i] * width
        fx, fz, tq = segment_load(
            c,
            s,
            seg_x[i],
            seg_z[i],
            seg_nx[i],
            seg_nz[i],
            len_width,
            vx_axle,
            vz_axle,
            z_eff,
            omega,
            solid,
            smoothing,
            direction_smoothing2,
            direction_coefficients(b, seg_cos2b[i], seg_sin2b[i]),
        )
        if inertia > 0.0 and z_eff + rz < 0.0:
            if solid:
                nx0 = seg_nx[i]
                nz0 = seg_nz[i]
            else:  # a bar's normal (sin beta0, cos beta0), up to its sign (both faces act)
                half = 0.5 * math.atan2(seg_sin2b[i], seg_cos2b[i])
                nx0 = math.sin(half)
                nz0 = math.cos(half)
            nx = c * nx0 + s * nz0
            nz = -s * nx0 + c * nz0
            vn = nx * (vx_axle + omega * rz) + nz * (vz_axle - omega * rx)
            share = 1.0
            if solid:
                share = min(1.0, max(0.0, vn / smoothing)) if smoothing > 0.0 else (1.0 if vn > 0.0 else 0.0)
            f = share * inertia * vn * abs(vn) * len_width  # lambda rho v_n^2 dA against the normal motion
            fx -= nx * f
            fz -= nz * f
            tq -= rx * nz * f - rz * nx * f
        out[i, 0] = fx
        out[i, 1] = fz
        out[i, 2] = tq
    return out


@njit(cache=True, error_model="numpy")
def dynamic_terms_on(params) -> bool:
    """Whether a dynamic-RFT term (inertia or surface drop, :func:`dynamic_wheel_loads`) is on."""
    return params[P_DRFT_INERTIA] != 0.0 or params[P_DRFT_SURFACE_DROP] != 0.0


@njit(cache=True, error_model="numpy")
def wheel_loads(
    t,
    state,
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
):
    """Total resistive (F_x N, F_z N, torque N m): :func:`rft_wheel_loads`, or :func:`dynamic_wheel_loads` when
    ``params[P_DRFT_INERTIA]`` or ``params[P_DRFT_SURFACE_DROP]`` is non-zero.  Arguments as :func:`rft_wheel_loads`.

    :func:`wheel_rhs` makes the same choice itself: with the choice inside the RFT sum, or in a function between
    the two, the integrator's right-hand side compiled 12-20% slower (0.91-0.97 against 0.80 us per call for the
    Table 2.3 Mars wheel; issue 22).
    """
    if dynamic_terms_on(params):
        return dynamic_wheel_loads(
            t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs
        )
    return rft_wheel_loads(
        t,
        state,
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


# Reassociation lets LLVM vectorise the sums over segments; no finite-math
# assumptions are made, so NaN and Inf still propagate to the integrator.
@njit(cache=True, error_model="numpy", fastmath={"reassoc", "contract"})
def rft_wheel_loads(
    t,
    state,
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
):
    """Total resistive (F_x, F_z) and torque about the axle (z component, CCW positive).

    The sum of :func:`segment_load` over the segments.

    Chunks (:func:`segment_chunks`) whose bounding circle is clear of the sand
    are skipped; in the others the run from the first to the last buried
    segment goes through one branch-free (vectorised) loop, where a segment
    above the surface has depth 0 and so no force.  A straight chunk has one
    attack angle, so its fit coefficients are taken once.

    Parameters ``t`` (s), ``state`` float64[5], the ``seg_*`` float64[n_seg], ``chunk_edges`` int64[m + 1],
    ``chunk_bounds`` float64[m, 4], ``solid``, ``params`` float64[N_PARAMS] and ``coeffs`` float64[24] are
    those described in the module docstring; only v_x, v_z and z of ``state`` are read.
    Returns (F_x N, F_z N, torque N m) of plain RFT (the dynamic-RFT terms: :func:`wheel_loads`).
    """
    omega = params[P_OMEGA]
    width = params[P_WIDTH]
    smoothing = params[P_SMOOTHING]
    direction_smoothing2 = params[P_DIRECTION_SMOOTHING] ** 2
    vx_axle = state[0]
    vz_axle = state[1]
    z_axle = state[3]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    b = rotated_basis(fit_basis(coeffs), c * c - s * s, 2.0 * s * c)
    fx_tot = 0.0
    fz_tot = 0.0
    torque = 0.0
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
        if chunk_bounds[q, 3] > 0.0:
            k = direction_coefficients(b, seg_cos2b[lo], seg_sin2b[lo])
            len_width = seg_len[lo] * width
            for i in range(lo, hi):
                fx, fz, tq = segment_load(
                    c,
                    s,
                    seg_x[i],
                    seg_z[i],
                    seg_nx[i],
                    seg_nz[i],
                    len_width,
                    vx_axle,
                    vz_axle,
                    z_axle,
                    omega,
                    solid,
                    smoothing,
                    direction_smoothing2,
                    k,
                )
                fx_tot += fx
                fz_tot += fz
                torque += tq
        else:
            for i in range(lo, hi):
                fx, fz, tq = segment_load(
                    c,
                    s,
                    seg_x[i],
                    seg_z[i],
                    seg_nx[i],
                    seg_nz[i],
                    seg_len[i] * width,
                    vx_axle,
                    vz_axle,
                    z_axle,
                    omega,
                    solid,
                    smoothing,
                    direction_smoothing2,
                    direction_coefficients(b, seg_cos2b[i], seg_sin2b[i]),
                )
                fx_tot += fx
                fz_tot += fz
                torque += tq
    return fx_tot, fz_tot, torque


@njit(cache=True, error_model="numpy")
def wheel_rhs(
    t,
    state,
    out,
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
):
    """Time derivative of (v_x, v_z, x, z, E) into ``out`` (eq. 1.16, A.2).

    ``out`` : float64[5], written: (dv_x/dt m/s^2, dv_z/dt m/s^2, v_x m/s, v_z m/s, dE/dt W).  The other
    parameters are those of :func:`wheel_loads` (see the module docstring).  Returns nothing.
    """
    if dynamic_terms_on(params):  # chosen here, not by wheel_loads: see there
        fx, fz, torque = dynamic_wheel_loads(
            t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs
        )
    else:
        fx, fz, torque = rft_wheel_loads(
            t,
            state,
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

    Returns float64[n_seg, 6]: x, z (m, absolute: axle position plus the rotated midpoint), v_x, v_z (m/s),
    f_x, f_z (N).  Forces come from :func:`wheel_loads` on one segment at a time, so there is one force law; with
    a dynamic-RFT term on, from :func:`dynamic_segment_loads` (its contact zone, hence the surface drop, is the
    whole wheel's: one segment alone would be its own zone).
    ``t`` (s), ``state`` float64[5], the ``seg_*`` float64[n_seg], ``solid``, ``params`` float64[N_PARAMS] and
    ``coeffs`` float64[24] are as in the module docstring (no chunks: each segment is its own).
    """
    n = seg_x.shape[0]
    out = np.empty((n, 6))
    omega = params[P_OMEGA]
    c = math.cos(omega * t)
    s = math.sin(omega * t)
    dynamic = dynamic_terms_on(params)
    per = np.zeros((0, 3))
    if dynamic:
        per = dynamic_segment_loads(
            t, state, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs
        )
    for i in range(n):
        rx = c * seg_x[i] + s * seg_z[i]
        rz = -s * seg_x[i] + c * seg_z[i]
        out[i, 0] = state[2] + rx
        out[i, 1] = state[3] + rz
        out[i, 2] = state[0] + omega * rz
        out[i, 3] = state[1] - omega * rx
        if dynamic:
            out[i, 4] = per[i, 0]
            out[i, 5] = per[i, 1]
            continue
        one = slice(i, i + 1)
        edges, bounds = segment_chunks(seg_x[one], seg_z[one], seg_cos2b[one], seg_sin2b[one], seg_len[one])
        fx, fz, _ = wheel_loads(
            t,
            state,
            seg_x[one],
            seg_z[one],
            seg_cos2b[one],
            seg_sin2b[one],
            seg_len[one],
            seg_nx[one],
            seg_nz[one],
            edges,
            bounds,
            solid,
            params,
            coeffs,
        )
        out[i, 4] = fx
        out[i, 5] = fz
    return out


@njit(cache=True, error_model="numpy")
def loads_along(times, states, seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len, seg_nx, seg_nz, solid, params, coeffs):
    """F_x (N), F_z (N) and torque (N m, CCW positive) at each (t, state) of a trajectory: float64[n, 3].

    ``times`` : float64[n], s; ``states`` : float64[n, 5], rows as ``state`` of the module docstring.  The
    ``seg_*`` float64[n_seg], ``solid``, ``params`` float64[N_PARAMS] and ``coeffs`` float64[24] are as there;
    the chunks are built once here.
    """
    out = np.empty((times.shape[0], 3))
    edges, bounds = segment_chunks(seg_x, seg_z, seg_cos2b, seg_sin2b, seg_len)
    for j in range(times.shape[0]):
        out[j, 0], out[j, 1], out[j, 2] = wheel_loads(
            times[j],
            states[j],
            seg_x,
            seg_z,
            seg_cos2b,
            seg_sin2b,
            seg_len,
            seg_nx,
            seg_nz,
            edges,
            bounds,
            solid,
            params,
            coeffs,
        )
    return out
