"""Wheel-terrain interaction at prescribed states: loads, sinkage under load, slip curves (docs/interaction.md).

A state of the wheel is its sinkage h = R_out - z_axle (m; R_out the geometry's outer radius, z_axle the axle
height above the undisturbed surface z = 0), its axle velocity v_x (or its slip s = 1 - v_x / (omega R_out)) and
v_z (m/s), its rotation rate omega (rad/s, >= 0, clockwise: the wheel drives toward +x; 0 is pure translation)
and its rotation phase phi (rad, clockwise from the rest position).  The loads from the sand are ``fx`` (N, +:
thrust toward +x), ``fz`` (N, +: support), ``torque`` (N m: the torque the drive supplies, the thesis' tau, so that
the power dissipated is tau omega) and ``n_contact`` (segments in contact).

- :func:`loads`: the quasi-static loads at arrays of states, one kernel call (:mod:`rftcore.kernels.interaction`).
- :func:`sinkage_equilibrium`: the smallest h at which ``fz`` carries (m - m_spring) g (bracketed root).
- :func:`slip_curve`: for a grid of slips, the equilibrium sinkage, drawbar pull, torque, power, efficiency.
- :func:`dynamic_slip_curve`: the same read from free-wheel simulations (:func:`rftcore.api.simulation.sweep`) under
  a grid of drawbar forces.

A physical failure (no equilibrium: the wheel sinks past ``max_sinkage``) is NaN with a status, never an exception;
bad input raises ValueError naming the argument.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

import numpy as np

from rftcore.api.packing import pack
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import sweep
from rftcore.kernels.forces import segment_chunks
from rftcore.kernels.interaction import L_CONTACT, L_FX, L_FZ, L_TORQUE, N_LOAD, N_STATE, state_loads
from rftcore.model.geometry import WheelGeometry
from rftcore.model.media import GENERIC_SAND, Medium
from rftcore.model.units import EARTH_GRAVITY
from rftcore.model.validation import check_count, check_finite

__all__ = [
    "EquilibriumStatus",
    "dynamic_slip_curve",
    "loads",
    "sinkage_equilibrium",
    "slip_curve",
    "tread_period",
]


class EquilibriumStatus(IntEnum):
    """Outcome of a sinkage solve, stored with every quasi-static point."""

    OK = 0
    SANK = 1  # fz stays below the load up to max_sinkage: the wheel sinks past it (NaN results)
    NON_FINITE = 2  # the loads were not finite on the bracket


STATUS_DESCRIPTIONS = {
    EquilibriumStatus.OK: "ok: fz carries the load at the sinkage given",
    EquilibriumStatus.SANK: "sank: fz stays below the load up to max_sinkage (default the outer radius)",
    EquilibriumStatus.NON_FINITE: "non_finite: the loads were not finite",
}


def tread_period(geometry: WheelGeometry) -> float:
    """The turn (rad) after which the wheel looks the same: 2 pi / symmetry; one rim edge for a round wheel
    (symmetry 0, a polygon of n_segments edges); 2 pi where the symmetry is unknown."""
    if geometry.symmetry is None:
        return 2.0 * math.pi
    if geometry.symmetry == 0:
        return 2.0 * math.pi / geometry.n_segments
    return 2.0 * math.pi / geometry.symmetry


def _finite_array(name, value, low=None, low_open=False, unit=""):
    """``value`` as a float64 array (ValueError naming ``name`` unless every element is finite and in range)."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: must be a finite number or an array of them") from None
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= (arr <= low) if low_open else (arr < low)
    if bad.any():
        first = float(arr.ravel()[np.flatnonzero(bad.ravel())[0]])
        rng = f"{'(' if low_open else '['}{low}, inf)" if low is not None else "(-inf, inf)"
        where = f" (element {int(np.flatnonzero(bad.ravel())[0])})" if arr.ndim else ""
        raise ValueError(f"{name} = {first!r}{(' ' + unit) if unit else ''}{where}: must be a finite number in {rng}")
    return arr


