"""Sweeps over grids of designs and conditions, as Datasets with one dimension per swept parameter.

A :class:`SweepSpec` is a design with one grid per swept parameter (SI) and
fixed values for the rest.  Its points are the Cartesian product of the grids
in C order; a chunk is a contiguous range of point indices, run as one
batched engine call (:func:`run_chunk`) into a 1-D Dataset over ``point``.
:func:`merge_chunks` checks the chunks cover every point once and reshapes
them into a cube.
"""

from __future__ import annotations

import itertools
import json
from dataclasses import dataclass, field, replace
from functools import lru_cache

import numpy as np
import xarray as xr

from rftcore.api import rft3d
from rftcore.api.rft3d import slip_tangent
from rftcore.api.settings import Conditions, SolverSettings
from rftcore.api.simulation import FIELD_ATTRS, sweep, whole_period_crossings
from rftcore.model.geometry import WheelGeometry, four_spoke, superball, triangle_wheel
from rftcore.model.media import medium, medium_json
from rftcore.model.media3d import Medium3D
from rftcore.model.status import Status, flag_attrs
from rftcore.model.units import DEG, EARTH_GRAVITY

# name: (config key, factor to SI, units, long_name)
DIMENSIONS = {
    "length": ("length", 1.0, "m", "half spoke length L (axle to hinge)"),
    "radius": ("radius", 1.0, "m", "superball radius R"),
    "height": ("height", 1.0, "m", "tread height H (axle to tip)"),
    "mass": ("mass", 1.0, "kg", "wheel mass"),
    "bend_angle": ("bend_angle_deg", DEG, "rad", "spoke bend angle theta"),
    "chi": ("chi", 1.0, "1", "superball shape parameter chi (eq. 2.1)"),
    "vertex_depth_fraction": ("vertex_depth_fraction", 1.0, "1", "tread vertex depth / tread height"),
    "omega": ("omega", 1.0, "rad s-1", "rotation rate (clockwise)"),
}
# Each design's dimensions in cube order (fixed ones become scalar coordinates).
DESIGN_DIMENSIONS = {
    "four-spoke": ("length", "mass", "bend_angle", "omega"),
    "superball": ("radius", "mass", "chi", "omega"),
    "triangle": ("height", "mass", "vertex_depth_fraction", "omega"),
}
VARIABLES = FIELD_ATTRS  # stored variables: name -> (units, long_name), stated once in api.simulation
_INT_VARIABLES = {"status", "thesis_status", "n_markers", "n_steps", "n_rhs"}


@dataclass(frozen=True)
class SweepSpec:
    """A design and its grids: ``dims`` maps each swept parameter to its SI values, in cube order."""

    study: str
    design: str
    dims: dict
    fixed: dict  # SI values of the unswept design parameters and conditions
    solver: SolverSettings
    medium: str = "generic"
    gravity: float = EARTH_GRAVITY
    transient_flag: float = 0.01
    section: dict = field(default_factory=dict)  # the config section it came from (provenance)

    @property
    def shape(self) -> tuple:
        return tuple(len(v) for v in self.dims.values())

    @property
    def n_points(self) -> int:
        return int(np.prod(self.shape))

    def chunks(self, chunk_size: int) -> list[tuple[int, int]]:
        return [(s, min(self.n_points, s + chunk_size)) for s in range(0, self.n_points, chunk_size)]

    def point(self, index: int) -> dict:
        """Every parameter (swept and fixed) of one flat point index."""
        values = dict(self.fixed)
        for (name, axis), i in zip(self.dims.items(), np.unravel_index(index, self.shape)):
            values[name] = float(axis[i])
        return values


@lru_cache(maxsize=4096)
def _geometry(design: str, key: tuple):
    p = dict(key)
    if design == "four-spoke":
        return four_spoke(p["bend_angle"], p["length"], segments_per_bar=int(p["segments_per_bar"]))
    if design == "superball":
        return superball(p["chi"], p["radius"], n_segments=int(p["n_segments"]))
    if design == "triangle":
        return triangle_wheel(
            p["vertex_depth_fraction"] * p["height"],
            p["height"],
            p["width"],
            segments_per_bar=int(p["segments_per_bar"]),
        )
    raise ValueError(f"design = {design!r}: unknown")


_GEOMETRY_KEYS = {
    "four-spoke": ("bend_angle", "length", "segments_per_bar"),
    "superball": ("chi", "radius", "n_segments"),
    "triangle": ("vertex_depth_fraction", "height", "width", "segments_per_bar"),
}


def point_inputs(spec: SweepSpec, index: int):
    """(geometry, conditions) of one point."""
    p = spec.point(index)
    geometry = _geometry(spec.design, tuple((k, p[k]) for k in _GEOMETRY_KEYS[spec.design]))
    conditions = Conditions(
        omega=p["omega"],
        mass=p["mass"],
        width=float(p["tread_width"]),
        gravity=spec.gravity,
        drawbar=float(p.get("drawbar", 0.0)),
        medium=medium(spec.medium),
    )
    return geometry, conditions


