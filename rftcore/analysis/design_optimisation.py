"""Design optimisation over continuous design parameters (issue 20; docs/design.md).

A :class:`DesignProblem` is a design, bounds on some of its parameters (SI), fixed values for the rest, the
operating conditions and constraints.  Its designs are evaluated in batches through
:func:`rftcore.api.simulation.sweep` (one simulation per design, counted by :class:`Evaluator`; a design seen
before is not simulated again), or, for the drawbar pull at a prescribed slip, through the quasi-static
:func:`rftcore.api.interaction.slip_curve`.  A design whose status is not ok, or that breaks a constraint, is
infeasible: it never wins and never raises.

- :func:`optimise`: one objective (max v, min P, min cost of transport, max drawbar pull at a slip).  A batched
  initial grid over the bounds (bounds included), then SciPy's bounded Brent search (one variable) or bounded
  Nelder-Mead (several) from the best initial design; the best design evaluated is the answer.  Where no grid
  point is feasible the grid is refined first; a local probe that ends ``no_steady_state`` is probed again a
  resolution step away (:data:`REPROBED_STATUSES`).  Deterministic:
  no random numbers.  An integer variable (:data:`INTEGER_VARIABLES`: the number of grousers) is searched
  exhaustively: the continuous search runs at each of its values in the bounds.
- :func:`pareto_front`: two objectives (v against P or cost of transport) with pymoo's NSGA-II, seeded; the front
  is the non-dominated set of every feasible design evaluated.

``force_law="rft3d"`` evaluates each design under the 3D law instead (docs/rft3d.md): the wheel extruded over the
tread width, a free run of :func:`rftcore.api.rft3d.simulate` at the side-slip angle (the drawbar pull from
:func:`rftcore.api.rft3d.slip_curve`); its ``sinkage_avg`` is the axle's mean sinkage R_out - axle height.
"""

from __future__ import annotations

import itertools
import math
import sys
from dataclasses import dataclass, field, replace

import numpy as np
import xarray as xr

from rftcore.api import rft3d
from rftcore.api.cubes import SweepSpec, design_geometry
from rftcore.api.interaction import EquilibriumStatus, slip_curve
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import FIELD_ATTRS as SWEEP_FIELD_ATTRS
from rftcore.api.simulation import parallel_map, sweep
from rftcore.model import media
from rftcore.model.expressions import parameter_names
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import extruded
from rftcore.model.outlines import grousered, polar
from rftcore.model.status import Status
from rftcore.model.validation import check_finite

#: Each design's continuous variables: name -> (units, long_name); every other parameter of the design is fixed.
DESIGN_VARIABLES = {
    "four-spoke": {"bend_angle": ("rad", "spoke bend angle theta"), "length": ("m", "half spoke length L")},
    "superball": {"chi": ("1", "superball shape parameter chi (eq. 2.1)"), "radius": ("m", "superball radius R")},
    "triangle": {
        "vertex_depth_fraction": ("1", "tread vertex depth / tread height"),
        "width": ("m", "tread vertex offset from the tread axis (triangle width)"),
    },
    "grousered": {
        "grouser_height": ("m", "grouser height above the rim"),
        "grouser_thickness": ("m", "grouser thickness"),
        "radius": ("m", "rim radius"),
        "n_grousers": ("1", "number of grousers"),
    },
}
#: Where each built-in variable gives a wheel at all (SI, open intervals; the geometry functions' checks): bounds
#: must lie inside.  Within them a design may still be infeasible (grousers wider than their pitch).
VARIABLE_DOMAINS = {
    "bend_angle": (0.0, 2.0 * math.pi),
    "length": (0.0, math.inf),
    "chi": (0.0, math.inf),
    "radius": (0.0, math.inf),
    "vertex_depth_fraction": (0.0, 1.0),
    "width": (-math.inf, math.inf),
    "grouser_height": (0.0, math.inf),
    "grouser_thickness": (0.0, math.inf),
    "n_grousers": (0.0, math.inf),
}
#: The variables that take whole numbers only: every value within their bounds is tried (:func:`optimise`).
INTEGER_VARIABLES = {"grousered": ("n_grousers",)}
#: At most this many combinations of integer values in one search (each runs a continuous search).
MAX_INTEGER_COMBINATIONS = 64
#: Defaults of the fixed design parameters (the thesis' studies: config four_spoke, superball, triangle_wheel).
#: A ``polar`` wheel (the outline issue's r(phi)) has no fixed list of variables: they are the free parameters of
#: its formula ``r`` (``a``, ``b`` in ``a*(1 + b*cos(8*phi))``; :func:`rftcore.model.expressions.parameter_names`).
DESIGN_DEFAULTS = {
    "four-spoke": {"bend_angle": math.radians(160.0), "length": 0.25, "segments_per_bar": 45},
    "superball": {"chi": 1.0, "radius": 0.25, "n_segments": 200},
    "triangle": {"vertex_depth_fraction": 0.5, "height": 1.0, "width": 0.1771, "segments_per_bar": 45},
    # the rft3d study's grousered wheel (config rft3d.grousered); segment_length None: outlines.grousered's default
    "grousered": {
        "radius": 0.1,
        "n_grousers": 12,
        "grouser_height": 0.01,
        "grouser_thickness": 0.005,
        "segment_length": None,
    },
    "polar": {"r": None, "n_segments": 200, "segment_length": None},
}
#: The designs :class:`DesignProblem` takes.
DESIGNS = tuple(DESIGN_DEFAULTS)
#: objective -> (field evaluated, +1 to maximise / -1 to minimise, units, long_name)
OBJECTIVES = {
    "v": ("v_avg", +1, "m s-1", "mean forward axle speed"),
    "power": ("power_avg", -1, "W", "mean power"),
    "cost_of_transport": ("cost_of_transport", -1, "1", "cost of transport P / (m g v)"),
    "drawbar_pull": ("drawbar_pull", +1, "N", "quasi-static drawbar pull at the prescribed slip"),
    "max_power": ("power_avg", +1, "W", "mean power (maximised: the max-power angles of Tables 2.1, 2.2)"),
}
#: The fields every evaluation records, with their units and long names.
FIELD_ATTRS = {
    **{k: SWEEP_FIELD_ATTRS[k] for k in ("v_avg", "power_avg", "cost_of_transport", "slip")},
    "sinkage_avg": ("m", "mean sinkage (2D law: depth of the lowest body point; 3D law: R_out - axle height)"),
    "drawbar_pull": ("N", "quasi-static drawbar pull at the prescribed slip"),
}
FIELDS = tuple(FIELD_ATTRS)
EVALUATION_ATTRS = {"units": "1", "long_name": "evaluation number (order simulated)"}
#: What an infeasible design scores in the (minimised) objective: finite, so that the searches stay well defined.
INFEASIBLE_SCORE = 1.0e12
#: Designs closer than this fraction of each variable's bounded range are one design (:meth:`Evaluator.key`):
#: Nelder-Mead's unit box and a refined grid give back designs 1-4 ULP from ones simulated before, whose
#: simulations would differ only by rounding (and, near a status threshold, in status).
SAME_DESIGN_RTOL = 2.0**-36
#: The statuses a search probes again a little moved (:func:`_search`): near the periodicity check's threshold a
#: design's no_steady_state can flip with its last bits, and one such design in a bracket misleads Brent, which
#: assumes one peak (docs/design.md, "Known limits").
REPROBED_STATUSES = ("no_steady_state",)


