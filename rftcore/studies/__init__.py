"""Workflow targets: one module per target, each with the same three names.

- ``FOLDER``: the folder under the results root that holds the target's products.
- ``products(config) -> list[str]``: the file names it writes, relative to that
  folder, under a validated config.  This is the one statement of them: the
  workflow's rule outputs are built from it.
- ``run(config, inputs, outputs, threads=1, log=None)``: compute and write.
  ``config`` is the validated config (:func:`rftcore.config.validate_config`),
  ``inputs`` and ``outputs`` the paths the rule declares (outputs in the order
  of ``products``), ``threads`` the cores it may use, ``log`` a path or None.

A study composes the layers below it (api, analysis, output) and never
imports another study.  Two modules here are not targets:
:mod:`rftcore.studies.sweep_cubes` runs and merges the chunks of every sweep
cube, and :mod:`rftcore.studies._group_study` is what the length and mass
studies share.
"""

from __future__ import annotations

import importlib
import shutil
from pathlib import Path

from rftcore.output.netcdf import git_revision

#: Every target with a study module, in the order of the report.
STUDIES = (
    "engine_check",
    "stress_maps",
    "four_spoke",
    "length_study",
    "mass_study",
    "superball",
    "scaling",
    "triangle_pulled",
    "triangle_wheel",
    "experiments",
    "animations",
    "slip_curves",
    "rft3d",
    "convergence",
    "optimise",
    "design_map",
    "uncertainty",
    "media",
    "rate_effects",
    "wheel_sweeps",
    "report",
    "archive",
)


def study(name: str):
    """The module of one target (imported on first use)."""
    if name not in STUDIES:
        raise ValueError(f"study = {name!r}: must be one of {', '.join(STUDIES)}")
    return importlib.import_module(f"rftcore.studies.{name}")


def products(name: str, config: dict, root: str = "results") -> list[str]:
    """The paths a target writes under ``root`` for this config."""
    module = study(name)
    return [f"{root}/{module.FOLDER}/{p}" for p in module.products(config)]


def revision() -> str:
    """The git revision of this checkout (``-dirty`` when modified), as stamped into every cube."""
    return git_revision()


def config_problems(config: dict) -> list[str]:
    """What the schema cannot check and a study would find only inside its job, one line each: every wheel the
    config names is built (a formula that does not parse, an outline file missing or self-intersecting, a design
    without one of its parameters, a size beyond ``MAX_WHEEL_SIZE``: typed in mm), and MP4 animations without
    ffmpeg.  The workflow refuses a config with any, before any job."""
    from rftcore.config import config_key
    from rftcore.model.outlines import design_geometry
    from rftcore.model.validation import check_wheel_size

    entries = {
        "wheel_sweeps": ("sweeps", "wheel"),
        "slip_curves": ("designs", None),
        "convergence": ("wheels", "wheel"),
    }
    problems = []
    for section, (key, field) in entries.items():
        for i, entry in enumerate(config.get(section, {}).get(key, [])):
            name = config_key((section, key, i))
            where = name + (f".{field}" if field else "")
            try:
                geometry = design_geometry(entry[field] if field else entry, where)
                check_wheel_size(f"{where}: the wheel's outer radius", geometry.outer_radius)
                check_wheel_size(f"{name}.tread_width", entry.get("tread_width", 0.0))
            except (ValueError, TypeError, OSError) as exc:  # an outline file's errors too (OutlineError, unreadable)
                problems.append(str(exc) if name in str(exc) else f"{where}: {exc}")
    if config.get("animations", {}).get("mp4", False) and shutil.which("ffmpeg") is None:
        problems.append("animations.mp4 = True: MP4 twins need ffmpeg on PATH, and there is none (the GIFs do not)")
    return problems


def section_record(config: dict, name: str) -> dict:
    """What a section's products record as their config (:func:`rftcore.output.netcdf.provenance`): the section,
    with the run's medium and gravity, which such a study reads beside it."""
    return {**config[name], "medium": config["medium"], "gravity": config["gravity"]}


def code_digest() -> str:
    """SHA-256 (16 hex digits) of what the results are computed from besides the config: the package's sources and
    the data files shipped with it (experiment tables, media, wheels).  The workflow's params carry it, so that a
    code change reruns what it affects while an edit of the config file, the docs or the tests does not (the git
    revision, ``-dirty`` after any edit, reran everything)."""
    import hashlib

    root = Path(__file__).resolve().parents[2]
    digest = hashlib.sha256()
    files = sorted((root / "rftcore").rglob("*.py")) + sorted(p for p in (root / "data").rglob("*") if p.is_file())
    for path in files:
        digest.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()[:16]


def output_paths(names: list[str], outputs) -> dict:
    """``{product name: Path}`` from a study's ``products(config)`` and the rule's outputs (in that order)."""
    outputs = [Path(p) for p in outputs]
    if [p.name for p in outputs] != [Path(n).name for n in names]:
        raise ValueError(f"outputs {[str(p) for p in outputs]} do not match the products {names}")
    return dict(zip(names, outputs))