@dataclass(frozen=True)
class _Packed:
    """A geometry and medium packed once for many kernel calls."""

    args: tuple
    outer_radius: float
    width: float
    smoothing: float
    direction_smoothing: float
    coeffs: np.ndarray
    period: float
    n_phase: int
    n_segments: int

    def __call__(self, states, per_segment=False):
        out = np.empty((states.shape[0], N_LOAD))
        seg = np.zeros((states.shape[0] if per_segment else 0, self.n_segments if per_segment else 0, 3))
        state_loads(
            states,
            self.outer_radius,
            *self.args,
            self.width,
            self.smoothing,
            self.direction_smoothing,
            self.coeffs,
            self.n_phase,
            self.period,
            out,
            seg,
        )
        return out, seg


def _packed(geometry, width, medium, gravity, contact_smoothing, direction_smoothing, phase_average) -> _Packed:
    if not isinstance(geometry, WheelGeometry):
        raise TypeError(f"geometry = {geometry!r}: must be a rftcore.WheelGeometry (rftcore.cylinder(...), ...)")
    if not isinstance(medium, Medium):
        raise TypeError(f"medium = {medium!r}: must be a rftcore.Medium")
    check_finite("width", width, 0.0, low_open=True, unit="m")
    check_finite("gravity", gravity, 0.0, low_open=True, unit="m/s^2")
    check_finite("contact_smoothing", contact_smoothing, 0.0, unit="m/s")
    check_finite("direction_smoothing", direction_smoothing, 0.0, unit="m/s")
    check_count("phase_average", phase_average, 1)
    conditions = Conditions(omega=1.0, mass=1.0, width=float(width), gravity=float(gravity), medium=medium)
    a = pack([geometry], [conditions], SolverSettings(contact_smoothing=float(contact_smoothing)))
    keys = ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")
    segs = tuple(a[k] for k in keys)
    edges, bounds = segment_chunks(*segs[:5])
    return _Packed(
        args=segs + (edges, bounds, bool(a["solid"][0])),
        outer_radius=float(geometry.outer_radius),
        width=float(width),
        smoothing=float(contact_smoothing),
        direction_smoothing=float(direction_smoothing),
        coeffs=np.ascontiguousarray(a["coeffs"][0]),
        period=tread_period(geometry),
        n_phase=int(phase_average),
        n_segments=geometry.n_segments,
    )


def _velocity(vx, slip, omega, radius):
    """v_x from exactly one of ``vx`` and ``slip`` (slip needs omega > 0)."""
    if (vx is None) == (slip is None):
        raise ValueError("give exactly one of vx and slip")
    if vx is not None:
        return _finite_array("vx", vx, unit="m/s")
    s = _finite_array("slip", slip)
    if np.any(np.broadcast_to(omega, np.broadcast(s, omega).shape) <= 0.0):
        raise ValueError("slip: needs omega > 0 (slip = 1 - vx / (omega R_out)); give vx for pure translation")
    return (1.0 - s) * omega * radius


