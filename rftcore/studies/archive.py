"""Target ``archive``: cubes, tables, figures, the resolved config, package versions and a SHA-256 manifest in one
deterministic tar.gz (``rft verify-archive FILE`` checks it)."""

from __future__ import annotations

from pathlib import Path

from rftcore import __version__
from rftcore.output.archive import archive_name, write_archive

FOLDER = "archive"


def products(config: dict) -> list[str]:
    return [archive_name(config, __version__)]


def run(config: dict, inputs, outputs, threads: int = 1, log=None):
    """Pack the products in ``inputs`` (every study's and the report's) from the results root (the folder above
    this target's own) into ``outputs[0]``."""
    out = Path(outputs[0])
    write_archive(out.parent.parent, out, config, log=log, only=inputs)
