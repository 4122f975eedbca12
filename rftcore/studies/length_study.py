"""Target ``length_study``: section 2.1.2, Figs. 2-4 and 2-5 and Table 2.1 (the four-spoke at several lengths)."""

from __future__ import annotations

from rftcore import thesis
from rftcore.output.figures.style import figure_files
from rftcore.studies._group_study import run_group_study

FOLDER = "length_study"
FIGURES = ("fig_2_4_velocity_power_by_length", "fig_2_5_contours_by_length")
TABLE = "table_2_1"


def products(config: dict) -> list[str]:
    return [*figure_files(*FIGURES), f"{TABLE}.csv", f"{TABLE}.md"]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Figs. 2-4, 2-5 from the length x theta x omega cube, and Table 2.1 beside the thesis'."""
    run_group_study(
        config,
        inputs,
        outputs,
        log,
        study=FOLDER,
        products=products(config),
        group="length",
        figures=FIGURES,
        table=TABLE,
        thesis_table=("Table 2.1", thesis.TABLE_2_1, thesis.TABLE_2_1_OVERALL),
        fixed_label=lambda cube: f"m = {float(cube['mass']):g} kg",
    )
