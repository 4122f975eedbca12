"""Global scaling law of RFT wheels (thesis section 2.3, eqs. 2.2-2.17).

Dimensional analysis (section 2.3.1) writes v and P as functions of the
shape f and three groups (eqs. 2.4-2.6); with zeta = rho g zeta_hat (eq. 2.9)
the last group loses g (eqs. 2.10-2.11).  With the wheel shape and the sand
(zeta_hat, rho) fixed, scaling gravity by A, lengths by B and mass by C
(eq. 2.12) keeps every group when omega, drawbar and width scale as in
eq. 2.13; then v scales by sqrt(A B) and P by C A sqrt(A B) (eqs. 2.14-2.15),
times by sqrt(B / A), positions by B and velocities by sqrt(A B)
(eqs. 2.16-2.17).  See docs/scaling.md for the equations as implemented.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from rftcore.api.settings import Conditions, Result, SolverSettings
from rftcore.api.simulation import simulate
from rftcore.model.geometry import LENGTH_PARAMETERS, WheelGeometry
from rftcore.model.status import Status
from rftcore.model.units import N_PER_CM3

#: Statuses whose averages are numbers to compare (the law must hold for a thesis window too).
_COMPARABLE = (Status.OK, Status.TRANSIENT)


@dataclass(frozen=True)
class ScaleFactors:
    gravity: float  # A
    length: float  # B
    mass: float  # C

    def __post_init__(self):
        for name in ("gravity", "length", "mass"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"scale factor {name} = {value!r}: must be finite and > 0")

    @classmethod
    def between(cls, gravity: float, similar_gravity: float, length: float, mass: float) -> "ScaleFactors":
        """Factors taking gravity ``gravity`` to ``similar_gravity`` exactly (A = g_bar / g)."""
        return cls(similar_gravity / gravity, length, mass)

    @property
    def omega(self) -> float:  # eq. 2.13
        return math.sqrt(self.gravity / self.length)

    @property
    def drawbar(self) -> float:  # eq. 2.13; every force scales like the weight C A
        return self.mass * self.gravity

    force = drawbar

    @property
    def width(self) -> float:  # eq. 2.13
        return self.mass / self.length**2

    @property
    def velocity(self) -> float:  # eqs. 2.14, 2.17
        return math.sqrt(self.gravity * self.length)

    @property
    def power(self) -> float:  # eq. 2.15
        return self.mass * self.gravity * math.sqrt(self.gravity * self.length)

    @property
    def time(self) -> float:  # eqs. 2.16-2.17: t_bar = sqrt(B / A) t
        return math.sqrt(self.length / self.gravity)

    @property
    def energy(self) -> float:  # power x time; also the torque's factor (force x length)
        return self.mass * self.gravity * self.length

    torque = energy

    def inverse(self) -> "ScaleFactors":
        """The factors that take the similar wheel back to the original (1/A, 1/B, 1/C)."""
        return ScaleFactors(1.0 / self.gravity, 1.0 / self.length, 1.0 / self.mass)

    def for_units(self, units: str) -> float:
        """The factor of a quantity with these (CF-style) units: 's', 'm', 'm s-1', 'm s-2', 'N', 'N m', 'J', 'W'."""
        table = {
            "s": self.time,
            "m": self.length,
            "m s-1": self.velocity,
            "m s-2": self.gravity,
            "N": self.force,
            "N m": self.torque,
            "J": self.energy,
            "W": self.power,
            "kg": self.mass,
            "1": 1.0,
            "rad": 1.0,
            "rad s-1": self.omega,
        }
        if units not in table:
            raise ValueError(f"units {units!r}: no scaling rule (known: {sorted(table)})")
        return table[units]


def _factors(factors) -> ScaleFactors:
    return factors if isinstance(factors, ScaleFactors) else ScaleFactors(*map(float, factors))


# --------------------------------------------------------------------------- dimensionless groups


def shape_parameters(geometry: WheelGeometry) -> dict:
    """The shape f of eqs. 2.2-2.3: the design's parameters, lengths divided by the characteristic length L."""
    L = geometry.characteristic_length
    return {k: (v / L if k in LENGTH_PARAMETERS else v) for k, v in geometry.parameters.items()}