@dataclass(frozen=True)
class DesignProblem:
    """A design's variables within ``bounds`` (SI), the rest ``fixed``, at ``conditions``.

    Constraints: ``max_sinkage`` (m, on ``sinkage_avg``; on the equilibrium sinkage for the drawbar pull),
    ``slip_bounds`` (low, high) on the steady slip.  ``drawbar_slip`` is the slip at which the drawbar pull
    objective is read (quasi-static, ``phase_average`` phases of one tread period).  ``force_law`` "rft3d" evaluates
    under the 3D law in ``medium3d`` (None: :meth:`Medium3D.matched` to the conditions' medium) at ``slip_angle``
    (rad), open designs as plates ``plate_thickness`` thick (the module docstring).
    """

    design: str
    bounds: dict
    conditions: Conditions
    fixed: dict = field(default_factory=dict)
    solver: SolverSettings = SolverSettings(averaging="exact")
    max_sinkage: float | None = None
    slip_bounds: tuple | None = None
    drawbar_slip: float = 0.2
    phase_average: int = 8
    threads: int = 1
    force_law: str = "rft2d"
    medium3d: Medium3D | None = None
    slip_angle: float = 0.0
    plate_thickness: float | None = None

    def validate(self):
        if self.design not in DESIGNS:
            raise ValueError(f"design = {self.design!r}: must be one of {', '.join(DESIGNS)}")
        if self.design == "polar" and not isinstance(self.fixed.get("r"), str):
            raise ValueError(f"fixed['r'] = {self.fixed.get('r')!r}: a polar design needs its formula r(phi)")
        allowed = self.variables
        if not self.bounds:
            raise ValueError(f"bounds = {self.bounds!r}: give at least one of {', '.join(allowed)}")
        for name, pair in self.bounds.items():
            if name not in allowed:
                raise ValueError(f"bounds: {name!r} is not a variable of {self.design}: one of {', '.join(allowed)}")
            low, high = (float(b) for b in pair)
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise ValueError(f"bounds[{name!r}] = {tuple(pair)!r}: must be two finite numbers, low < high")
            if name in self.integer_names and not (low == int(low) and high == int(high) and low >= 1):
                raise ValueError(f"bounds[{name!r}] = {tuple(pair)!r}: must be whole numbers >= 1 ({name} is a count)")
            if self.design != "polar":  # a formula's parameters have no domain of their own
                check_in_domain(f"bounds[{name!r}]", name, (low, high), self.variables[name][0])
        combinations = math.prod(
            math.floor(self.bounds[n][1]) - math.ceil(self.bounds[n][0]) + 1 for n in self.integer_names
        )
        if combinations > MAX_INTEGER_COMBINATIONS:
            raise ValueError(
                f"bounds: {combinations} combinations of {', '.join(self.integer_names)}: at most "
                f"{MAX_INTEGER_COMBINATIONS} (each runs a search); narrow the bounds"
            )
        unknown = set(self.fixed) - set(DESIGN_DEFAULTS[self.design]) - set(allowed)
        if unknown:
            raise ValueError(f"fixed: {sorted(unknown)} are not parameters of {self.design}")
        both = sorted(set(self.fixed) & set(self.bounds))
        if both:
            raise ValueError(f"fixed[{both[0]!r}] = {self.fixed[both[0]]!r}: {both[0]} is bounded, so it is not fixed")
        for name, value in self.fixed.items():
            count = name in INTEGER_VARIABLES.get(self.design, ())
            if count and not (math.isfinite(float(value)) and float(value) == int(value) and value >= 1):
                raise ValueError(f"fixed[{name!r}] = {value!r}: must be a whole number >= 1 ({name} is a count)")
            if name in VARIABLE_DOMAINS and name in allowed and self.design != "polar":
                check_in_domain(f"fixed[{name!r}]", name, (float(value),), self.variables[name][0])
        unset = [n for n in allowed if self.design == "polar" and n not in self.bounds and n not in self.fixed]
        if unset:
            raise ValueError(f"bounds: the parameters {unset} of r = {self.fixed['r']!r} need bounds (or fixed values)")
        self.conditions.validate()
        self.solver.validate()
        if self.max_sinkage is not None and not (math.isfinite(self.max_sinkage) and self.max_sinkage > 0):
            raise ValueError(f"max_sinkage = {self.max_sinkage!r} m: must be finite and > 0")
        if self.slip_bounds is not None:
            low, high = self.slip_bounds
            if not (math.isfinite(low) and math.isfinite(high) and low < high):
                raise ValueError(f"slip_bounds = {self.slip_bounds!r}: must be two finite numbers, low < high")
        if not (math.isfinite(self.drawbar_slip) and -1.0 < self.drawbar_slip < 1.0):
            raise ValueError(f"drawbar_slip = {self.drawbar_slip!r}: must be in (-1, 1)")
        if self.force_law not in ("rft2d", "rft3d"):
            raise ValueError(f"force_law = {self.force_law!r}: must be rft2d or rft3d")
        if self.force_law == "rft3d":
            rft3d.slip_tangent(float(self.slip_angle))
            if self.design in ("four-spoke", "triangle") and self.plate_thickness is None:
                raise ValueError(
                    f"plate_thickness = None: the 3D law loads a {self.design}'s bars as plates; give their "
                    "thickness (m)"
                )
            if self.plate_thickness is not None:
                check_finite("plate_thickness", self.plate_thickness, 0.0, low_open=True, unit="m")
        else:
            given = {"slip_angle": self.slip_angle != 0.0, "plate_thickness": self.plate_thickness is not None}
            given["medium3d"] = self.medium3d is not None
            for name in (n for n, set_ in given.items() if set_):
                raise ValueError(f"{name} = {getattr(self, name)!r}: applies under force_law 'rft3d' only")
        return self

    @property
    def law3d_medium(self) -> Medium3D:
        """The 3D law's medium of the problem (``force_law`` "rft3d")."""
        return Medium3D.matched(self.conditions.medium) if self.medium3d is None else self.medium3d

    @property
    def variables(self) -> dict:
        """The design's continuous variables: name -> (units or None, long_name)."""
        if self.design != "polar":
            return DESIGN_VARIABLES[self.design]
        formula = self.fixed["r"]
        return {
            n: (None, f"parameter {n} of the polar outline r(phi) = {formula} (m)") for n in parameter_names(formula)
        }

    def variable_attrs(self, name: str) -> dict:
        """A variable's ``units`` (where known) and ``long_name``, for a Dataset."""
        units, long_name = self.variables[name]
        return {"long_name": long_name} if units is None else {"units": units, "long_name": long_name}

    @property
    def names(self) -> tuple:
        return tuple(self.bounds)

    @property
    def integer_names(self) -> tuple:
        """The variables among ``names`` that take whole numbers only (:data:`INTEGER_VARIABLES`)."""
        return tuple(n for n in self.names if n in INTEGER_VARIABLES.get(self.design, ()))

    @property
    def continuous_names(self) -> tuple:
        return tuple(n for n in self.names if n not in self.integer_names)

    def integer_values(self) -> dict:
        """Each integer variable's values within its bounds."""
        return {
            n: list(range(math.ceil(self.bounds[n][0]), math.floor(self.bounds[n][1]) + 1)) for n in self.integer_names
        }

    @property
    def low(self) -> np.ndarray:
        return np.array([float(self.bounds[n][0]) for n in self.names])

    @property
    def high(self) -> np.ndarray:
        return np.array([float(self.bounds[n][1]) for n in self.names])

    def parameters(self, x) -> dict:
        """Every design parameter (SI) at the variables ``x`` (in ``names`` order)."""
        p = {**DESIGN_DEFAULTS[self.design], **self.fixed}
        p.update({n: float(v) for n, v in zip(self.names, x)})
        return p

    def geometry(self, x):
        """The wheel at the variables ``x``; ValueError where the design gives no wheel there (a polar formula with
        r <= 0 at some angle, grousers wider than their pitch): :class:`Evaluator` makes such a design infeasible."""
        p = self.parameters(x)
        if self.design == "grousered":
            return grousered(
                p["radius"],
                int(p["n_grousers"]),
                p["grouser_height"],
                thickness=p["grouser_thickness"],
                segment_length=p["segment_length"],
            )
        if self.design != "polar":
            return design_geometry(self.design, p)
        values = {n: p[n] for n in self.variables}
        return polar(p["r"], int(p["n_segments"]), p["segment_length"], what="r", values=values)