def run_chunk(spec: SweepSpec, start: int, stop: int, threads: int = 1, progress: bool = True) -> xr.Dataset:
    """Simulate points [start, stop) in one batched call: a Dataset over ``point``."""
    if not (0 <= start < stop <= spec.n_points):
        raise ValueError(f"chunk [{start}, {stop}) outside the {spec.n_points} points of {spec.study}")
    inputs = [point_inputs(spec, i) for i in range(start, stop)]
    result = sweep([g for g, _ in inputs], [c for _, c in inputs], spec.solver, threads=threads, progress=progress)
    data = {name: ("point", result[name]) for name in VARIABLES}
    return xr.Dataset(data, coords={"point": np.arange(start, stop, dtype=np.int64)})


def merge_chunks(spec: SweepSpec, parts) -> xr.Dataset:
    """The cube of a sweep from its chunk Datasets (any order); raises if a point is missing or repeated.

    One dimension per swept parameter (in ``spec.dims`` order), the fixed ones as scalar coordinates, and
    the thesis-window check ``transient_bias``.  Provenance is added when the cube is written.
    """
    flat = xr.concat(parts, dim="point").sortby("point")
    points = flat["point"].values
    if points.shape[0] != spec.n_points or not np.array_equal(points, np.arange(spec.n_points)):
        raise ValueError(
            f"{spec.study}: chunks hold {points.shape[0]} points, expected 0..{spec.n_points - 1} once each"
        )
    dims = list(spec.dims)
    coords = {}
    for name, values in spec.dims.items():
        _, _, units, long_name = DIMENSIONS[name]
        coords[name] = (name, values, {"units": units, "long_name": long_name})
        if units == "rad":
            coords[f"{name}_deg"] = (name, values / DEG, {"units": "degree", "long_name": f"{long_name} (degrees)"})
    for name, value in spec.fixed.items():
        if name in DIMENSIONS:
            _, _, units, long_name = DIMENSIONS[name]
            coords[name] = ((), value, {"units": units, "long_name": long_name})
    data = {}
    for name, (units, long_name) in VARIABLES.items():
        values = flat[name].values.reshape(spec.shape)
        attrs = {"units": units, "long_name": long_name}
        if name in ("status", "thesis_status"):
            attrs.update(flag_attrs())
            del attrs["units"]
        data[name] = (dims, values.astype(np.int64) if name in _INT_VARIABLES else values, attrs)
    cube = xr.Dataset(data, coords=coords)
    cube["transient_bias"] = transient_bias(cube, spec.transient_flag)
    cube.attrs.update(
        title=f"RFT sweep: {spec.study} ({spec.design})",
        study=spec.study,
        design=spec.design,
        averaging=spec.solver.averaging,
        medium=spec.medium,
        medium_json=medium_json(medium(spec.medium)),
        gravity_m_s2=spec.gravity,
        fixed_parameters_json=json.dumps({k: v for k, v in spec.fixed.items()}, sort_keys=True),
        solver_json=json.dumps(solver_record(spec.solver), sort_keys=True),
    )
    return cube


def solver_record(solver: SolverSettings) -> dict:
    """The solver settings as JSON-ready values (what ``solver_json`` stores; :func:`cube_solver` reads it)."""
    return {k: (list(v) if isinstance(v, tuple) else v) for k, v in solver.__dict__.items()}


def cube_solver(cube: xr.Dataset) -> SolverSettings:
    """The solver settings a sweep cube was run with: its ``solver_json`` attribute (:func:`merge_chunks`)."""
    stored = json.loads(cube.attrs["solver_json"])
    return SolverSettings(**{k: (tuple(v) if k == "crossings" else v) for k, v in stored.items()}).validate()


def cube_spec(cube: xr.Dataset) -> SweepSpec:
    """The sweep that made a cube, from its coordinates and attributes (fixed values, solver, medium, gravity)."""
    return SweepSpec(
        study=cube.attrs["study"],
        design=cube.attrs["design"],
        dims={d: cube[d].values for d in cube["v_avg"].dims},
        fixed=json.loads(cube.attrs["fixed_parameters_json"]),
        solver=cube_solver(cube),
        medium=cube.attrs["medium"],
        gravity=float(cube.attrs["gravity_m_s2"]),
    )


