"""Target ``report``: the scorecard of every number the thesis states, and the self-contained HTML report.

The rule's inputs are every study's products followed by the front page (Markdown, last): the report reads
those and nothing else under ``results/``.
"""

from __future__ import annotations

from pathlib import Path

from rftcore.analysis.scorecard import scorecard_rows
from rftcore.output.files import read_csv, write_log, write_table
from rftcore.output.netcdf import git_revision
from rftcore.output.report import write_report

FOLDER = "report"


def products(config: dict) -> list[str]:
    return ["report.html", "scorecard.csv", "scorecard.md"]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Scorecard (CSV, Markdown) from the studies' CSV tables, then the HTML report that embeds it."""
    *study_files, front_page = inputs
    html_path, csv_path, md_path = outputs
    tables = {f"{Path(p).parent.name}/{Path(p).name}": read_csv(p) for p in study_files if str(p).endswith(".csv")}
    rows = scorecard_rows(tables, config)
    if not rows:
        raise ValueError("report: none of its inputs is a study table the scorecard reads; run the studies first")
    write_table(rows, csv_path, md_path, fmt=".5g")
    write_report(study_files, config, html_path, front_page, rows, git_revision())
    write_log(log, Path(md_path).read_text())