def check_in_domain(field_name: str, name: str, values: tuple, units: str | None, scale: float = 1.0) -> None:
    """ValueError naming ``field_name`` unless every value lies inside ``name``'s :data:`VARIABLE_DOMAINS` interval;
    ``values`` and ``units`` as the user gave them, ``scale`` times each value being SI (``DEG`` for degrees)."""
    low, high = VARIABLE_DOMAINS.get(name, (-math.inf, math.inf))
    if all(low < v * scale < high for v in values):
        return
    shown = values[0] if len(values) == 1 else tuple(values)
    span = f"({low / scale:g}, {high / scale:g})" + (f" {units}" if units and units != "1" else "")
    if name == "bend_angle" and scale == 1.0:
        span += " (0 to 360 deg, exclusive)"
    raise ValueError(f"{field_name} = {shown!r}: must lie in {span}, where the {name} gives a wheel")


def spec_problem(spec: SweepSpec, bounds: dict, **values) -> DesignProblem:
    """The problem over ``bounds`` at the conditions and solver of a sweep cube: its fixed values, with ``values``
    (SI) for its swept parameters that are not optimised (e.g. ``omega``)."""
    p = {**spec.fixed, **values}
    missing = [k for k in ("omega", "mass") if k not in p]
    if missing:
        raise ValueError(f"{spec.study}: give {missing} (swept in the cube, not optimised)")
    conditions = Conditions(
        omega=float(p["omega"]),
        mass=float(p["mass"]),
        width=float(p["tread_width"]),
        gravity=spec.gravity,
        drawbar=float(p.get("drawbar", 0.0)),
        medium=media.medium(spec.medium),
    )
    fixed = {k: p[k] for k in DESIGN_DEFAULTS[spec.design] if k in p and k not in bounds}
    return DesignProblem(spec.design, dict(bounds), conditions, fixed, spec.solver)


