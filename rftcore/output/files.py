"""File output that never leaves half-written results."""

from __future__ import annotations

import csv
import io
import math
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np

_UMASK = os.umask(0)
os.umask(_UMASK)


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it into place only if the block succeeds."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, 0o666 & ~_UMASK)  # mkstemp makes 0600; results should read like any other file
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(path, text: str):
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_log(path, text: str):
    """Write a rule's log (nothing when ``path`` is None)."""
    if path is not None:
        write_text(path, text)


def format_value(value, spec: str = ".6g", nan: str = "nan") -> str:
    """A table cell: a float by ``spec`` (NaN and None as ``nan``), anything else by ``str``."""
    if value is None or (isinstance(value, (float, np.floating)) and math.isnan(value)):
        return nan
    if isinstance(value, (float, np.floating)):
        return format(float(value), spec)
    return str(value)


def markdown_table(columns, rows, spec: str = ".6g", nan: str = "nan") -> list[str]:
    """The lines of a Markdown table: header cells, then rows of cells.

    Strings are written as given, numbers by :func:`format_value`.
    """
    cells = [[c if isinstance(c, str) else format_value(c, spec, nan) for c in row] for row in rows]
    return ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)] + [
        "| " + " | ".join(r) + " |" for r in cells
    ]


def csv_text(columns, rows: list[dict]) -> str:
    """Dict rows as CSV text, full precision (Python's repr of floats)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(columns), lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    writer.writerows(rows)
    return buf.getvalue()


def write_table(rows: list[dict], csv_path=None, md_path=None, fmt: str = ".6g"):
    """Write dict rows (same keys) as CSV (full precision) and/or a Markdown table (``fmt`` for floats)."""
    if not rows:
        raise ValueError("write_table: no rows")
    columns = list(rows[0])
    if csv_path is not None:
        write_text(csv_path, csv_text(columns, rows))
    if md_path is not None:
        lines = markdown_table(columns, [[r[c] for c in columns] for r in rows], spec=fmt, nan="")  # NaN -> empty cell
        write_text(md_path, "\n".join(lines) + "\n")


def read_csv(path) -> list[dict]:
    """The rows of a CSV table this project wrote (``#`` comment lines skipped), as dicts of strings."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))
