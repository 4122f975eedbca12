"""The sweep rules' library: a study section of the config as a :class:`~rftcore.api.cubes.SweepSpec`, its chunks
run and written, and the chunks merged into ``results/<study>/cube.nc``.

Not a study itself: the rules ``warm_numba_cache``, ``sweep_chunk`` and ``sweep_cube`` call it for every sweep
study (``rftcore.config.STUDY_DESIGNS``); the study modules read the cubes it writes.
"""

from __future__ import annotations

import json
import math
import sys
import time

import numba
import xarray as xr

from rftcore import __version__
from rftcore.api.cubes import DESIGN_DIMENSIONS, DIMENSIONS, SweepSpec, merge_chunks, run_chunk, solver_record
from rftcore.api.settings import Conditions, SolverSettings, solver_from_config
from rftcore.api.simulation import sweep
from rftcore.config import STUDY_DESIGNS, grid
from rftcore.model.geometry import four_spoke, superball
from rftcore.model.status import status_counts, status_summary
from rftcore.output.files import atomic_path, write_log
from rftcore.output.netcdf import provenance, write_netcdf


def solver_settings(solver_config: dict) -> SolverSettings:
    """SolverSettings from the config's ``solver`` section (:func:`rftcore.api.settings.solver_from_config`)."""
    return solver_from_config(solver_config)


def sweep_spec(study: str, config: dict) -> SweepSpec:
    """The sweep of one study section of a validated config."""
    if study not in STUDY_DESIGNS:
        raise ValueError(f"study = {study!r}: must be one of {sorted(STUDY_DESIGNS)}")
    section = config[study]
    design = STUDY_DESIGNS[study]
    dims, fixed = {}, {}
    for name in DESIGN_DIMENSIONS[design]:
        key, factor, _, _ = DIMENSIONS[name]
        value = section[key]
        if isinstance(value, (int, float)):
            fixed[name] = float(value) * factor
        else:
            dims[name] = grid(value) * factor
    for key in ("tread_width", "drawbar", "segments_per_bar", "n_segments", "contact_smoothing", "width"):
        if key in section:
            fixed[key] = section[key]
    solver = solver_settings(config["solver"])
    if "contact_smoothing" in section:
        solver = SolverSettings(
            **{**solver.__dict__, "contact_smoothing": float(section["contact_smoothing"])}
        ).validate()
    return SweepSpec(
        study=study,
        design=design,
        dims=dims,
        fixed=fixed,
        solver=solver,
        medium=config["medium"],
        gravity=float(config["gravity"]),
        transient_flag=float(config["solver"]["transient_flag"]),
        section=section,
    )


def points_json(study: str, config: dict) -> str:
    """What the numbers of a study's points depend on, as canonical JSON: the design, the grids and fixed values
    (SI), the solver settings, medium and gravity.  Keys a study reads only afterwards (``validity_deg``,
    ``tangency_threshold``) are not in it, so the sweep rules rerun a study's chunks only when this changes."""
    spec = sweep_spec(study, config)
    record = {
        "design": spec.design,
        "dims": {name: values.tolist() for name, values in spec.dims.items()},
        "fixed": spec.fixed,
        "solver": solver_record(spec.solver),
        "medium": spec.medium,
        "gravity": spec.gravity,
    }
    return json.dumps(record, sort_keys=True)


def write_chunk(spec: SweepSpec, start: int, stop: int, path, threads: int = 1, log=None):
    """Run one chunk and write it; one summary line (points, statuses, time) to ``log``."""
    t0 = time.perf_counter()
    ds = run_chunk(spec, start, stop, threads=threads)
    ds.attrs.update(study=spec.study, first_point=start, last_point=stop - 1, rftcore_version=__version__)
    write_netcdf(ds, path)
    line = (
        f"{spec.study}: points {start}..{stop - 1} in {time.perf_counter() - t0:.1f} s on {threads} thread(s); "
        + status_summary(ds["status"].values)
    )
    if log:
        with atomic_path(log) as tmp:
            tmp.write_text(line + "\n")
    print(line, file=sys.stderr)


def chunk_count(study: str, config: dict) -> int:
    """How many chunk files (of ``config['chunk_size']`` points) a study's sweep is split into."""
    return len(sweep_spec(study, config).chunks(config["chunk_size"]))


def write_study_chunk(study: str, config: dict, index: int, path, threads: int = 1, log=None):
    """Chunk number ``index`` of a study's sweep (chunks of ``config['chunk_size']`` points), written to ``path``."""
    spec = sweep_spec(study, config)
    start, stop = spec.chunks(config["chunk_size"])[index]
    write_chunk(spec, start, stop, path, threads=threads, log=log)


def write_cube(study: str, config: dict, chunk_paths, out_path, log=None, git_rev: str | None = None):
    """Merge a study's chunk files into its cube with provenance; the status counts go to ``log``."""
    spec = sweep_spec(study, config)
    cube = merge_chunks(spec, [xr.load_dataset(p) for p in chunk_paths])
    write_netcdf(cube, out_path, provenance(config, git_rev))
    text = (
        f"{spec.study}: {spec.n_points} points, dims {dict(zip(spec.dims, spec.shape))}\n"
        + "".join(f"  {name}: {n}\n" for name, n in status_counts(cube["status"].values).items())
        + f"  thesis window biased > {spec.transient_flag:g}: {int(cube['transient_bias'].sum())}\n"
    )
    write_log(log, text)


def warm_numba_cache(path):
    """Compile (or load) every kernel a sweep uses once, before parallel jobs start; note the cache folder."""
    t0 = time.perf_counter()
    quick = SolverSettings(averaging="exact", duration=0.05, max_steps=2000)
    sweep(four_spoke(math.pi * 0.8, 0.1, segments_per_bar=3), Conditions(omega=3.0, mass=1.0, width=0.01), quick)
    sweep(superball(1.5, 0.1, n_segments=8), Conditions(omega=3.0, mass=1.0, width=0.01), quick)
    with atomic_path(path) as tmp:
        tmp.write_text(f"numba cache: {numba.config.CACHE_DIR}\nready in {time.perf_counter() - t0:.1f} s\n")