class Evaluator:
    """Evaluates designs of a problem in batches, counting simulations; ``history`` keeps every one."""

    def __init__(self, problem: DesignProblem, objectives=("v",), progress: bool = False):
        self.problem = problem.validate()
        self.progress = progress  # a counter of the simulations on stderr, one line kept rewritten
        for o in objectives:
            if o not in OBJECTIVES:
                raise ValueError(f"objective = {o!r}: must be one of {', '.join(OBJECTIVES)}")
        self.objectives = tuple(objectives)
        self.history: list[dict] = []
        self._seen: dict[tuple, dict] = {}
        self._low, self._span = problem.low, problem.high - problem.low
        self.stage = "initial"

    @property
    def n_evaluations(self) -> int:
        return len(self.history)

    def key(self, x) -> tuple:
        """The design ``x`` (SI, ``names`` order) as the evaluator tells designs apart: each variable's place in its
        bounds to :data:`SAME_DESIGN_RTOL`, so that a design a few ULP from one simulated before is that one."""
        return tuple(round((float(v) - lo) / span / SAME_DESIGN_RTOL) for v, lo, span in zip(x, self._low, self._span))

    def seen(self, x) -> bool:
        """Whether the design ``x`` has been simulated (:meth:`key`)."""
        return self.key(x) in self._seen

    def __call__(self, X) -> list[dict]:
        """Rows (fields, ``status``, ``feasible``) of the designs ``X`` (n, k) in SI; new ones simulated at once (a
        design within :data:`SAME_DESIGN_RTOL` of one simulated before gets that one's row, its values included)."""
        X = np.atleast_2d(np.asarray(X, dtype=np.float64))
        keys = [self.key(x) for x in X]
        first = {}  # each new key's first design, in order
        for key, x in zip(keys, X):
            if key not in self._seen:
                first.setdefault(key, tuple(float(v) for v in x))
        if first:
            for key, design, row in zip(first, first.values(), self._simulate(list(first.values()))):
                row.update({n: v for n, v in zip(self.problem.names, design)}, stage=self.stage)
                row["evaluation"] = len(self.history)
                self._seen[key] = row
                self.history.append(row)
            if self.progress:  # the count only grows: each rewrite covers the last
                print(f"\rrftcore: {self.n_evaluations} simulations", end="", file=sys.stderr, flush=True)
        return [self._seen[k] for k in keys]

    def done(self):
        """End the progress line (with ``progress``)."""
        if self.progress and self.history:
            print(file=sys.stderr, flush=True)

    def _simulate(self, keys) -> list[dict]:
        p, c = self.problem, self.problem.conditions
        rows = [{f: math.nan for f in FIELDS} for _ in keys]
        geometries = []
        for row, k in zip(rows, keys):
            try:
                geometries.append(p.geometry(k))
            except ValueError as exc:  # r <= 0 somewhere, grousers wider than their pitch: no wheel, infeasible
                row.update(status="no_geometry", feasible=False, reason=str(exc))
        built = [row for row in rows if "status" not in row]
        if p.force_law == "rft3d":
            self._simulate3d(built, geometries)
        elif "drawbar_pull" in self.objectives:
            for row, g in zip(built, geometries):
                q = slip_curve(
                    g,
                    [p.drawbar_slip],
                    c.mass,
                    omega=c.omega,
                    width=c.width,
                    spring_mass=c.spring_mass,
                    medium=c.medium,
                    gravity=c.gravity,
                    contact_smoothing=p.solver.contact_smoothing,
                    direction_smoothing=p.solver.direction_smoothing,
                    phase_average=p.phase_average,
                )
                row.update(drawbar_pull=float(q["drawbar_pull"][0]), sinkage_avg=float(q["sinkage"][0]))
                row["slip"] = p.drawbar_slip
                row["status"] = "ok" if q["status"][0] == EquilibriumStatus.OK else "no_equilibrium"
        elif geometries:
            r = sweep(geometries, c, p.solver, threads=p.threads)
            for i, row in enumerate(built):
                row.update({f: float(r[f][i]) for f in FIELDS if f in r})
                row["status"] = Status(int(r["status"][i])).name.lower()
        for row in built:
            row["feasible"] = bool(row["status"] == "ok" and self._within_constraints(row))
        return rows

    def _simulate3d(self, built, geometries):
        """The rows of ``built`` under the 3D law (the module docstring); a wheel the mesh cannot be made of (an
        outline not star-shaped about the axle) is infeasible."""
        p, c = self.problem, self.problem.conditions
        meshes = []
        for row, g in zip(built, geometries):
            try:
                meshes.append(extruded(g, c.width, plate_thickness=p.plate_thickness))
            except ValueError as exc:
                meshes.append(None)
                row.update(status="no_geometry", reason=str(exc))
        law = dict(medium=p.law3d_medium, slip_angle=p.slip_angle)
        meshed = [(row, mesh) for row, mesh in zip(built, meshes) if mesh is not None]
        if "drawbar_pull" in self.objectives:
            for row, mesh in meshed:
                q = rft3d.slip_curve(
                    mesh, [p.drawbar_slip], c.mass, omega=c.omega, spring_mass=c.spring_mass, gravity=c.gravity,
                    phase_average=p.phase_average, **law,
                )  # fmt: skip
                row.update(drawbar_pull=float(q["drawbar_pull"][0]), sinkage_avg=float(q["sinkage"][0]))
                row["slip"] = p.drawbar_slip
                row["status"] = "ok" if q["status"][0] == EquilibriumStatus.OK else "no_equilibrium"
            return
        solver = replace(p.solver, averaging="exact")  # as rft simulate --model rft3d: whole tread periods
        runs = parallel_map(lambda pair: rft3d.simulate(pair[1], c, solver, **law), meshed, p.threads)
        for (row, _), r in zip(meshed, runs):
            row.update({k: r[k] for k in ("v_avg", "power_avg", "slip", "sinkage_avg", "cost_of_transport")})
            row["status"] = r["status"].name.lower()

    def _within_constraints(self, row) -> bool:
        p = self.problem
        values = [row[OBJECTIVES[o][0]] for o in self.objectives]
        if not all(math.isfinite(v) for v in values):
            return False
        if p.max_sinkage is not None and not row["sinkage_avg"] <= p.max_sinkage:
            return False
        if p.slip_bounds is not None and not p.slip_bounds[0] <= row["slip"] <= p.slip_bounds[1]:
            return False
        return True

    def scores(self, rows, objective) -> np.ndarray:
        """The minimised score of each row: -value to maximise, value to minimise, INFEASIBLE_SCORE if infeasible."""
        name, sign, _, _ = OBJECTIVES[objective]
        return np.array([-sign * r[name] if r["feasible"] else INFEASIBLE_SCORE for r in rows])

    def score_matrix(self, rows) -> np.ndarray:
        """(len(rows), len(objectives)): each row's :meth:`scores` for each of the evaluator's objectives."""
        if not rows:
            return np.zeros((0, len(self.objectives)))
        return np.column_stack([self.scores(rows, o) for o in self.objectives])

    def history_dataset(self) -> xr.Dataset:
        """Every evaluation as a Dataset over ``evaluation``, variables with units and long names."""
        rows = self.history
        data = {}
        for n in self.problem.names:
            data[n] = ("evaluation", [r[n] for r in rows], self.problem.variable_attrs(n))
        for f, (units, long_name) in FIELD_ATTRS.items():
            data[f] = ("evaluation", [r[f] for r in rows], {"units": units, "long_name": long_name})
        feasible = {"units": "1", "long_name": "1 where the design simulated ok within the constraints"}
        data["feasible"] = ("evaluation", np.array([r["feasible"] for r in rows], dtype=np.int8), feasible)
        data["status"] = ("evaluation", [r["status"] for r in rows], {"long_name": "simulation status"})
        data["stage"] = ("evaluation", [r["stage"] for r in rows], {"long_name": "search stage"})
        coords = {"evaluation": ("evaluation", np.arange(len(rows)), EVALUATION_ATTRS)}
        return xr.Dataset(data, coords=coords, attrs={"design": self.problem.design})


