"""Target ``mass_study``: section 2.1.3, Figs. 2-6 and 2-7 and Table 2.2 (the four-spoke at several masses)."""

from __future__ import annotations

from rftcore import thesis
from rftcore.output.figures.style import figure_files
from rftcore.studies._group_study import run_group_study

FOLDER = "mass_study"
FIGURES = ("fig_2_6_velocity_power_by_mass", "fig_2_7_contours_by_mass")
TABLE = "table_2_2"


def products(config: dict) -> list[str]:
    return [*figure_files(*FIGURES), f"{TABLE}.csv", f"{TABLE}.md"]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Figs. 2-6, 2-7 from the mass x theta x omega cube, and Table 2.2 beside the thesis'."""
    run_group_study(
        config,
        inputs,
        outputs,
        log,
        study=FOLDER,
        products=products(config),
        group="mass",
        figures=FIGURES,
        table=TABLE,
        thesis_table=("Table 2.2", thesis.TABLE_2_2, thesis.TABLE_2_2_OVERALL),
        fixed_label=lambda cube: f"L = {float(cube['length']):g} m",
    )
