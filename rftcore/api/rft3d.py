"""Loads, sinkage equilibria and slip curves under the 3D resistive force law on a wheel mesh (docs/rft3d.md).

The states are those of :mod:`rftcore.api.interaction` (sinkage h, v_x or slip s = 1 - v_x / (omega R_out), v_z,
omega, phase) plus the side-slip angle a (rad): the axle moves at (v_x, v_x tan a, v_z) in the wheel's frame, the
wheel heading along x.  The loads are the force (``fx`` thrust, ``fy`` lateral, ``fz`` support; N), the moment
about the axle (``mx``, ``my``, ``mz``; N m), ``torque`` (N m, -my: the drive torque of the 2D API, so that the
power dissipated is torque omega) and ``n_contact`` (facets in contact), from one call of
:func:`rftcore.kernels.rft3d.mesh_loads`.  The sinkage solve is that of :mod:`rftcore.api.interaction`.
:func:`simulate` and :func:`sweep` drive the wheel through time under the 3D law (planar motion).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from rftcore.api.interaction import _drive, _efficiency, _equilibria, _finite_array, _velocity
from rftcore.api.packing import cost_of_transport, runaway_speed, steady_floors
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import FIELD_ATTRS as FIELD_ATTRS_2D
from rftcore.api.simulation import ProgressCounter, point_dataset, run_blocks
from rftcore.kernels.interaction import L_CONTACT, L_FX, L_FZ, L_TORQUE, N_LOAD, N_STATE
from rftcore.kernels.rft3d import (
    D_DRAWBAR,
    D_GRAVITY,
    D_MASS,
    D_MU_SURF,
    D_OMEGA,
    D_RAMP,
    D_SPRING_MASS,
    D_TAN_SLIP,
    D_V_LIMIT,
    D_XI_N,
    L3_CONTACT,
    L3_FX,
    L3_FY,
    L3_FZ,
    L3_MX,
    L3_MY,
    L3_MZ,
    L3_TORQUE,
    N_DPARAMS,
    N_LOAD3,
    N_STATE3,
    N_TRAJ3,
    T_E,
    T_FY,
    T_MX,
    T_MZ,
    T_T,
    T_X,
    T_Z,
    integrate_planar,
    mesh_loads,
)
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import WheelMesh
from rftcore.model.status import Status
from rftcore.model.units import EARTH_GRAVITY
from rftcore.model.validation import check_count, check_finite

__all__ = [
    "FIELD_ATTRS",
    "dynamic_slip_curve",
    "loads",
    "pack_mesh",
    "simulate",
    "sinkage_equilibrium",
    "slip_curve",
    "sweep",
]

LOAD_KEYS = ("fx", "fy", "fz", "mx", "my", "mz", "torque", "n_contact")
_COLUMNS = (L3_FX, L3_FY, L3_FZ, L3_MX, L3_MY, L3_MZ, L3_TORQUE, L3_CONTACT)


@dataclass(frozen=True)
class Packed3D:
    """A mesh and medium packed once for many kernel calls; called with float64[n, N_STATE3] states."""

    arrays: tuple
    outer_radius: float
    coeffs: np.ndarray
    xi_n: float
    mu_surf: float
    period: float
    n_phase: int
    ramp: float = 0.0

    def __call__(self, states):
        out = np.empty((states.shape[0], N_LOAD3))
        mesh_loads(
            np.ascontiguousarray(states, dtype=np.float64),
            self.outer_radius,
            *self.arrays,
            self.coeffs,
            self.xi_n,
            self.mu_surf,
            self.ramp,
            self.n_phase,
            self.period,
            out,
        )
        return out


def pack_mesh(
    mesh: WheelMesh, medium: Medium3D, gravity: float, phase_average: int = 1, lead_ramp: float = 0.0
) -> Packed3D:
    """Validated inputs packed for :func:`rftcore.kernels.rft3d.mesh_loads` (``lead_ramp``: its ``ramp``)."""
    if not isinstance(mesh, WheelMesh):
        raise TypeError(f"mesh = {mesh!r}: must be a rftcore.model.mesh.WheelMesh (extruded(...), from_stl(...))")
    if not isinstance(medium, Medium3D):
        raise TypeError(f"medium = {medium!r}: must be a rftcore.model.media3d.Medium3D")
    check_finite("gravity", gravity, 0.0, low_open=True, unit="m/s^2")
    check_count("phase_average", phase_average, 1)
    check_finite("lead_ramp", lead_ramp, 0.0, 1.0)
    return Packed3D(
        mesh.kernel_arrays(),
        float(mesh.outer_radius),
        medium.kernel_coefficients(),
        medium.xi_n(gravity),
        float(medium.mu_surf),
        mesh.tread_period(),
        int(phase_average),
        float(lead_ramp),
    )


def slip_tangent(slip_angle):
    """tan of the side-slip angle(s) (rad), each checked to lie in (-pi/2, pi/2)."""
    a = np.asarray(slip_angle, dtype=np.float64)
    if not np.all(np.isfinite(a) & (np.abs(a) < 0.5 * math.pi)):
        raise ValueError(
            f"slip_angle = {slip_angle!r} rad: must be a finite number in (-pi/2, pi/2) (-90 to 90 deg, exclusive)"
        )
    return np.tan(a)


def _one_slip_tangent(slip_angle) -> float:
    if np.ndim(slip_angle) != 0:
        raise ValueError(f"slip_angle = {slip_angle!r}: one angle (rad); sweep takes one per condition")
    return float(slip_tangent(slip_angle))


def _check_run(mesh: WheelMesh, conditions, solver: SolverSettings, where: str = "conditions") -> None:
    """What :func:`simulate` refuses before any step: conditions the 3D law does not read, a run too short to
    average one tread period."""
    if not isinstance(conditions, Conditions):
        raise TypeError(f"{where} = {conditions!r}: must be a rftcore.Conditions")
    conditions.validate()
    for name in ("drft_lambda", "drft_surface_drop"):
        if getattr(conditions, name) != 0.0:
            raise ValueError(
                f"{where}.{name} = {getattr(conditions, name)!r}: the 3D law is quasi-static; the dynamic RFT "
                "terms apply under the 2D law only"
            )
    if mesh.symmetry != 0:
        duration, period = solver.resolved_duration(conditions.omega), mesh.tread_period() / conditions.omega
        if duration < 2.0 * period:
            raise ValueError(
                f"duration = {duration:g} s (solver duration / exact_turns at omega {conditions.omega:g} rad/s): "
                f"must be >= 2 tread periods = {2.0 * period:g} s, so that the averaging window (the second half "
                "of the run) holds one"
            )


def _result(out, shape):
    return {k: out[:, c].reshape(shape) for k, c in zip(LOAD_KEYS, _COLUMNS)}


def loads(
    mesh: WheelMesh,
    sinkage,
    vx=None,
    *,
    slip=None,
    slip_angle=0.0,
    vz=0.0,
    omega=0.0,
    phase=0.0,
    medium: Medium3D | None = None,
    gravity: float = EARTH_GRAVITY,
    phase_average: int = 1,
    lead_ramp: float = 0.0,
) -> dict:
    """Quasi-static loads at states broadcast from ``sinkage``, ``vx`` (or ``slip``), ``slip_angle``, ``vz``,
    ``omega``, ``phase`` (SI, rad); ``medium`` None is :meth:`Medium3D.matched` (the thesis' sand).  Returns
    {"fx", "fy", "fz", "mx", "my", "mz", "torque", "n_contact"}: arrays of the broadcast shape (phase means
    over ``phase_average`` phases of one tread period).  ``lead_ramp`` 0 is the rule n . v >= 0; > 0 its ramp
    (:func:`rftcore.kernels.rft3d._phase_loads`)."""
    packed = pack_mesh(mesh, Medium3D.matched() if medium is None else medium, gravity, phase_average, lead_ramp)
    h = _finite_array("sinkage", sinkage, unit="m")
    om = _finite_array("omega", omega, 0.0, unit="rad/s")
    v = _velocity(vx, slip, om, packed.outer_radius)
    tan_a = slip_tangent(slip_angle)
    w = _finite_array("vz", vz, unit="m/s")
    ph = _finite_array("phase", phase, unit="rad")
    shape = np.broadcast(h, v, tan_a, w, om, ph).shape
    b = [np.broadcast_to(a, shape).ravel() for a in (h, v, tan_a, w, om, ph)]
    states = np.column_stack([b[0], b[1], b[1] * b[2], b[3], b[4], b[5]])
    return _result(packed(states), shape)


@dataclass(frozen=True)
class _Planar:
    """The 3D loads seen through the 2D API's state and load layouts (for its sinkage solve) at one side-slip
    tangent: states (h, v_x, v_z, omega, phase) -> rows (F_x, F_z, torque, n_contact)."""

    packed: Packed3D
    tan_a: float

    @property
    def outer_radius(self):
        return self.packed.outer_radius

    def full(self, states):
        s3 = np.empty((states.shape[0], N_STATE3))
        s3[:, 0] = states[:, 0]
        s3[:, 1] = states[:, 1]
        s3[:, 2] = states[:, 1] * self.tan_a
        s3[:, 3:] = states[:, 2:N_STATE]
        return self.packed(s3)

    def __call__(self, states):
        out3 = self.full(states)
        out = np.empty((states.shape[0], N_LOAD))
        out[:, L_FX] = out3[:, L3_FX]
        out[:, L_FZ] = out3[:, L3_FZ]
        out[:, L_TORQUE] = out3[:, L3_TORQUE]
        out[:, L_CONTACT] = out3[:, L3_CONTACT]
        return out, None


def sinkage_equilibrium(
    mesh: WheelMesh,
    mass: float,
    vx=None,
    *,
    slip=None,
    slip_angle: float = 0.0,
    vz=0.0,
    omega=0.0,
    phase=0.0,
    spring_mass: float = 0.0,
    medium: Medium3D | None = None,
    gravity: float = EARTH_GRAVITY,
    phase_average: int = 1,
    max_sinkage: float | None = None,
) -> dict:
    """The smallest sinkage at which ``fz`` carries (mass - spring_mass) g, at each state (the solve of
    :func:`rftcore.api.interaction.sinkage_equilibrium`).  Returns "sinkage" (m, NaN without a root), "status"
    (:class:`rftcore.api.interaction.EquilibriumStatus`) and the loads there (NaN without a root)."""
    packed = pack_mesh(mesh, Medium3D.matched() if medium is None else medium, gravity, phase_average)
    tan_a = _one_slip_tangent(slip_angle)
    planar = _Planar(packed, tan_a)
    h, status, flat, shape = _equilibria(planar, mass, spring_mass, gravity, vx, slip, vz, omega, phase, max_sinkage)
    out = planar.full(np.column_stack([np.nan_to_num(h, nan=0.0)] + flat))
    out[np.isnan(h)] = np.nan
    return {"sinkage": h.reshape(shape), "status": status.reshape(shape), **_result(out, shape)}


def slip_curve(
    mesh: WheelMesh,
    slips,
    mass: float,
    *,
    omega: float = 1.0,
    slip_angle: float = 0.0,
    vz: float = 0.0,
    spring_mass: float = 0.0,
    medium: Medium3D | None = None,
    gravity: float = EARTH_GRAVITY,
    phase_average: int = 1,
    max_sinkage: float | None = None,
) -> dict:
    """Quasi-static slip curve at one side-slip angle: at each slip the equilibrium sinkage and the loads there.

    Returns arrays over ``slips``: "slip", "vx" (m/s), "sinkage" (m), "drawbar_pull" (N, fx), "lateral_force"
    (N, fy), "torque" (N m), "power" (W), "efficiency", "mx", "mz" (N m), "n_contact", "status"."""
    check_finite("omega", omega, 0.0, low_open=True, unit="rad/s")
    s = _finite_array("slips", slips)
    eq = sinkage_equilibrium(
        mesh,
        mass,
        slip=s,
        slip_angle=slip_angle,
        vz=vz,
        omega=omega,
        spring_mass=spring_mass,
        medium=medium,
        gravity=gravity,
        phase_average=phase_average,
        max_sinkage=max_sinkage,
    )
    vx, power, efficiency = _drive(s, omega, mesh.outer_radius, eq)
    return {
        "slip": s,
        "vx": vx,
        "sinkage": eq["sinkage"],
        "drawbar_pull": eq["fx"],
        "lateral_force": eq["fy"],
        "torque": eq["torque"],
        "power": power,
        "efficiency": efficiency,
        "mx": eq["mx"],
        "mz": eq["mz"],
        "n_contact": eq["n_contact"],
        "status": eq["status"],
    }


#: The leading rule's ramp in the dynamics (on n . v_hat): the step rule n . v >= 0 switches a plate's normal
#: force from one face to the other as its motion turns through its plane, which the integrator resolves by
#: chattering steps (a four-spoke of Table 2.3: 38x the 2D law's steps); this ramp (about 1.1 deg of direction)
#: makes the switch continuous (docs/rft3d.md).
DYNAMICS_LEAD_RAMP = 0.02

#: Output rows kept by :func:`simulate` (a ring buffer: the latest ones; the averaging window must fit).
TRAJECTORY_CAPACITY = 400_000


def simulate(
    mesh: WheelMesh,
    conditions: Conditions,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    *,
    medium: Medium3D | None = None,
    slip_angle: float = 0.0,
    lead_ramp: float = DYNAMICS_LEAD_RAMP,
) -> dict:
    """One wheel driven at ``conditions`` under the 3D law, planar (x, z) motion, to its steady state.

    The state (v_x, v_z, x, z, E) is integrated with ode45's method and step control (``solver.rtol``,
    ``atol``, ``max_step``, ``max_steps``; ``solver.resolved_duration(omega)``: exact mode, 8 turns by default);
    the lateral velocity is held at v_x tan(``slip_angle``) and F_y, M_x, M_z are reported, not integrated.
    ``conditions.width`` and ``conditions.medium`` (the 2D law's) are not read: the mesh has its width, and
    ``medium`` (None: :meth:`Medium3D.matched`) is the sand; ``lead_ramp`` (default :data:`DYNAMICS_LEAD_RAMP`)
    the leading rule's ramp (0: the step).

    Averages are taken over the window [t_end - w, t_end], w the largest whole number of tread periods in the
    second half of the run (the second half itself for a round wheel): v_avg and power_avg from the change of
    x and E across it, the axle height and F_y, M_x, M_z by the trapezoid rule.  The status is that of the
    integration; ``RUNAWAY`` where the axle's speed passed :func:`rftcore.api.packing.runaway_speed`, or the
    check fails with the wheel going backwards ever faster; ``NO_STEADY_STATE`` where v or P of the window's two
    halves differ by more than ``solver.steady_rtol`` (|value| + the floors of
    :func:`rftcore.api.packing.steady_floors`) or the axle's mean vertical speed over the window exceeds that
    share of the forward one (still sinking, or not in the sand).  Only an ok run has averages (else NaN).
    Refused before any step: the dynamic RFT terms of ``conditions``, and a duration under two tread periods.
    Returns a dict of floats: "status" (:class:`Status`),
    "v_avg", "power_avg", "slip", "cost_of_transport" (P / (load v)), "axle_height_avg", "sinkage_avg"
    (R_out - axle height), "fy_avg", "mx_avg", "mz_avg", "t_first", "t_last", "n_steps".
    """
    solver.validate()
    _check_run(mesh, conditions, solver)
    tan_a = _one_slip_tangent(slip_angle)
    medium = Medium3D.matched() if medium is None else medium
    packed = pack_mesh(mesh, medium, conditions.gravity, lead_ramp=lead_ramp)
    return _run_packed(mesh, packed, conditions, solver, tan_a)


def window_status(t, x, z, energy, t0, t_end, v_floor, p_floor, steady_rtol) -> Status:
    """Whether the motion sampled at times ``t`` (axle x and z, m; work done E, J) has settled over [t0, t_end],
    by the 2D law's test of successive windows: ``OK`` where the mean v and P of the window's two halves agree within
    ``steady_rtol`` (|value| + ``v_floor`` m/s, ``p_floor`` W) and the axle neither sinks nor rises by more than
    that share of the distance travelled (a wheel still digging in, or falling through the air, has not settled);
    else ``RUNAWAY`` where it goes backwards ever faster, ``NO_STEADY_STATE`` otherwise."""
    mid = 0.5 * (t0 + t_end)

    def rate(y, lo, hi):  # mean rate of change of y over [lo, hi]
        return (float(np.interp(hi, t, y)) - float(np.interp(lo, t, y))) / (hi - lo)

    v, p = rate(x, t0, t_end), rate(energy, t0, t_end)
    v_drift = rate(x, mid, t_end) - rate(x, t0, mid)
    settled = (
        abs(v_drift) <= steady_rtol * (abs(v) + v_floor)
        and abs(rate(energy, mid, t_end) - rate(energy, t0, mid)) <= steady_rtol * (abs(p) + p_floor)
        and abs(rate(z, t0, t_end)) <= steady_rtol * (abs(v) + v_floor)
    )
    if settled:
        return Status.OK
    return Status.RUNAWAY if v < 0.0 and v_drift < 0.0 else Status.NO_STEADY_STATE


def _run_packed(mesh: WheelMesh, packed: Packed3D, conditions: Conditions, solver: SolverSettings, tan_a: float):
    """:func:`simulate` on checked inputs and the mesh packed at the conditions' gravity."""
    omega = conditions.omega
    t_end = solver.resolved_duration(omega)
    params = np.zeros(N_DPARAMS)
    params[D_OMEGA] = omega
    params[D_MASS] = conditions.mass
    params[D_GRAVITY] = conditions.gravity
    params[D_DRAWBAR] = conditions.drawbar
    params[D_SPRING_MASS] = conditions.spring_mass
    params[D_TAN_SLIP] = tan_a
    params[D_XI_N] = packed.xi_n
    params[D_MU_SURF] = packed.mu_surf
    params[D_RAMP] = packed.ramp
    params[D_V_LIMIT] = runaway_speed(mesh, conditions, solver)  # checked at every step, as the 2D integrator does
    sink = solver.sink_limit if solver.sink_limit is not None else 10.0 * mesh.outer_radius
    traj = np.empty((TRAJECTORY_CAPACITY, N_TRAJ3))
    y0 = np.array([0.0, 0.0, 0.0, float(conditions.initial_axle_height), 0.0])
    code, n_out, n_steps, _ = integrate_planar(
        y0,
        t_end,
        solver.rtol,
        solver.atol,
        solver.resolved_max_step(omega),
        solver.max_steps,
        -sink,
        *packed.arrays,
        packed.coeffs,
        params,
        traj,
    )
    if n_out > TRAJECTORY_CAPACITY:
        traj = np.roll(traj, -(n_out % TRAJECTORY_CAPACITY), axis=0)
    else:
        traj = traj[:n_out]
    averages = ("v_avg", "power_avg", "slip", "cost_of_transport", "axle_height_avg", "sinkage_avg")
    nan = dict.fromkeys((*averages, "fy_avg", "mx_avg", "mz_avg"), math.nan)
    result = {"status": Status(code), **nan, "t_first": math.nan, "t_last": math.nan, "n_steps": int(n_steps)}
    if code != Status.OK:
        return result
    period = mesh.tread_period() / omega
    half = 0.5 * t_end
    window = half if mesh.symmetry == 0 else max(period, math.floor(half / period) * period)
    t0 = t_end - window
    t = traj[:, T_T]
    if t[0] > t0:  # more steps than the ring buffer holds in the window: a budget, as max_steps
        result["status"] = Status.STEP_BUDGET
        return result

    def at(col, when):
        return float(np.interp(when, t, traj[:, col]))

    def mean(col, lo, hi):
        keep = (t > lo) & (t < hi)
        ts = np.concatenate([[lo], t[keep], [hi]])
        ys = np.concatenate([[at(col, lo)], traj[keep, col], [at(col, hi)]])
        return float(np.trapezoid(ys, ts) / (hi - lo))

    v_floor, p_floor = steady_floors(mesh.outer_radius, conditions)
    status = window_status(t, traj[:, T_X], traj[:, T_Z], traj[:, T_E], t0, t_end, v_floor, p_floor, solver.steady_rtol)
    if status != Status.OK:
        result.update(status=status, t_first=t0, t_last=t_end)
        return result  # the averages of a motion that has not settled are not stored (NaN), as under the 2D law
    v_avg = (at(T_X, t_end) - at(T_X, t0)) / window
    power_avg = (at(T_E, t_end) - at(T_E, t0)) / window
    axle_height_avg = mean(T_Z, t0, t_end)
    result.update(
        status=Status.OK,
        v_avg=v_avg,
        power_avg=power_avg,
        slip=1.0 - v_avg / (omega * mesh.outer_radius),
        cost_of_transport=float(cost_of_transport(power_avg, v_avg, [conditions])[0]),
        axle_height_avg=axle_height_avg,
        sinkage_avg=mesh.outer_radius - axle_height_avg,
        fy_avg=mean(T_FY, t0, t_end),
        mx_avg=mean(T_MX, t0, t_end),
        mz_avg=mean(T_MZ, t0, t_end),
        t_first=t0,
        t_last=t_end,
    )
    return result


#: The fields of :func:`simulate` and :func:`sweep` (``as_dataset``): name -> (units, long_name), the 2D law's
#: where the two share a name.
FIELD_ATTRS = {
    **{k: FIELD_ATTRS_2D[k] for k in ("status", "v_avg", "power_avg", "slip", "cost_of_transport", "axle_height_avg")},
    "sinkage_avg": (
        "m",
        "mean sinkage of the axle, R_out - axle height (the 3D law's; the 2D law's is the lowest point)",
    ),
    "fy_avg": ("N", "mean lateral force on the wheel (+y along the axle; reported, not integrated)"),
    "mx_avg": ("N m", "mean moment about the heading x (reported, not integrated)"),
    "mz_avg": ("N m", "mean moment about the vertical z (reported, not integrated)"),
    **{k: FIELD_ATTRS_2D[k] for k in ("t_first", "t_last", "n_steps")},
}


def sweep(
    mesh: WheelMesh,
    conditions,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    *,
    medium: Medium3D | None = None,
    slip_angle=0.0,
    lead_ramp: float = DYNAMICS_LEAD_RAMP,
    threads: int = 1,
    progress: bool = False,
    as_dataset: bool = False,
):
    """:func:`simulate` at each of a list of conditions, on ``threads`` threads (a point's numbers do not depend on
    them); ``slip_angle`` (rad) one angle for every point or one per condition.  Every input is checked before any
    point runs.  Returns a dict of arrays (the keys of :func:`simulate`, the status as integer codes), or with
    ``as_dataset`` a Dataset over ``point`` with units and long names (:data:`FIELD_ATTRS`); ``progress`` prints a
    counter to stderr."""
    conds = list(conditions)
    solver.validate()
    for i, c in enumerate(conds):
        _check_run(mesh, c, solver, f"conditions[{i}]")
    angles = np.asarray(slip_angle, dtype=np.float64).ravel()
    if angles.size not in (1, len(conds)):
        raise ValueError(
            f"slip_angle: {angles.size} angles for {len(conds)} conditions: give one, or one per condition"
        )
    slip_tangent(angles)
    check_count("threads", threads, 1)
    medium = Medium3D.matched() if medium is None else medium
    packed = {g: pack_mesh(mesh, medium, g, lead_ramp=lead_ramp) for g in sorted({c.gravity for c in conds})}
    tangents = np.broadcast_to(np.tan(angles), (len(conds),))
    rows = [None] * len(conds)
    counter = ProgressCounter(len(conds), progress)

    def work(start, stop):
        for i in range(start, stop):
            rows[i] = _run_packed(mesh, packed[conds[i].gravity], conds[i], solver, float(tangents[i]))
        counter.add(stop - start)

    run_blocks(len(conds), threads, work, block=1)
    result = {k: np.array([int(r[k]) if k in ("status", "n_steps") else r[k] for r in rows]) for k in FIELD_ATTRS}
    if not rows:
        result = {k: np.array([], dtype=np.int64 if k in ("status", "n_steps") else np.float64) for k in FIELD_ATTRS}
    return point_dataset(result, solver, FIELD_ATTRS) if as_dataset else result


def dynamic_slip_curve(
    mesh: WheelMesh,
    drawbars,
    mass: float,
    *,
    omega: float = 1.0,
    slip_angle: float = 0.0,
    spring_mass: float = 0.0,
    medium: Medium3D | None = None,
    gravity: float = EARTH_GRAVITY,
    solver: SolverSettings = SolverSettings(averaging="exact"),
    initial_axle_height: float | None = None,
    lead_ramp: float = DYNAMICS_LEAD_RAMP,
    threads: int = 1,
    progress: bool = False,
) -> dict:
    """The slip curve of the free-driving wheel under the 3D law, side slip held at ``slip_angle``: one
    :func:`simulate` per drawbar force (N, opposing +x), read at its steady state, as
    :func:`rftcore.api.interaction.dynamic_slip_curve` under the 2D law.  ``initial_axle_height`` None starts the
    wheel resting on the surface (axle at R_out); ``progress`` counts the runs on stderr.  Returns arrays over
    ``drawbars``: "drawbar_pull" (N), "slip", "vx" (m/s, mean), "sinkage" (m, R_out - mean axle height),
    "lateral_force" (N, mean F_y), "torque" (N m, mean power / omega), "power" (W), "efficiency", "mx", "mz" (N m,
    means), "status" (:class:`rftcore.Status` codes; NaN where the run is not ok, as :func:`simulate`)."""
    db = _finite_array("drawbars", drawbars, unit="N").ravel()
    z0 = mesh.outer_radius if initial_axle_height is None else initial_axle_height
    conds = [
        Conditions(
            omega=omega,
            mass=mass,
            width=mesh.width,  # not read by the 3D law: the mesh has its width
            gravity=gravity,
            drawbar=float(d),
            spring_mass=spring_mass,
            initial_axle_height=z0,
        )
        for d in db
    ]
    law = dict(medium=medium, slip_angle=slip_angle, lead_ramp=lead_ramp)
    r = sweep(mesh, conds, solver, **law, threads=threads, progress=progress)
    return {
        "drawbar_pull": db,
        "slip": r["slip"],
        "vx": r["v_avg"],
        "sinkage": r["sinkage_avg"],
        "lateral_force": r["fy_avg"],
        "torque": r["power_avg"] / omega,
        "power": r["power_avg"],
        "efficiency": _efficiency(db, r["v_avg"], r["power_avg"]),
        "mx": r["mx_avg"],
        "mz": r["mz_avg"],
        "status": r["status"],
    }