@dataclass
class Optimum:
    """The best feasible design found (``x`` None when none was feasible) and how it was found."""

    objective: str
    x: dict | None
    value: float
    row: dict | None
    n_evaluations: int
    n_infeasible: int  # of the n_evaluations: many say the feasible set is fragmented, and the answer less sure
    history: xr.Dataset


def _initial_grid(low, high, points_per_variable) -> np.ndarray:
    counts = list(points_per_variable)
    axes = [np.linspace(lo, hi, n) for lo, hi, n in zip(low, high, counts)]
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.column_stack([m.ravel() for m in mesh])


def default_initial_grid(n_variables: int) -> tuple:
    """Points per variable of the initial grid: 7 along the first (a shape angle or ratio: v(theta) of the
    four-spoke has one peak between 90 and 270 deg, Fig. 2-2), 3 along each other (size parameters)."""
    return (7,) + (3,) * (n_variables - 1)


def default_budget(n_variables: int) -> int:
    """Simulations of a single-objective search where none are given: 20 for one variable (issue 20's must-show),
    the initial grid and 39 more for several (60 for two).  ``n_variables`` counts the continuous ones: with integer
    variables, this is the budget at each of their combinations."""
    return 20 if n_variables <= 1 else int(np.prod(default_initial_grid(n_variables))) + 39


