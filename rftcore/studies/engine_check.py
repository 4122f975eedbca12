"""Engine check: thesis Table 2.4 from the Mars and Earth wheels of Table 2.3, in both averaging modes.

The numbers are :func:`rftcore.analysis.engine_tables.table_2_4_rows`, the same
recipe as the scaling study's Table 2.4 (its thesis-settings rows at A = 2.644).
"""

from __future__ import annotations

from pathlib import Path

from rftcore.analysis.engine_tables import table_2_4_rows
from rftcore.output.files import write_log, write_table

FOLDER = "engine"


def products(config: dict) -> list[str]:
    """Table 2.4 as CSV (full precision) and Markdown."""
    return ["table_2_4.csv", "table_2_4.md"]


def run(config: dict, inputs: list, outputs: list, threads: int = 1, log=None):
    """Write Table 2.4 (ours beside the thesis'); the Markdown table also goes to ``log``."""
    csv_path, md_path = outputs
    write_table(table_2_4_rows(threads=threads), csv_path, md_path)
    write_log(log, Path(md_path).read_text())
