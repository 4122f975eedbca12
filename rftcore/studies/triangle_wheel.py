"""Target ``triangle_wheel``: section 2.4.3, Figs. 2-22 to 2-24 and the vertex depths of the optima."""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from rftcore import thesis
from rftcore.analysis.optima import MODE_VARIABLES, per_omega_rows, status_columns
from rftcore.analysis.readings import triangle_wheel_reading_rows
from rftcore.api.cubes import cube_spec
from rftcore.output.figures.contours import contour_study_figures
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.studies import output_paths

FOLDER = "triangle_wheel"
FIGURES = ("fig_2_22_velocity", "fig_2_23_power", "fig_2_24_velocity_power")
X = "vertex_depth_fraction"


def products(config: dict) -> list[str]:
    return [
        *figure_files(*FIGURES),
        "optima_per_omega.csv",
        "optima_per_omega.md",
        "summary.csv",
        "summary.md",
        "readings.csv",
        "readings.md",
    ]


def summary_rows(cube: xr.Dataset, rows: list[dict]) -> list[dict]:
    """Per mode: the vertex depths (m) of minimum velocity and maximum power, averaged over omega."""
    height = float(cube["height"])
    summary = []
    for mode in MODE_VARIABLES:
        mode_rows = [r for r in rows if r["averaging"] == mode]
        v_depth = height * np.nanmean([r[f"min_velocity_{X}"] for r in mode_rows])
        p_depth = height * np.nanmean([r[f"max_power_{X}"] for r in mode_rows])
        step = height * float(np.diff(cube[X].values[:2])[0]) if cube.sizes[X] > 1 else math.nan
        summary.append(
            {
                "averaging": mode,
                "min_velocity_depth_m": v_depth,
                "thesis_min_velocity_depth_m": thesis.TRIANGLE_WHEEL_MIN_VELOCITY_DEPTH,
                "max_power_depth_m": p_depth,
                "thesis_max_power_depth_m": thesis.TRIANGLE_WHEEL_MAX_POWER_DEPTH,
                "depth_grid_step_m": step,
                **status_columns(cube),
            }
        )
    return summary


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Figs. 2-22 to 2-24 from the depth x omega cube, the extrema per omega and the summary."""
    path = output_paths(products(config), outputs)
    outdir = path["summary.md"].parent
    cube = xr.load_dataset(inputs[0])
    title = (
        f"triangle wheel, H = {float(cube['height']):g} m, width {cube_spec(cube).fixed['width']} m, "
        f"m = {float(cube['mass']):g} kg (thesis average)"
    )
    contour_study_figures(cube, outdir, X, FIGURES, title)
    rows = per_omega_rows(cube, X)
    write_table(rows, path["optima_per_omega.csv"], path["optima_per_omega.md"], fmt=".4g")
    write_table(summary_rows(cube, rows), path["summary.csv"], path["summary.md"], fmt=".4g")
    # issue 21's readings of the marked depths (docs/studies.md, "Readings"): two small variant sweeps
    write_table(triangle_wheel_reading_rows(cube, threads), path["readings.csv"], path["readings.md"], fmt=".4g")
    write_log(log, path["summary.md"].read_text() + path["readings.md"].read_text())