class _BudgetSpent(Exception):
    pass


def search_grid(n_variables: int, budget, initial_grid=None) -> tuple:
    """The initial grid's counts of a search over ``n_variables`` continuous variables, with ``budget`` checked
    against it (ValueError naming the one that is wrong)."""
    counts = tuple(initial_grid) if initial_grid is not None else default_initial_grid(n_variables)
    if len(counts) != n_variables or any(int(c) < 2 for c in counts):
        raise ValueError(f"initial_grid = {counts!r}: one count >= 2 per variable ({n_variables})")
    if not (isinstance(budget, int) and budget >= int(np.prod(counts)) + 1):
        raise ValueError(f"budget = {budget!r}: must be an integer > the {int(np.prod(counts))} initial designs")
    return counts


def check_objectives(problem: DesignProblem, objectives) -> None:
    """ValueError where the objectives cannot be met together on this problem, before any simulation."""
    unknown = [o for o in objectives if o not in OBJECTIVES]
    if unknown:
        raise ValueError(f"objective = {unknown[0]!r}: must be one of {', '.join(OBJECTIVES)}")
    if "drawbar_pull" in objectives and len(objectives) > 1:
        raise ValueError(
            "objectives: drawbar_pull is read from a quasi-static slip curve, which gives no v or P: it cannot "
            "share a Pareto front with another objective"
        )
    if "drawbar_pull" in objectives and problem.slip_bounds is not None:
        low, high = problem.slip_bounds
        if not low <= problem.drawbar_slip <= high:
            raise ValueError(
                f"drawbar_slip = {problem.drawbar_slip!r}: outside slip_bounds = {problem.slip_bounds!r}, so every "
                "design would be infeasible"
            )


def optimise(
    problem: DesignProblem,
    objective: str = "v",
    budget: int | None = None,
    initial_grid=None,
    xatol: float = 1e-5,
    progress: bool = False,
) -> Optimum:
    """The best design for one objective in at most ``budget`` simulations (None: :func:`default_budget`; see the
    module docstring); ``progress`` counts the simulations on stderr.  With integer variables the continuous search
    runs at each combination of their values, ``budget`` simulations each (one where no variable is continuous)."""
    problem.validate()
    check_objectives(problem, (objective,))
    budget = default_budget(len(problem.continuous_names)) if budget is None else budget
    if problem.continuous_names:
        search_grid(len(problem.continuous_names), budget, initial_grid)
    elif initial_grid is not None:
        raise ValueError(f"initial_grid = {initial_grid!r}: no continuous variable to grid (every count is tried)")
    evaluator = Evaluator(problem, (objective,), progress)
    values = problem.integer_values()
    combinations = list(itertools.product(*values.values()))
    if problem.continuous_names:
        for combination in combinations:
            _search(evaluator, objective, budget, initial_grid, xatol, at=dict(zip(values, combination)))
    else:  # every combination, one batch
        evaluator.stage = f"{objective}: every value"
        evaluator(np.array(combinations, dtype=np.float64))
    evaluator.done()
    return _optimum(evaluator, objective)


def _search(evaluator: Evaluator, objective: str, budget: int, initial_grid=None, xatol: float = 1e-5, at=None):
    """The initial grid, then Brent or Nelder-Mead, in at most ``budget`` new simulations of ``evaluator``, over the
    continuous variables, the integer ones held at ``at`` (name -> value; None: every variable is continuous)."""
    from scipy.optimize import minimize, minimize_scalar

    problem = evaluator.problem
    at = at or {}
    free = np.array([n not in at for n in problem.names])
    fixed = np.array([float(at.get(n, 0.0)) for n in problem.names])

    def design(x):  # the continuous values x with the integer ones: a design in ``names`` order
        full = np.tile(fixed, (len(x), 1))
        full[:, free] = x
        return full

    k = int(free.sum())
    counts = search_grid(k, budget, initial_grid)
    limit = evaluator.n_evaluations + budget
    low, high = problem.low[free], problem.high[free]
    where = "".join(f", {n} {v:g}" for n, v in at.items())
    evaluator.stage = f"{objective}: initial grid{where}"
    grid = _initial_grid(low, high, counts)
    scores = evaluator.scores(evaluator(design(grid)), objective)
    # No feasible grid point (a slip window between grid points, say): halve the cells while the budget leaves a
    # local search, so that the search does not start at the first point of an infeasible grid.
    while np.all(scores >= INFEASIBLE_SCORE):
        finer = tuple(2 * c - 1 for c in counts)
        if evaluator.n_evaluations + int(np.prod(finer)) - int(np.prod(counts)) >= limit:
            break
        counts = finer
        evaluator.stage = f"{objective}: grid refined{where}"
        grid = _initial_grid(low, high, counts)
        scores = evaluator.scores(evaluator(design(grid)), objective)
    best = grid[int(np.argmin(scores))]
    evaluator.stage = f"{objective}: local{where}"
    reprobe = xatol * (high - low)  # how far a design is moved to be probed again: the search's own resolution

    def row(x):  # the evaluated row of the continuous values x (_BudgetSpent for a new design beyond the budget)
        full = design(x[None])
        if not evaluator.seen(full[0]) and evaluator.n_evaluations >= limit:
            raise _BudgetSpent
        return evaluator(full)[0]

    def score(x):
        x = np.clip(np.atleast_1d(x), low, high)
        r = row(x)
        if r["status"] in REPROBED_STATUSES:  # probed again a resolution step inward: see REPROBED_STATUSES
            r = row(np.where(x + reprobe <= high, x + reprobe, x - reprobe))
        return float(evaluator.scores([r], objective)[0])

    steps = (high - low) / (np.array(counts) - 1)
    try:
        if k == 1:  # Brent on the initial grid's cell pair around the best point
            lo, hi = max(low[0], best[0] - steps[0]), min(high[0], best[0] + steps[0])
            minimize_scalar(
                score,
                bounds=(lo, hi),
                method="bounded",
                options={"maxiter": limit - evaluator.n_evaluations, "xatol": xatol * (high[0] - low[0])},
            )
        else:  # Nelder-Mead in the unit box, its first simplex half a grid step from the best point, inward
            u0 = (best - low) / (high - low)
            h = 0.5 * steps / (high - low)
            simplex = [u0]
            for j in range(k):
                u = u0.copy()
                u[j] += h[j] if u0[j] + h[j] <= 1.0 else -h[j]
                simplex.append(u)
            minimize(
                lambda u: score(low + u * (high - low)),
                u0,
                method="Nelder-Mead",
                bounds=[(0.0, 1.0)] * k,
                options={"initial_simplex": np.array(simplex), "maxfev": budget, "xatol": xatol, "fatol": 0.0},
            )
    except _BudgetSpent:
        pass


