"""Target ``superball``: section 2.2.1, Figs. 2-10 to 2-12 and the chi of minimum velocity and maximum power."""

from __future__ import annotations

import xarray as xr

from rftcore import thesis
from rftcore.analysis.optima import MODE_VARIABLES, per_omega_rows, status_columns
from rftcore.output.figures.contours import contour_study_figures
from rftcore.output.figures.style import figure_files
from rftcore.output.files import write_log, write_table
from rftcore.studies import output_paths

FOLDER = "superball"
FIGURES = ("fig_2_10_velocity", "fig_2_11_power", "fig_2_12_velocity_power")


def products(config: dict) -> list[str]:
    return [*figure_files(*FIGURES), "optima_per_omega.csv", "optima_per_omega.md", "summary.csv", "summary.md"]


def summary_rows(cube: xr.Dataset, rows: list[dict]) -> list[dict]:
    """The chi of minimum velocity and maximum power at the lowest and highest omega, beside the thesis'."""
    status = status_columns(cube)
    summary = []
    for mode in MODE_VARIABLES:
        mode_rows = [r for r in rows if r["averaging"] == mode]
        for label, ref, pick in (
            ("high omega", thesis.SUPERBALL_HIGH_OMEGA, mode_rows[-1]),
            ("low omega", thesis.SUPERBALL_LOW_OMEGA, mode_rows[0]),
        ):
            summary.append(
                {
                    "averaging": mode,
                    "case": f"{label} ({pick['omega_rad_s']:g} rad/s)",
                    "min_velocity_chi": pick["min_velocity_chi"],
                    "thesis_min_velocity_chi": ref["min_velocity_chi"],
                    "max_power_chi": pick["max_power_chi"],
                    "thesis_max_power_chi": ref["max_power_chi"],
                    **status,
                }
            )
    return summary


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Figs. 2-10 to 2-12 from the chi x omega cube, the extrema per omega and the summary."""
    path = output_paths(products(config), outputs)
    outdir = path["summary.md"].parent
    cube = xr.load_dataset(inputs[0])
    title = f"superball, R = {float(cube['radius']):g} m, m = {float(cube['mass']):g} kg (thesis average)"
    contour_study_figures(cube, outdir, "chi", FIGURES, title)
    rows = per_omega_rows(cube, "chi")
    write_table(rows, path["optima_per_omega.csv"], path["optima_per_omega.md"], fmt=".4g")
    write_table(summary_rows(cube, rows), path["summary.csv"], path["summary.md"], fmt=".3g")
    write_log(log, path["summary.md"].read_text())