def loads(
    geometry: WheelGeometry,
    sinkage,
    vx=None,
    *,
    slip=None,
    vz=0.0,
    omega=0.0,
    phase=0.0,
    width: float,
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    contact_smoothing: float = 0.0,
    direction_smoothing: float = 0.0,
    phase_average: int = 1,
    per_segment: bool = False,
) -> dict:
    """Quasi-static loads at states broadcast from ``sinkage``, ``vx`` (or ``slip``), ``vz``, ``omega``, ``phase``.

    SI throughout (m, m/s, rad/s, rad).  ``phase_average`` N averages over N phases phi + k P / N of one tread
    period P (:func:`tread_period`).  ``contact_smoothing`` (m/s) is the solid-wheel rule's ramp (0: the thesis'
    step rule).  Returns {"fx", "fz", "torque", "n_contact"}: arrays of the broadcast shape (N, N, N m, count; a
    phase mean, so fractional when averaged), and with ``per_segment`` "segment_fx", "segment_fz",
    "segment_torque": shape + (n_segments,).
    """
    packed = _packed(geometry, width, medium, gravity, contact_smoothing, direction_smoothing, phase_average)
    h = _finite_array("sinkage", sinkage, unit="m")
    om = _finite_array("omega", omega, 0.0, unit="rad/s")
    v = _velocity(vx, slip, om, packed.outer_radius)
    w = _finite_array("vz", vz, unit="m/s")
    ph = _finite_array("phase", phase, unit="rad")
    shape = np.broadcast(h, v, w, om, ph).shape
    states = np.empty((int(np.prod(shape)), N_STATE))
    for col, arr in enumerate((h, v, w, om, ph)):
        states[:, col] = np.broadcast_to(arr, shape).ravel()
    out, seg = packed(states, per_segment)
    result = {
        "fx": out[:, L_FX].reshape(shape),
        "fz": out[:, L_FZ].reshape(shape),
        "torque": out[:, L_TORQUE].reshape(shape),
        "n_contact": out[:, L_CONTACT].reshape(shape),
    }
    if per_segment:
        for i, name in enumerate(("segment_fx", "segment_fz", "segment_torque")):
            result[name] = seg[:, :, i].reshape(shape + (packed.n_segments,))
    return result


_GRID = 24  # sinkages scanned for the first sign change of fz - load before the root is polished


def _solve_sinkages(packed, vx, vz, omega, phase, load, max_sinkage):
    """The smallest h in (0, max_sinkage] with fz(h) = load at each (vx, vz, omega, phase): (h, status) arrays."""
    from scipy.optimize import brentq

    n = vx.shape[0]
    grid = max_sinkage * np.linspace(0.0, 1.0, _GRID + 1)[1:]
    states = np.empty((n * _GRID, N_STATE))
    states[:, 0] = np.tile(grid, n)
    for col, arr in ((1, vx), (2, vz), (3, omega), (4, phase)):
        states[:, col] = np.repeat(arr, _GRID)
    fz = packed(states)[0][:, L_FZ].reshape(n, _GRID) - load
    h = np.full(n, np.nan)
    status = np.full(n, int(EquilibriumStatus.SANK), dtype=np.int64)
    one = np.empty((1, N_STATE))
    for j in range(n):
        if not np.all(np.isfinite(fz[j])):
            status[j] = EquilibriumStatus.NON_FINITE
            continue
        above = np.flatnonzero(fz[j] >= 0.0)
        if above.size == 0:
            continue  # SANK
        k = above[0]
        if fz[j, k] == 0.0:
            h[j], status[j] = grid[k], EquilibriumStatus.OK
            continue
        one[0, 1:] = vx[j], vz[j], omega[j], phase[j]

        def f(depth):
            one[0, 0] = depth
            return packed(one)[0][0, L_FZ] - load

        lo = grid[k - 1] if k > 0 else 0.0
        h[j] = brentq(f, lo, grid[k], xtol=1e-12 * max_sinkage, rtol=1e-14, maxiter=200)
        status[j] = EquilibriumStatus.OK
    return h, status


def _load(mass, spring_mass, gravity):
    check_finite("mass", mass, 0.0, low_open=True, unit="kg")
    check_finite("spring_mass", spring_mass, 0.0, unit="kg")
    if spring_mass >= mass:
        raise ValueError(f"spring_mass = {spring_mass!r} kg: must be < mass = {mass!r} kg")
    return (mass - spring_mass) * gravity