def dimensionless_groups(geometry: WheelGeometry, conditions: Conditions) -> dict:
    """The groups of eqs. 2.4-2.6, with L, m and 1/omega as units.

    ``g_tilde`` = g / (L omega^2) (eq. 2.4); ``drawbar_tilde`` = m g / F_draw
    (eq. 2.5 as printed; +-inf at zero drawbar, so ``drawbar_ratio`` = F_draw / (m g)
    is given too); ``zeta_d_tilde`` = zeta D L^2 / (m g) (eq. 2.6), where zeta is
    the stress per unit depth of the reference fit in N/m^3 (zeta of eq. 2.9 times
    Table 1.1's N/cm^3: alpha_z(0, pi/2) = zeta exactly).  ``spring_ratio`` and
    ``initial_height_ratio`` are not in the thesis (Chapter 2 has no spring, the
    axle starts on the surface) but are groups of this model too.
    """
    L, w = geometry.characteristic_length, conditions.omega
    m, g, F, D = conditions.mass, conditions.gravity, conditions.drawbar, conditions.width
    zeta = conditions.medium.zeta(g) * N_PER_CM3
    weight = m * g
    return {
        "g_tilde": g / (L * w**2),
        "drawbar_tilde": weight / F if F != 0 else math.copysign(math.inf, F),
        "drawbar_ratio": F / weight,
        "zeta_d_tilde": zeta * D * L**2 / weight,
        "spring_ratio": conditions.spring_mass / m,
        "initial_height_ratio": conditions.initial_axle_height / L,
    }


def plasticity_groups(geometry: WheelGeometry, conditions: Conditions) -> dict:
    """The arguments of eqs. 2.10-2.11: eq. 2.6 with zeta = rho g zeta_hat (eq. 2.9), so g cancels.

    ``rho_zeta_hat_d_tilde`` = rho zeta_hat D L^2 / m, with rho zeta_hat in kg/m^3
    (zeta_hat times Table 1.1's N/cm^3 per m/s^2).  Equal to ``zeta_d_tilde``
    of :func:`dimensionless_groups` by construction.
    """
    L, m = geometry.characteristic_length, conditions.mass
    medium = conditions.medium
    groups = dimensionless_groups(geometry, conditions)
    rho_zeta_hat = medium.density * medium.zeta_hat * N_PER_CM3
    return {
        "g_tilde": groups["g_tilde"],
        "drawbar_tilde": groups["drawbar_tilde"],
        "drawbar_ratio": groups["drawbar_ratio"],
        "rho_zeta_hat_d_tilde": rho_zeta_hat * conditions.width * L**2 / m,
        "spring_ratio": groups["spring_ratio"],
        "initial_height_ratio": groups["initial_height_ratio"],
        **{f"shape_{k}": v for k, v in shape_parameters(geometry).items()},
    }


def dimensionless_outputs(geometry: WheelGeometry, conditions: Conditions, v_avg: float, power_avg: float) -> tuple:
    """(v / (L omega), P / (m L^2 omega^3)): the psi~ functions of eqs. 2.7-2.8 (and 2.10-2.11)."""
    L, w, m = geometry.characteristic_length, conditions.omega, conditions.mass
    return v_avg / (L * w), power_avg / (m * L**2 * w**3)


# --------------------------------------------------------------------------- the similar wheel


def similar_conditions(conditions: Conditions, factors: ScaleFactors) -> Conditions:
    """Conditions of the similar wheel (eqs. 2.12-2.13); the geometry scales by ``factors.length``."""
    factors = _factors(factors)
    return replace(
        conditions,
        omega=conditions.omega * factors.omega,
        mass=conditions.mass * factors.mass,
        gravity=conditions.gravity * factors.gravity,
        drawbar=conditions.drawbar * factors.drawbar,
        width=conditions.width * factors.width,
        spring_mass=conditions.spring_mass * factors.mass,
        initial_axle_height=conditions.initial_axle_height * factors.length,
    )


def similar_solver(solver: SolverSettings, factors: ScaleFactors) -> SolverSettings:
    """Solver settings of the similar wheel: every dimensional setting mapped by its factor.

    duration and max_step scale like time, sink_limit like length, and
    contact_smoothing and direction_smoothing (velocities, m/s) like sqrt(A B):
    otherwise the regularisations would break the similarity.  ``None`` durations stay
    None (turns of the scaled omega are the scaled time).  atol is one number
    for states of different units and cannot be mapped: the law then holds to
    integration accuracy, not bit for bit.
    """
    factors = _factors(factors)
    scaled = lambda value, f: None if value is None else value * f  # noqa: E731
    return replace(
        solver,
        duration=scaled(solver.duration, factors.time),
        max_step=scaled(solver.max_step, factors.time),
        sink_limit=scaled(solver.sink_limit, factors.length),
        contact_smoothing=solver.contact_smoothing * factors.velocity,
        direction_smoothing=solver.direction_smoothing * factors.velocity,
    )