def transient_bias(cube: xr.Dataset, threshold: float) -> xr.DataArray:
    """1 where the thesis-window average of v or P differs from the settled one by more than ``threshold``.

    The plain relative difference (no floors), beside ``thesis_status`` TRANSIENT, which the kernel sets with the
    floors of the steady-state check (|dv| > transient_rtol (|v| + 1e-3 omega R)); they differ only where v or P
    is near zero.
    """
    both = (cube["status"] == Status.OK) & cube["thesis_status"].isin([Status.OK, Status.TRANSIENT])
    dv = abs(cube["thesis_v_avg"] / cube["v_avg"] - 1)
    dp = abs(cube["thesis_power_avg"] / cube["power_avg"] - 1)
    flag = (both & ((dv > threshold) | (dp > threshold))).astype(np.int8)
    flag.attrs = {
        "long_name": f"thesis-window average differs from the settled average by > {threshold:g} (v or P)",
        "flag_values": np.array([0, 1], dtype=np.int8),
        "flag_meanings": "consistent transient_biased",
    }
    return flag


#: Conditions a cube of one wheel may sweep (:func:`condition_cube`): name -> (units, long_name).
CONDITION_DIMENSIONS = {
    "omega": ("rad s-1", "rotation rate (clockwise)"),
    "mass": ("kg", "wheel mass"),
    "drawbar": ("N", "drawbar force opposing +x"),
    "gravity": ("m s-2", "gravitational acceleration"),
}
#: What the 3D law adds (``mesh=``): the axle's velocity at (v_x, v_x tan a, v_z), the wheel heading along x.
SLIP_ANGLE = ("rad", "side-slip angle of the axle's velocity")


def condition_cube(
    geometry,
    conditions: Conditions,
    solver: SolverSettings,
    grids: dict,
    threads: int = 1,
    progress: bool = False,
    mesh=None,
    medium3d=None,
    whole_periods: bool = False,
) -> xr.Dataset:
    """One wheel, any design, over a grid of conditions: ``grids`` maps names of :data:`CONDITION_DIMENSIONS` to
    1-D arrays (SI; their Cartesian product in C order, one batched :func:`sweep`), the rest from ``conditions``.

    ``mesh`` None runs the 2D law on ``geometry``; a :class:`rftcore.model.mesh.WheelMesh` (the design's, e.g.
    ``mesh.extruded(geometry, width)``) runs each point under the 3D law in ``medium3d``
    (:func:`rftcore.api.rft3d.sweep`; None: :meth:`Medium3D.matched` to ``conditions.medium``), and ``grids`` may
    then hold ``slip_angle`` (rad, :data:`SLIP_ANGLE`; default 0).  ``whole_periods`` (2D law) runs again each
    point that ended ``NO_STEADY_STATE`` over windows of ``solver.periods`` crossings that are not whole periods of
    the wheel, with the window that is (:func:`rftcore.api.simulation.whole_period_crossings`), and adds the
    variable ``periods`` (the crossings per window of each point).

    A Dataset with one dimension per grid of more than one value, in ``grids`` order (a grid of one value sets
    that condition; where none has more, the first grid stays a dimension); every field with units and long
    names (the statuses as CF flags); the other conditions as scalar coordinates (angles also in degrees); the
    design's parameters, the force law, the solver and the medium in the attributes.  Each grid value is checked
    (``Conditions.validate``) before anything runs.
    """
    if not isinstance(geometry, WheelGeometry):  # its design and parameters go into the cube's attributes
        raise TypeError(f"geometry = {geometry!r}: must be a rftcore.WheelGeometry (the design the mesh was made of)")
    if mesh is not None and whole_periods:
        raise ValueError("whole_periods = True: applies under the 2D law (the 3D law averages whole tread periods)")
    allowed = dict(CONDITION_DIMENSIONS, **({"slip_angle": SLIP_ANGLE} if mesh is not None else {}))
    if mesh is not None and medium3d is None:
        medium3d = Medium3D.matched(conditions.medium)
    unknown = [n for n in grids if n not in allowed]
    if unknown or not grids:
        extra = "" if mesh is not None else " (slip_angle: the 3D law's, with mesh=)"
        raise ValueError(f"grids: {unknown or 'none'}: give one or more of {', '.join(allowed)}{extra}")
    names = list(grids)
    axes = [np.asarray(grids[n], dtype=np.float64).ravel() for n in names]
    for name, axis in zip(names, axes):
        if axis.size == 0:
            raise ValueError(f"grids[{name!r}]: no values")
        for value in axis:
            if name == "slip_angle":
                slip_tangent(float(value))
            else:
                replace(conditions, **{name: float(value)}).validate()  # names the field, its value and its range
        if np.any(np.diff(axis) <= 0):  # a cube's coordinate: label slices (sel) need it ordered
            raise ValueError(f"{name} = {axis.tolist()}: a grid must be strictly increasing (grids[{name!r}])")
    single = {n: float(a[0]) for n, a in zip(names, axes) if a.size == 1}
    if len(single) == len(names):  # nothing swept: the first grid stays a dimension of one value
        single.pop(names[0])
    names, axes = [n for n in names if n not in single], [a for n, a in zip(names, axes) if n not in single]
    slip_angle = single.pop("slip_angle", 0.0)  # not a field of Conditions
    conditions = replace(conditions, **single)
    points = [dict(zip(names, map(float, p))) for p in itertools.product(*axes)]
    conds = [replace(conditions, **{n: v for n, v in p.items() if n != "slip_angle"}) for p in points]
    if mesh is None:
        flat = sweep(geometry, conds, solver, threads=threads, progress=progress, as_dataset=True)
        if whole_periods:
            flat = _whole_period_windows(geometry, conds, solver, flat, threads)
    else:
        angles = [p.get("slip_angle", slip_angle) for p in points]
        flat = rft3d.sweep(
            mesh, conds, solver, medium=medium3d, slip_angle=angles, threads=threads, progress=progress, as_dataset=True
        )
    shape = tuple(a.size for a in axes)
    data = {k: (names, v.values.reshape(shape), v.attrs) for k, v in flat.data_vars.items()}
    coords = {}
    for name, axis in zip(names, axes):
        units, long_name = allowed[name]
        coords[name] = (name, axis, {"units": units, "long_name": long_name})
    for name, (units, long_name) in allowed.items():
        if name not in names:
            value = slip_angle if name == "slip_angle" else float(getattr(conditions, name))
            coords[name] = ((), value, {"units": units, "long_name": long_name})
    if "slip_angle" in coords:
        dims, values, attrs = coords["slip_angle"]
        coords["slip_angle_deg"] = (
            dims,
            np.asarray(values) / DEG,
            {"units": "degree", "long_name": f"{attrs['long_name']} (degrees)"},
        )
    coords["tread_width"] = (
        (),
        float(conditions.width if mesh is None else mesh.width),
        {"units": "m", "long_name": "tread width D"},
    )
    cube = xr.Dataset(data, coords=coords)
    cube.attrs.update(
        title=f"RFT sweep of one {geometry.design} wheel over {', '.join(names)}",
        design=geometry.design,
        design_parameters_json=json.dumps(geometry.parameters, sort_keys=True, default=float),
        force_law="rft2d" if mesh is None else "rft3d",
        averaging=solver.averaging,
        solver_json=json.dumps(solver_record(solver), sort_keys=True),
    )
    if mesh is None:
        cube.attrs.update(medium=conditions.medium.name, medium_json=medium_json(conditions.medium))
    else:
        cube.attrs.update(
            title=cube.attrs["title"] + " (3D law)",
            medium=medium3d.name,
            mu_int=medium3d.mu_int,
            mu_surf=medium3d.mu_surf,
            density_kg_m3=medium3d.density,
            lead_ramp=rft3d.DYNAMICS_LEAD_RAMP,
            n_facets=mesh.n_facets,
            outer_radius_m=float(mesh.outer_radius),
        )
    return cube