def _equilibria(loads, mass, spring_mass, gravity, vx, slip, vz, omega, phase, max_sinkage):
    """The state arguments of a sinkage equilibrium checked and broadcast, and their equilibria under ``loads``
    (:class:`_Packed`, or the 3D law's view of it in api.rft3d).  Returns (sinkage, status, the flat states
    (v_x, v_z, omega, phase), their shape)."""
    load = _load(mass, spring_mass, gravity)
    if max_sinkage is None:
        max_sinkage = loads.outer_radius
    check_finite("max_sinkage", max_sinkage, 0.0, low_open=True, unit="m")
    om = _finite_array("omega", omega, 0.0, unit="rad/s")
    v = _velocity(vx, slip, om, loads.outer_radius)
    w = _finite_array("vz", vz, unit="m/s")
    ph = _finite_array("phase", phase, unit="rad")
    shape = np.broadcast(v, w, om, ph).shape
    flat = [np.broadcast_to(a, shape).ravel().astype(np.float64) for a in (v, w, om, ph)]
    h, status = _solve_sinkages(loads, *flat, load, float(max_sinkage))
    return h, status, flat, shape


def sinkage_equilibrium(
    geometry: WheelGeometry,
    mass: float,
    vx=None,
    *,
    slip=None,
    vz=0.0,
    omega=0.0,
    phase=0.0,
    width: float,
    spring_mass: float = 0.0,
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    contact_smoothing: float = 0.0,
    direction_smoothing: float = 0.0,
    phase_average: int = 1,
    max_sinkage: float | None = None,
) -> dict:
    """The sinkage h at which the (phase-averaged) ``fz`` carries (mass - spring_mass) g, at each state.

    The smallest root in (0, ``max_sinkage``] (default: the outer radius, the axle at the surface): fz - load is
    scanned on 24 sinkages and the first bracket polished with ``scipy.optimize.brentq`` (xtol 1e-12 max_sinkage).
    Returns {"sinkage" (m, NaN without a root), "status" (:class:`EquilibriumStatus` codes), "fx", "fz", "torque",
    "n_contact" (there; NaN without a root)}, arrays of the broadcast shape of the state arguments.
    """
    packed = _packed(geometry, width, medium, gravity, contact_smoothing, direction_smoothing, phase_average)
    h, status, flat, shape = _equilibria(packed, mass, spring_mass, gravity, vx, slip, vz, omega, phase, max_sinkage)
    states = np.column_stack([np.nan_to_num(h, nan=0.0)] + flat)
    out = packed(np.ascontiguousarray(states))[0]
    out[np.isnan(h)] = np.nan
    return {
        "sinkage": h.reshape(shape),
        "status": status.reshape(shape),
        "fx": out[:, L_FX].reshape(shape),
        "fz": out[:, L_FZ].reshape(shape),
        "torque": out[:, L_TORQUE].reshape(shape),
        "n_contact": out[:, L_CONTACT].reshape(shape),
    }


def _efficiency(drawbar_pull, vx, power):
    """Tractive efficiency DP v_x / (tau omega), the share of the drive power delivered as drawbar power; NaN
    where the wheel delivers none (DP v_x <= 0: towed, braked or going backwards; there the ratio runs to large
    negative numbers near zero drive power and means nothing) or draws none (tau omega <= 0)."""
    useful = np.asarray(drawbar_pull) * np.asarray(vx)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((power > 0.0) & (useful > 0.0), useful / power, np.nan)


def _drive(slips, omega, outer_radius, eq):
    """v_x (m/s, (1 - s) omega R_out), power (W, torque omega) and tractive efficiency at the equilibria ``eq`` of a
    quasi-static slip curve (2D or 3D law)."""
    vx = (1.0 - slips) * omega * outer_radius
    power = eq["torque"] * omega
    return vx, power, _efficiency(eq["fx"], vx, power)


