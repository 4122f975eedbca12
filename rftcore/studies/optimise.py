"""Target ``optimise`` (issue 20): the optimiser against the thesis' grids, and Pareto fronts (docs/design.md).

From the ``four_spoke`` and ``length_study`` cubes (inputs, in that order): at each of ``optimise.omegas`` the
best bend angle in at most ``angle_budget`` simulations against the best of the cube's grid angles; at
``plane_omega`` the best (angle, length) in at most ``plane_budget`` simulations against the best of the length
study's grid; at ``pareto_omega`` the Pareto fronts of v against P and against cost of transport (NSGA-II),
each point checked against every grid point of the four-spoke cube at that omega.  Every search runs at its
cube's own conditions and solver settings (:func:`rftcore.api.cubes.cube_spec`).

Config section (``config["optimise"]``; keys and defaults in ``workflow/schemas/config.schema.yaml``)::

    optimise:
      omegas: [3.0, 5.2, 7.4]
      angle_budget: 20
      plane_omega: 5.2
      plane_budget: 60
      pareto_omega: 5.2
      population: 20
      generations: 10
      seed: 2015
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rftcore.analysis.design_optimisation import (
    OBJECTIVES,
    dominated_by,
    non_dominated,
    optimise,
    pareto_front,
)
from rftcore.analysis.design_optimisation import spec_problem as problem_of
from rftcore.api.cubes import cube_spec
from rftcore.model.status import Status
from rftcore.model.units import DEG
from rftcore.output.figures.design import pareto_figure, search_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "optimise"
FIGURES = ("fig_pareto_fronts", "fig_searches")
PARETO_OBJECTIVES = ("power", "cost_of_transport")  # each against v


def products(config: dict) -> list[str]:
    return ["must_show.csv", "must_show.md", "pareto.nc", "searches.nc", *figure_files(*FIGURES)]


def _at_omega(cube: xr.Dataset, omega: float) -> xr.Dataset:
    """The cube's slice at ``omega`` (one of its grid values, to 1e-9 rad/s)."""
    values = cube["omega"].values
    i = int(np.argmin(np.abs(values - omega)))
    if abs(values[i] - omega) > 1e-9:
        raise ValueError(f"optimise: omega = {omega!r} rad/s is not a grid value of {cube.attrs['study']}: {values}")
    return cube.isel(omega=i)


def _grid_best(one: xr.Dataset) -> tuple[float, dict, int]:
    """The best ok grid point of a slice: v, its design (SI), the number of grid points."""
    v = one["v_avg"].where(one["status"] == Status.OK)
    if not np.isfinite(v.values).any():
        return float("nan"), {}, int(v.size)
    flat = int(np.nanargmax(v.values))
    index = np.unravel_index(flat, v.shape)
    design = {d: float(one[d].values[i]) for d, i in zip(v.dims, index)}
    return float(v.values[index]), design, int(v.size)