def _optimum(evaluator: Evaluator, objective: str) -> Optimum:
    rows = evaluator.history
    scores = evaluator.scores(rows, objective)
    i = int(np.argmin(scores))
    ok = scores[i] < INFEASIBLE_SCORE
    name = OBJECTIVES[objective][0]
    integers = evaluator.problem.integer_names
    return Optimum(
        objective=objective,
        x={n: int(rows[i][n]) if n in integers else rows[i][n] for n in evaluator.problem.names} if ok else None,
        value=rows[i][name] if ok else math.nan,
        row=rows[i] if ok else None,
        n_evaluations=evaluator.n_evaluations,
        n_infeasible=sum(not r["feasible"] for r in rows),
        history=evaluator.history_dataset(),
    )


def _polish(evaluator: Evaluator, front: list, step: np.ndarray) -> bool:
    """Replace each front point by a neighbour ``step`` away (per variable, both ways) that dominates it; True if
    any moved."""
    problem = evaluator.problem
    moved = False
    for i, r in enumerate(front):
        x = np.array([r[n] for n in problem.names])
        shifts = [sign * step[j] * np.eye(len(x))[j] for j in range(len(x)) for sign in (-1.0, 1.0)]
        near = evaluator(np.clip(x + np.array(shifts), problem.low, problem.high))
        f = evaluator.score_matrix([r])[0]
        for q in near:
            g = evaluator.score_matrix([q])[0]
            if q["feasible"] and np.all(g <= f) and np.any(g < f):
                front[i], f, moved = q, g, True
    return moved


def _archive_front(evaluator: Evaluator) -> list[dict]:
    """The feasible evaluated designs that no other feasible evaluated design dominates (in the evaluator's
    objectives)."""
    rows = [r for r in evaluator.history if r["feasible"]]
    return [r for r, keep in zip(rows, non_dominated(evaluator.score_matrix(rows))) if keep]


def dominance(F: np.ndarray, G: np.ndarray, rtol: float = 0.0) -> np.ndarray:
    """(len(F), len(G)) mask: row j of G dominates row i of F (minimised columns); with ``rtol`` only beyond that
    relative tolerance: a row of G that would still dominate if each of its values were ``rtol`` |f| worse."""
    F, G = np.atleast_2d(F), np.atleast_2d(G)
    out = np.zeros((len(F), len(G)), dtype=bool)
    for i, f in enumerate(F):
        g = G + rtol * np.abs(f) if rtol else G
        out[i] = np.all(g <= f, axis=1) & np.any(g < f, axis=1)
    return out


def dominated_by(F: np.ndarray, G: np.ndarray, rtol: float = 0.0) -> np.ndarray:
    """Mask of the rows of F that some row of G dominates (:func:`dominance`)."""
    return dominance(F, G, rtol).any(axis=1)


def non_dominated(F: np.ndarray) -> np.ndarray:
    """Mask of the rows of F (n, m; every column minimised) that no other row dominates (a row never dominates
    itself: :func:`dominance` needs one value strictly better)."""
    F = np.asarray(F, dtype=np.float64)
    return ~dominated_by(F, F) if len(F) else np.ones(0, dtype=bool)


def first_population(low, high, population: int, seed: int) -> np.ndarray:
    """NSGA-II's first population in :func:`pareto_front` (population, n): every corner of the box first (the box's
    corners are often on the front: the four-spoke's slowest, cheapest angle is a bound), then the rest of
    :func:`optimise`'s initial grid in its order, truncated to ``population``, then seeded uniform designs.
    Deterministic.  Where the box has more corners (2^n) than ``population``, the first ``population`` of them."""
    low, high = np.asarray(low, dtype=np.float64), np.asarray(high, dtype=np.float64)
    counts = np.array(default_initial_grid(len(low)))
    grid = _initial_grid(low, high, counts)
    index = np.indices(counts).reshape(len(counts), -1).T  # each grid point's index along each variable, grid order
    corner = np.all((index == 0) | (index == counts - 1), axis=1)
    start = np.vstack([grid[corner], grid[~corner]])[:population]
    rng = np.random.default_rng(seed)
    return np.vstack([start, low + rng.random((population - len(start), len(low))) * (high - low)])