def slip_curve(
    geometry: WheelGeometry,
    slips,
    mass: float,
    *,
    omega: float = 1.0,
    width: float,
    vz: float = 0.0,
    spring_mass: float = 0.0,
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    contact_smoothing: float = 0.0,
    direction_smoothing: float = 0.0,
    phase_average: int = 1,
    max_sinkage: float | None = None,
) -> dict:
    """Quasi-static slip curve: at each slip the equilibrium sinkage and the loads there.

    Returns arrays over ``slips``: "slip", "vx" (m/s), "sinkage" (m), "axle_height" (m, R_out - sinkage),
    "drawbar_pull" (N, fx at the equilibrium), "torque" (N m), "power" (W, torque omega), "efficiency"
    (DP v_x / (tau omega); NaN where the power is not positive), "n_contact", "status" (:class:`EquilibriumStatus`).
    RFT is rate-independent, so only v_x / (omega R_out) = 1 - s matters for the forces; ``omega`` sets the
    power's scale.
    """
    check_finite("omega", omega, 0.0, low_open=True, unit="rad/s")
    s = _finite_array("slips", slips)
    eq = sinkage_equilibrium(
        geometry,
        mass,
        slip=s,
        vz=vz,
        omega=omega,
        width=width,
        spring_mass=spring_mass,
        medium=medium,
        gravity=gravity,
        contact_smoothing=contact_smoothing,
        direction_smoothing=direction_smoothing,
        phase_average=phase_average,
        max_sinkage=max_sinkage,
    )
    vx, power, efficiency = _drive(s, omega, geometry.outer_radius, eq)
    return {
        "slip": s,
        "vx": vx,
        "sinkage": eq["sinkage"],
        "axle_height": geometry.outer_radius - eq["sinkage"],
        "drawbar_pull": eq["fx"],
        "torque": eq["torque"],
        "power": power,
        "efficiency": efficiency,
        "n_contact": eq["n_contact"],
        "status": eq["status"],
    }


def dynamic_slip_curve(
    geometry: WheelGeometry,
    drawbars,
    mass: float,
    *,
    omega: float = 1.0,
    width: float,
    spring_mass: float = 0.0,
    medium: Medium = GENERIC_SAND,
    gravity: float = EARTH_GRAVITY,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    initial_axle_height: float | None = None,
    threads: int = 1,
    progress: bool = False,
) -> dict:
    """The slip curve of the free-driving wheel: one simulation per drawbar force, read at its steady state.

    Each point is :func:`rftcore.api.simulation.sweep` with ``drawbar`` (N, opposing +x); in the steady state
    the drawbar pull is the drawbar, v_z averages to 0 and fz to the load.  ``initial_axle_height`` None starts
    the wheel resting on the surface (axle at R_out); ``progress`` counts the runs on stderr.  Returns arrays over
    ``drawbars``: "drawbar_pull" (N), "slip", "vx" (m/s, mean), "sinkage" (m, R_out - mean axle height),
    "sinkage_lowest" (m, mean depth of the lowest body point), "torque" (N m, mean power / omega), "power" (W),
    "efficiency", "status" (:class:`rftcore.Status` codes; NaN results where not ok).
    """
    db = _finite_array("drawbars", drawbars, unit="N")
    z0 = geometry.outer_radius if initial_axle_height is None else initial_axle_height
    conds = [
        Conditions(
            omega=omega,
            mass=mass,
            width=width,
            gravity=gravity,
            drawbar=float(d),
            spring_mass=spring_mass,
            medium=medium,
            initial_axle_height=z0,
        )
        for d in db.ravel()
    ]
    r = sweep(geometry, conds, solver, threads=threads, progress=progress)
    torque = r["power_avg"] / omega
    return {
        "drawbar_pull": db.ravel(),
        "slip": r["slip"],
        "vx": r["v_avg"],
        "sinkage": geometry.outer_radius - r["axle_height_avg"],
        "sinkage_lowest": r["sinkage_avg"],
        "torque": torque,
        "power": r["power_avg"],
        "efficiency": _efficiency(db.ravel(), r["v_avg"], r["power_avg"]),
        "status": r["status"],
    }
