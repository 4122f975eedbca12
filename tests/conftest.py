import math
import sys
from pathlib import Path

import pytest

import rftcore  # noqa: F401  (first, before numpy: it keeps numpy off its AVX-512 code, docs/model.md)

sys.path.insert(0, str(Path(__file__).parent))

DEG = math.pi / 180.0


@pytest.fixture(scope="session")
def mars_earth():
    """Thesis Table 2.3: the Mars wheel and its Earth twin (A = 2.644, B = 5, C = 8, as printed)."""
    from rftcore import Conditions, four_spoke

    a, b, c = 2.644, 5.0, 8.0
    mars = (four_spoke(150 * DEG, 0.1), Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5))
    earth = (
        four_spoke(150 * DEG, 0.5),
        Conditions(omega=math.sqrt(a / b) * 25 * DEG, mass=400.0, width=0.064, gravity=9.81, drawbar=c * a * 0.5),
    )
    return mars, earth


# `make test` runs the suite on two workers (pytest-xdist, --dist loadgroup): each test module stays on one worker
# (its module-scoped fixtures are built once), the modules that share the session's tiny workflow run share one, and
# the modules that run Snakemake (through ``workflow_runs.snakemake``) go first, the shared tiny run's group ahead,
# so that the long workflow group runs beside the in-process tests and not alone at the end.
SHARED_GROUPS = {"test_slurm": "tiny_workflow", "test_workflow": "tiny_workflow"}


def runs_snakemake(module) -> bool:
    """Whether a test module runs the workflow: it imports the one helper that starts Snakemake."""
    import workflow_runs

    return getattr(module, "snakemake", None) is workflow_runs.snakemake


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__
        item.add_marker(pytest.mark.xdist_group(SHARED_GROUPS.get(module, module)))
    # stable: the rest keep their order
    items.sort(key=lambda item: (not runs_snakemake(item.module), item.module.__name__ not in SHARED_GROUPS))


@pytest.fixture(scope="session")
def tiny_run(tmp_path_factory):
    """Every target of the tiny config (``workflow_runs.TINY``), built once for the session with ``-c2``."""
    from workflow_runs import TINY, snakemake, workdir

    path = workdir(tmp_path_factory.mktemp("tiny_c2"), TINY)
    snakemake(path, "-c2")
    return path


def integrate_point(args, i, stop_early, capacity=4096):
    """Run point i of ``rftcore.api.packing.pack``'s arrays through the integrator with the settings
    ``batch.run_points`` gives it in exact mode (``batch.point_settings``), early stop on or off, with marker buffers
    that do not wrap; return (code, n_lin, n_ev, ev[:n_ev], tm, t_reached)."""
    import numpy as np

    from rftcore.kernels import layout as lay
    from rftcore.kernels.batch import point_settings
    from rftcore.kernels.integrator import integrate

    row = args["solver_rows"][i].copy()
    row[lay.S_STOP_EARLY] = 1.0 if stop_early else 0.0
    point = [args[k][i] for k in ("first", "last", "periods", "steady_rtol", "v_floor", "p_floor")]
    row = point_settings(row, lay.MODE_EXACT, *point)
    j = args["geometry_index"][i]
    a, b = args["seg_offset"][j], args["seg_offset"][j + 1]
    va, vb = args["body_offset"][j], args["body_offset"][j + 1]
    lin, ev = np.empty((capacity, lay.N_MARKER)), np.empty((capacity, lay.N_MARKER))
    tm = np.empty((lay.N_TIME_MARKS, lay.N_MARKER))
    segs = [args[k][a:b] for k in ("seg_x", "seg_z", "seg_cos2b", "seg_sin2b", "seg_len", "seg_nx", "seg_nz")]
    body = args["body_x"][va:vb], args["body_z"][va:vb]
    code, n_lin, n_ev, _, _, _, t = integrate(
        args["y0"][i], row, *body, *segs, args["solid"][j], args["params"][i], args["coeffs"][i], lin, ev, tm,
        np.empty(0), np.empty((0, 5)),
    )  # fmt: skip
    assert n_ev < capacity and n_lin < capacity  # no ring-buffer wrap: ev[:n_ev] are all the markers
    return code, n_lin, n_ev, ev[:n_ev].copy(), tm, t