def _row(case, omega, budget, grid_v, grid_design, found):
    fmt = lambda d: ", ".join(f"{k} {v / DEG:.2f} deg" if k == "bend_angle" else f"{k} {v:.4g} m" for k, v in d.items())
    return {
        "case": case,
        "omega_rad_s": omega,
        "grid_points": grid_design.pop("_n"),
        "grid_best_v_m_s": grid_v,
        "grid_best_design": fmt(grid_design),
        "found_v_m_s": found.value,
        "found_design": fmt(found.x) if found.x else "none feasible",
        "simulations": found.n_evaluations,
        "infeasible": found.n_infeasible,
        "budget": budget,
        "found_at_least_grid_best": bool(found.value >= grid_v),
        "gain_percent": 100.0 * (found.value / grid_v - 1.0),
    }


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """The must-show table, the searches' histories, the Pareto fronts and their figures."""
    section = config[FOLDER]
    path = output_paths(products(config), outputs)
    four, plane = xr.load_dataset(inputs[0]), xr.load_dataset(inputs[1])
    four_spec, plane_spec = cube_spec(four), cube_spec(plane)
    theta = (float(four["bend_angle"].min()), float(four["bend_angle"].max()))
    rows, histories, searches = [], [], []
    for omega in section["omegas"]:
        one = _at_omega(four, omega)
        grid_v, design, n = _grid_best(one)
        found = optimise(problem_of(four_spec, {"bend_angle": theta}, omega=omega), "v", int(section["angle_budget"]))
        rows.append(
            _row(
                f"four_spoke angle, omega {omega:g}", omega, section["angle_budget"], grid_v, {**design, "_n": n}, found
            )
        )
        histories.append(found.history.drop_vars(["stage", "status"]).expand_dims(search=[rows[-1]["case"]]))
        searches.append({"values": found.history["v_avg"].values, "grid_best": grid_v, "label": rows[-1]["case"]})
    omega = float(section["plane_omega"])
    one = _at_omega(plane, omega)
    grid_v, design, n = _grid_best(one)
    lengths = (float(plane["length"].min()), float(plane["length"].max()))
    bounds = {"bend_angle": (float(plane["bend_angle"].min()), float(plane["bend_angle"].max())), "length": lengths}
    found = optimise(problem_of(plane_spec, bounds, omega=omega), "v", int(section["plane_budget"]))
    rows.append(
        _row(
            f"length_study (angle, length), omega {omega:g}",
            omega,
            section["plane_budget"],
            grid_v,
            {**design, "_n": n},
            found,
        )
    )
    histories.append(found.history.drop_vars(["stage", "status"]).expand_dims(search=[rows[-1]["case"]]))
    searches.append({"values": found.history["v_avg"].values, "grid_best": grid_v, "label": rows[-1]["case"]})

    omega = float(section["pareto_omega"])
    one = _at_omega(four, omega)
    problem = problem_of(four_spec, {"bend_angle": theta}, omega=omega)
    fronts, panels = [], []
    for second in PARETO_OBJECTIVES:
        front = pareto_front(
            problem,
            ("v", second),
            int(section["population"]),
            int(section["generations"]),
            seed=int(section["seed"]),
        )
        name = OBJECTIVES[second][0]
        ok = (one["status"] == Status.OK).values & np.isfinite(one[name].values)
        grid_f = np.column_stack([-one["v_avg"].values[ok], one[name].values[ok]])
        front_f = np.column_stack([-front["v_avg"].values, front[name].values])
        dominated = int(dominated_by(front_f, grid_f).sum())
        noise = int(dominated_by(front_f, grid_f, four_spec.solver.steady_rtol).sum())
        grid_front = int(non_dominated(grid_f).sum())
        rows.append(
            {
                "case": f"Pareto v vs {second}, omega {omega:g}",
                "omega_rad_s": omega,
                "grid_points": int(ok.sum()),
                "grid_best_v_m_s": float(-grid_f[:, 0].min()),
                "grid_best_design": f"{grid_front} grid points non-dominated among the grid",
                "found_v_m_s": float(front["v_avg"].max()),
                "found_design": f"{front.sizes['front']} front points, {dominated} dominated by a grid point, "
                f"{noise} beyond the steady-state tolerance {four_spec.solver.steady_rtol:g}",
                "simulations": int(front.attrs["n_evaluations"]),
                "infeasible": int(front.attrs["n_infeasible"]),
                "budget": "NSGA-II + 2 x 20 + polish",
                "found_at_least_grid_best": noise == 0,
                "gain_percent": 100.0 * (float(front["v_avg"].max()) / float(-grid_f[:, 0].min()) - 1.0),
            }
        )
        fronts.append(front)
        units = OBJECTIVES[second][2]
        panels.append(
            {
                "x": front["v_avg"].values,
                "y": front[name].values,
                "grid_x": -grid_f[:, 0],
                "grid_y": grid_f[:, 1],
                "xlabel": "v (m/s)",
                "ylabel": f"{OBJECTIVES[second][3]} ({units})",
                "label": f"Pareto front (NSGA-II, {front.attrs['n_evaluations']} simulations)",
            }
        )
    write_table(rows, path["must_show.csv"], path["must_show.md"], fmt=".6g")
    attrs = provenance(section)
    pareto = xr.Dataset(
        {
            f"{var}_{second}": (f"front_{second}", f[var].values, f[var].attrs)
            for second, f in zip(PARETO_OBJECTIVES, fronts)
            for var in f.data_vars
        },
        attrs={f"algorithm_{s}": f.attrs["algorithm"] for s, f in zip(PARETO_OBJECTIVES, fronts)},
    )
    write_netcdf(pareto, path["pareto.nc"], attrs)
    history = xr.concat(histories, dim="search", join="outer")
    history["search"].attrs["long_name"] = "search case (rows of must_show)"
    write_netcdf(history, path["searches.nc"], attrs)
    outdir = path["must_show.md"].parent
    pareto_figure(
        panels, outdir / FIGURES[0], title=f"four-spoke at omega {omega:g} rad/s: Pareto fronts over the grid"
    )
    search_figure(searches, outdir / FIGURES[1], title="optimiser against the thesis' grids")
    write_log(log, path["must_show.md"].read_text())
    return path
