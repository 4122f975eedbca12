import gc
import json
import threading
from pathlib import Path

from snakemake.utils import min_version

import rftcore
from rftcore import studies
import rftcore.studies.sweep_cubes  # the sweep rules call it as studies.sweep_cubes
from rftcore.config import STUDY_DESIGNS, ConfigError, file_digests, validate_config

min_version("9.0")

# Schema validation with messages naming key, value and range, before any job runs.
try:
    _validated = validate_config(dict(config), Path(workflow.basedir) / "workflow/schemas/config.schema.yaml")
except ConfigError as error:
    raise WorkflowError(str(error)) from None
config.clear()
config.update(_validated)
# What the schema cannot see (each wheel the config names, built), also before any job: in the main process
# only (each job re-reads this file; reading outline files there would cost every job its imports).
if workflow.is_main_process:
    _problems = studies.config_problems(config)
    if _problems:
        raise WorkflowError("invalid config:\n" + "\n".join(_problems))

# Snakemake does not see edits to an imported package: the version and a digest of the package's sources and
# data go into params, so that a code change reruns what it affects (and a config or docs edit does not). The git
# revision is what the results record (provenance), not what decides a rerun.
ENGINE_VERSION = rftcore.__version__
CODE_DIGEST = studies.code_digest()
GIT_REVISION = studies.revision()
SWEEP_STUDIES = [s for s in STUDY_DESIGNS if s in config]
# A medium file's or an outline file's contents, not only its name, decide what reruns.
_medium_files = file_digests(config["medium"])
MEDIUM = json.dumps({"medium": config["medium"], "files": _medium_files}) if _medium_files else config["medium"]
REPORT_FRONT_PAGE = str(Path(workflow.basedir) / "workflow/report/front_page.md")


def end_job_process_promptly():
    """Run where a job's own process (spawned or remote) shuts down, before its threads are joined: that process
    ran its one job, yet would wait about 0.9 s for the 1 s timer Snakemake's job rate limiter arms each scheduling
    pass, and about 0.5 s for the interpreter's last garbage collections over the ~10^6 objects of Snakemake,
    xarray and Numba. Cancel the timers and freeze the heap (the OS frees it): about 1.3 s of every job."""
    for timer in threading.enumerate():
        if isinstance(timer, threading.Timer):
            timer.cancel()
    gc.freeze()


if not workflow.is_main_process and hasattr(threading, "_register_atexit"):
    threading._register_atexit(end_job_process_promptly)


def study_params(study):
    """What a study's numbers depend on (its section, the solver, medium, gravity), as canonical JSON."""
    keys = {"section": config[study], "solver": config["solver"], "medium": MEDIUM, "gravity": config["gravity"]}
    return json.dumps(keys, sort_keys=True)


def chunk_params(study):
    """What a study's sweep points depend on (grids, fixed values, solver, medium, gravity), as canonical JSON:
    an edit to a key read only after the sweep (a tangency threshold) reruns the cube and the study, not the chunks."""
    return json.dumps({"points": studies.sweep_cubes.points_json(study, config), "medium": MEDIUM}, sort_keys=True)


def section_params(section):
    """A section as canonical JSON, with the digests of the files it names (outline wheels)."""
    files = file_digests(config[section])
    return json.dumps({"section": config[section], "files": files} if files else config[section], sort_keys=True)


def rft3d_medium_params(section, key):
    """The rft3d section's medium (mu_int, mu_surf, density) where an entry of ``section.key`` runs the 3D law, else
    nothing: an edit there reruns only what reads it."""
    if not any(e["model"] == "rft3d" for e in config[section][key]):
        return ""
    return json.dumps({k: config["rft3d"][k] for k in ("mu_int", "mu_surf", "density")}, sort_keys=True)


def chunk_files(study):
    n = studies.sweep_cubes.chunk_count(study, config)
    return [f"results/{study}/chunks/{i:04d}.nc" for i in range(n)]


def study_outputs(study):
    """The files a target writes: stated once, by its study module (rftcore.studies.<study>.products)."""
    return studies.products(study, config)


def run_study(study, input, output, threads, log):
    """The one call of every study rule."""
    studies.study(study).run(config, list(input), list(output), threads=threads, log=log[0] if log else None)
