"""The scorecard sets each thesis number beside ours with a tolerance; the report embeds figures and tables."""

from pathlib import Path

import pytest
from test_config import SCHEMA

from rftcore.analysis.scorecard import scorecard_rows
from rftcore.config import validate_config
from rftcore.output.figures.style import new_figure, save_figure
from rftcore.output.files import read_csv, write_table
from rftcore.output.report import markdown_to_html, write_report
from rftcore.thesis import TABLE_2_1

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture()
def results(tmp_path):
    """A results folder with a Table 2.1 where one row is off by more than the 5 deg grid."""
    rows = []
    for length, (v, p) in TABLE_2_1.items():
        rows.append(
            {
                "averaging": "thesis",
                "length_m": length,
                "max_velocity_deg": v + 1.0,
                "max_power_deg": p + (7.5 if length == 0.35 else -2.0),
            }
        )
    rows.append({"averaging": "thesis", "length_m": "overall", "max_velocity_deg": 161.0, "max_power_deg": 230.0})
    rows.append({"averaging": "exact", "length_m": 0.25, "max_velocity_deg": 0.0, "max_power_deg": 0.0})
    write_table(rows, tmp_path / "length_study/table_2_1.csv", tmp_path / "length_study/table_2_1.md")
    fig, ax = new_figure()
    ax[0, 0].plot([0, 1], [0, 1])
    save_figure(fig, tmp_path / "length_study/fig_2_4_velocity_power_by_length")
    return tmp_path


def test_scorecard_marks_only_rows_beyond_the_grid(results):
    tables = {"length_study/table_2_1.csv": read_csv(results / "length_study/table_2_1.csv")}
    rows = scorecard_rows(tables, validate_config({}, SCHEMA))
    assert len(rows) == 2 * (len(TABLE_2_1) + 1)  # exact-mode rows are not the thesis' numbers
    marked = [r["quantity"] for r in rows if r["agrees"] == "NO"]
    assert marked == ["Table 2.1 0.35: max-power angle"]
    first = rows[0]
    assert first["thesis"] == 158.91 and first["ours"] == pytest.approx(159.91) and first["tolerance"] == 5.0


def test_report_is_self_contained(results, tmp_path):
    config = validate_config({}, SCHEMA)
    out = tmp_path / "report.html"
    tables = {"length_study/table_2_1.csv": read_csv(results / "length_study/table_2_1.csv")}
    files = sorted(p for p in results.rglob("*") if p.is_file())
    write_report(files, config, out, ROOT / "workflow/report/front_page.md", scorecard_rows(tables, config), "abc")
    text = out.read_text()
    assert text.count("data:image/png;base64,") == 1 and "src='http" not in text and "<link" not in text
    assert "Table 2.1" in text and "class=bad" in text and "abc" in text


def test_markdown_tables_lists_and_headings():
    text = markdown_to_html("# Title\n\n- one\n  continued\n- two\n\n| a | b |\n|---|---|\n| 1 | <x> |\n")
    assert "<h2>Title</h2>" in text and "<li>one continued</li><li>two</li>" in text
    assert "<td>&lt;x&gt;</td>" in text