@dataclass(frozen=True)
class SimilarSystem:
    """A wheel similar to a given one (eq. 2.13) and the maps between the two (eqs. 2.14-2.17).

    Forward maps (``time``, ``position``, ``velocity``, ``predicted_*``) take
    values of the original wheel to the similar one; the ``*_back`` maps are
    eqs. 2.16-2.17 as the thesis uses them, similar (Earth) to original (Mars).
    """

    factors: ScaleFactors
    conditions: Conditions
    geometry: WheelGeometry | None = None
    solver: SolverSettings | None = None

    def predicted_v(self, v_avg):  # eq. 2.14
        return v_avg * self.factors.velocity

    def predicted_power(self, power_avg):  # eq. 2.15
        return power_avg * self.factors.power

    def time(self, t):  # eqs. 2.16-2.17: the similar wheel is at t_bar = sqrt(B / A) t what the original is at t
        return t * self.factors.time

    def position(self, x):  # eq. 2.16
        return x * self.factors.length

    def velocity(self, v):  # eq. 2.17
        return v * self.factors.velocity

    def time_back(self, t_bar):
        return t_bar / self.factors.time

    def position_back(self, x_bar):
        return x_bar / self.factors.length

    def velocity_back(self, v_bar):
        return v_bar / self.factors.velocity

    def trajectory_back(self, ds):
        """A trajectory Dataset of the similar wheel (rftcore.api.trajectory) in the original wheel's scale.

        Every variable and coordinate is divided by the factor of its ``units``
        (ScaleFactors.for_units): times by sqrt(B/A), positions by B,
        velocities by sqrt(A B), forces by C A, energy and torque by C A B,
        power by C A sqrt(A B).
        """
        mapped = lambda v: (v.dims, v.values / self.factors.for_units(v.attrs["units"]), dict(v.attrs))  # noqa: E731
        out = ds.copy()
        for name, var in ds.data_vars.items():
            if "units" in var.attrs:
                out[name] = mapped(var)
        out = out.assign_coords({name: mapped(c) for name, c in ds.coords.items() if "units" in c.attrs})
        out.attrs.update(
            scaled_back_by=f"A={self.factors.gravity!r}, B={self.factors.length!r}, C={self.factors.mass!r}"
        )
        return out


def similar_system(
    conditions: Conditions, factors, geometry: WheelGeometry | None = None, solver: SolverSettings | None = None
) -> SimilarSystem:
    """The similar wheel of eq. 2.13 for factors (A, B, C): conditions, and geometry and solver when given."""
    factors = _factors(factors)
    return SimilarSystem(
        factors,
        similar_conditions(conditions, factors),
        None if geometry is None else geometry.scaled(factors.length),
        None if solver is None else similar_solver(solver, factors),
    )


@dataclass
class SimilarPair:
    """One wheel, its similar twin, and how well eqs. 2.14-2.15 predict the twin."""

    factors: ScaleFactors
    base: Result
    twin: Result

    @property
    def ok(self) -> bool:
        """Both runs have averages to compare: settled (OK), or a thesis window kept with status TRANSIENT."""
        return self.base.status in _COMPARABLE and self.twin.status in _COMPARABLE

    @property
    def predicted_v(self) -> float:  # eq. 2.14
        return self.base.v_avg * self.factors.velocity

    @property
    def predicted_power(self) -> float:  # eq. 2.15
        return self.base.power_avg * self.factors.power

    @property
    def v_rel_error(self) -> float:
        return self.twin.v_avg / self.predicted_v - 1.0

    @property
    def power_rel_error(self) -> float:
        return self.twin.power_avg / self.predicted_power - 1.0


def similar_pair(
    geometry: WheelGeometry, conditions: Conditions, factors, solver: SolverSettings = SolverSettings()
) -> SimilarPair:
    """Simulate a wheel and its similar twin (geometry, conditions and solver all mapped)."""
    sim = similar_system(conditions, factors, geometry, solver)
    return SimilarPair(
        sim.factors, simulate(geometry, conditions, solver), simulate(sim.geometry, sim.conditions, sim.solver)
    )