def _whole_period_windows(geometry, conds, solver, flat: xr.Dataset, threads: int) -> xr.Dataset:
    """``flat`` with its points that failed over windows that are not whole periods run again over whole periods
    (:func:`condition_cube`'s ``whole_periods``), and their windows in ``periods``."""
    widen = {}
    for i in np.flatnonzero(flat["status"].values == Status.NO_STEADY_STATE):
        k = whole_period_crossings(
            geometry, conds[i].omega, solver, int(flat["n_markers"][i]), float(flat["t_reached"][i])
        )
        if k is not None:
            widen.setdefault(k, []).append(int(i))
    periods = np.full(len(conds), solver.periods, dtype=np.int64)
    flat = flat.copy(deep=True)
    for k, points in sorted(widen.items()):
        again = sweep(
            geometry, [conds[i] for i in points], replace(solver, periods=k), threads=threads, as_dataset=True
        )
        for name in flat.data_vars:
            flat[name].values[points] = again[name].values
        periods[points] = k
    flat["periods"] = ("point", periods, {"units": "1", "long_name": "crossings per settled window (whole periods)"})
    return flat


def design_geometry(design: str, parameters: dict):
    """The geometry of one design from its SI parameters (the names of a sweep: ``bend_angle``, ``length``,
    ``segments_per_bar``; ``chi``, ``radius``, ``n_segments``; ``vertex_depth_fraction``, ``height``, ``width``),
    as the sweep cubes build it (cached)."""
    if design not in _GEOMETRY_KEYS:
        raise ValueError(f"design = {design!r}: must be one of {', '.join(_GEOMETRY_KEYS)}")
    missing = [k for k in _GEOMETRY_KEYS[design] if k not in parameters]
    if missing:
        raise ValueError(f"design {design!r}: parameters {missing} missing")
    return _geometry(design, tuple((k, float(parameters[k])) for k in _GEOMETRY_KEYS[design]))
