"""Workflow target ``convergence`` (issue 17; thesis section 2.5's open question): do v and P change as the
segments get smaller and the tolerances tighter?  And does any of Table 2.1's L = 0.25 m optimum angles move by a
grid cell with 2x and 4x the segments?

Config section (``config["convergence"]``, every key in ``workflow/schemas/config.schema.yaml``)::

    convergence:
      segments_per_bar: [5, 10, 20, 45, 90, 180]        # at reference_rtol
      rtol: [1.0e-3, ..., 1.0e-8]                       # at thesis_segments
      reference_rtol: 1.0e-8
      atol_per_rtol: 1.0e-3                             # A.1: 1e-7 / 1e-4
      thesis_segments: 45                               # A.1
      thesis_rtol: 1.0e-4                               # A.1
      table_2_1_factors: [2, 4]
      wheels: [{name, wheel: {design, ...}, omega, mass, tread_width, gravity, drawbar, contact_smoothing}]

The 1x Table 2.1 cube is the length study's (input); the 2x and 4x cubes are run here over the RFT validity range
(``length_study.validity_deg``), where the table's optima are taken.  See docs/convergence.md.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from rftcore.analysis.convergence import optimum_moves, run_sweeps, summary_rows, table_2_1_cube
from rftcore.analysis.optima import max_angle_rows
from rftcore.api.cubes import cube_solver
from rftcore.config import grid
from rftcore.model.units import DEG
from rftcore.output.figures.convergence import convergence_figure
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.output.netcdf import provenance, write_netcdf
from rftcore.studies import output_paths

FOLDER = "convergence"
FIGURE = "convergence"


def products(config: dict) -> list[str]:
    """The sweeps, the Table 2.1 cubes, the summary and Table 2.1 tables, the figure."""
    return [
        "convergence.nc",
        "table_2_1_segments.nc",
        "summary.csv",
        "summary.md",
        "table_2_1_segments.csv",
        "table_2_1_segments.md",
        "optimum_moves.csv",
        "optimum_moves.md",
        *figure_files(FIGURE),
    ]


def _table_2_1_cubes(section: dict, length_cube: xr.Dataset, threads: int) -> dict:
    """{factor: cube (bend_angle, omega)} of the L = table_2_1_length row: 1x is the length study's own cube."""
    theta = grid(section["table_2_1_bend_angle_deg"]) * DEG
    length = float(section["table_2_1_length"])
    base = length_cube.sel(length=length, method="nearest")
    keep = [int(np.argmin(np.abs(base["bend_angle"].values - t))) for t in theta]
    missing = [round(t / DEG, 6) for t, k in zip(theta, keep) if abs(base["bend_angle"].values[k] - t) > 1e-9]
    if missing or abs(float(base["length"]) - length) > 1e-12:
        raise ValueError(
            f"convergence.table_2_1_bend_angle_deg / table_2_1_length: the length study's cube has no L = {length:g} m"
            f" or no bend angles {missing} deg (take them from length_study.bend_angle_deg)"
        )
    cubes = {1: base.isel(bend_angle=keep).assign_coords(bend_angle=theta)}
    for factor in section["table_2_1_factors"]:
        cubes[int(factor)] = table_2_1_cube(length_cube, length, theta, int(factor), threads)
    return cubes


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """The sweeps and the Table 2.1 row recomputed; ``inputs[0]`` is ``results/length_study/cube.nc``."""
    section = config[FOLDER]
    path = output_paths(products(config), outputs)
    length_cube = xr.load_dataset(inputs[0])
    solver = cube_solver(length_cube)  # the config's solver section, as the sweeps ran it
    sweeps = run_sweeps(section, solver, config["medium"], float(config["gravity"]), threads)
    write_netcdf(sweeps, path["convergence.nc"], provenance(config))
    rows = summary_rows(sweeps)
    write_table(rows, path["summary.csv"], path["summary.md"], fmt=".3g")
    convergence_figure(sweeps, path[f"{FIGURE}.png"])

    cubes = _table_2_1_cubes(section, length_cube, threads)
    keep = ["v_avg", "power_avg", "thesis_v_avg", "thesis_power_avg", "status", "thesis_status"]
    factors = sorted(cubes)
    stacked = xr.concat(
        [cubes[f][keep].drop_vars([c for c in cubes[f].coords if c not in ("bend_angle", "omega")]) for f in factors],
        dim=xr.DataArray(factors, dims="segments_factor", attrs={"units": "1", "long_name": "segments per bar / 45"}),
    )
    stacked["bend_angle"].attrs.update(units="rad", long_name="spoke bend angle theta")
    stacked["omega"].attrs.update(units="rad s-1", long_name="rotation rate (clockwise)")
    write_netcdf(stacked, path["table_2_1_segments.nc"], provenance(config))
    validity = config["length_study"]["validity_deg"]
    table = max_angle_rows(stacked, "segments_factor", validity)
    write_table(table, path["table_2_1_segments.csv"], path["table_2_1_segments.md"], fmt=".2f")
    moves = optimum_moves(cubes, (validity[0] * DEG, validity[1] * DEG))
    write_table(moves, path["optimum_moves.csv"], path["optimum_moves.md"], fmt=".3g")
    write_log(log, path["summary.md"].read_text() + "\n" + path["table_2_1_segments.md"].read_text()
              + "\n" + path["optimum_moves.md"].read_text())  # fmt: skip
    return path