def pareto_front(
    problem: DesignProblem,
    objectives=("v", "power"),
    population: int = 20,
    generations: int = 10,
    seed: int = 0,
    anchor_budget: int | None = None,
    polish_steps=(0.005, 0.001),
    polish_rounds: int = 5,
    progress: bool = False,
) -> xr.Dataset:
    """The Pareto front of two objectives by pymoo's NSGA-II (seeded), refined (``progress``: a counter on stderr).

    NSGA-II starts from :func:`first_population` (the box's corners, the initial grid, seeded uniform designs).
    Its two ends are refined by :func:`optimise`'s search (``anchor_budget`` simulations each, None:
    :func:`default_budget`, which a search over several variables needs for its initial grid; 0: none); then
    each front point's neighbours a step away along each variable are simulated and a neighbour that dominates
    the point replaces it, for at most ``polish_rounds`` rounds at each step of ``polish_steps`` (fractions of
    the bounds' range).  A Dataset over ``front`` point, sorted by the first objective, with the variables and
    both objectives; ``n_evaluations`` in the attributes.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize as moo_minimize

    if len(objectives) != 2 or objectives[0] == objectives[1]:
        raise ValueError(f"objectives = {objectives!r}: must be two different objectives")
    problem.validate()
    check_objectives(problem, objectives)
    if not (isinstance(population, int) and population >= 4 and isinstance(generations, int) and generations >= 1):
        raise ValueError(f"population = {population!r}, generations = {generations!r}: must be integers >= 4, >= 1")
    if problem.integer_names:
        raise ValueError(
            f"bounds: {', '.join(problem.integer_names)} takes whole numbers, which the Pareto search does not: fix it "
            "(and run a front per value), or use the single-objective search"
        )
    low, high = problem.low, problem.high
    anchor_budget = default_budget(len(low)) if anchor_budget is None else anchor_budget
    if anchor_budget:
        try:
            search_grid(len(low), anchor_budget)
        except ValueError as exc:
            raise ValueError(f"anchor_{exc} (or 0: no refinement of the ends)") from None
    evaluator = Evaluator(problem, objectives, progress)

    class _Problem(Problem):
        def __init__(self):
            super().__init__(n_var=len(low), n_obj=2, n_ieq_constr=1, xl=low, xu=high)

        def _evaluate(self, X, out, *args, **kwargs):
            rows = evaluator(X)
            out["F"] = evaluator.score_matrix(rows)
            out["G"] = np.array([[-1.0] if r["feasible"] else [1.0] for r in rows])

    evaluator.stage = "nsga2"
    algorithm = NSGA2(pop_size=population, sampling=first_population(low, high, population, seed))
    moo_minimize(_Problem(), algorithm, ("n_gen", generations), seed=seed, verbose=False)
    # The front's two ends, each by the single-objective search: a finite population approaches them only slowly.
    if anchor_budget:
        for o in objectives:
            _search(evaluator, o, anchor_budget)
    front = _archive_front(evaluator)
    # Polish: a front point that a design a small step away dominates is off the Pareto set (typically just past
    # an end of one of its pieces, where an objective has a local extremum): it moves there, for at most
    # ``polish_rounds`` rounds; the front keeps its size.
    evaluator.stage = "polish"
    for size in polish_steps:
        for _ in range(polish_rounds):
            if not _polish(evaluator, front, size * (high - low)):
                break
    evaluator.done()
    # A front point that a feasible design evaluated anywhere (the polish's neighbours too) dominates gives way to
    # the evaluated non-dominated designs that dominate it, so that nothing evaluated dominates the front.
    if front:
        archive = _archive_front(evaluator)
        # archive points dominating a front point
        beats = dominance(evaluator.score_matrix(front), evaluator.score_matrix(archive)).any(axis=0)
        front = front + [a for a, keep in zip(archive, beats) if keep]
    F = evaluator.score_matrix(front)
    front = list({r["evaluation"]: r for r, keep in zip(front, non_dominated(F)) if keep}.values())
    first = OBJECTIVES[objectives[0]][0]
    front.sort(key=lambda r: r[first])
    data = {}
    for n in problem.names:
        data[n] = ("front", [r[n] for r in front], problem.variable_attrs(n))
    for o in objectives:
        name, _, units, long_name = OBJECTIVES[o]
        data[name] = ("front", [r[name] for r in front], {"units": units, "long_name": long_name})
    data["evaluation"] = ("front", [r["evaluation"] for r in front], EVALUATION_ATTRS)
    return xr.Dataset(
        data,
        coords={"front": ("front", np.arange(len(front)), {"long_name": "Pareto point (by the first objective)"})},
        attrs={
            "design": problem.design,
            "objectives": ",".join(objectives),
            "algorithm": f"pymoo NSGA-II, population {population}, {generations} generations, seed {seed}; "
            f"ends refined by {anchor_budget} simulations each; polished at steps of {polish_steps} of the range",
            "n_evaluations": evaluator.n_evaluations,
            "n_infeasible": sum(not r["feasible"] for r in evaluator.history),
        },
    )
