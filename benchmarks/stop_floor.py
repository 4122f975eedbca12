"""The floor of the sweeps' early stop: what exact averaging costs beyond the values stored from the thesis window.

Every point of a sweep cube stores the thesis-window averages and their status (``thesis_v_avg``,
``thesis_power_avg``, ``thesis_status``) beside the exact-mode ones, so however early an exact-mode stopping rule
stopped, each point would still run until its thesis window is complete and its thesis status decided.  This
runs each sweep study's points (every ``--every``-th, default all) twice on the same trajectory, the config's
exact-mode settings packed as the workflow packs them:

- ``exact``: as the workflow runs them (early stop once the settled average passes, docs/model.md "Early stop");
- ``floor``: the same packed points with the thesis-mode stop (``batch.run_points`` mode ``MODE_THESIS``): they
  stop once the thesis window and its status are determined.

and prints the RHS calls and wall time of both.  ``floor / exact`` is the least share of a sweep any exact-mode
rule must still pay.  The floor's thesis-window averages must equal the exact run's bit for bit (the same steps up
to the stop); the last column checks it::

    python benchmarks/stop_floor.py [--every N] [--threads T] [--config PATH] [STUDY ...]

Studies: the config's sweep studies (``rftcore.config.STUDY_DESIGNS``), all of them by default.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from rftcore.api.cubes import point_inputs
from rftcore.api.packing import COLUMNS, pack
from rftcore.api.simulation import run_blocks
from rftcore.config import STUDY_DESIGNS, load_config
from rftcore.kernels import batch, layout
from rftcore.studies.sweep_cubes import sweep_spec

ROOT = Path(__file__).resolve().parents[1]


def run(args: dict, threads: int) -> tuple[np.ndarray, float]:
    """The packed points ``args`` run on ``threads`` threads: (result rows, wall seconds)."""
    n = args["y0"].shape[0]
    out = np.full((n, layout.N_OUT), np.nan)
    t0 = time.perf_counter()
    run_blocks(n, threads, lambda start, stop: batch.run_points(start, stop, out=out, **args))
    return out, time.perf_counter() - t0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="*", help="sweep studies (default: all)")
    parser.add_argument("--every", type=int, default=1, help="run every N-th point (default 1: all)")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--config", default=str(ROOT / "config" / "config.yaml"))
    args = parser.parse_args(argv)
    config = load_config(args.config, ROOT / "workflow" / "schemas" / "config.schema.yaml")
    studies = args.studies or sorted(STUDY_DESIGNS)
    rhs, thesis_v, thesis_p = COLUMNS["n_rhs"], COLUMNS["thesis_v_avg"], COLUMNS["thesis_power_avg"]
    print(
        f"{'study':<16}{'points':>8}{'exact RHS':>13}{'floor RHS':>13}{'ratio':>8}"
        f"{'exact s':>9}{'floor s':>9}{'ratio':>8}  thesis windows identical"
    )
    totals = np.zeros(4)
    for study in studies:
        spec = sweep_spec(study, config)
        if spec.solver.averaging != "exact":
            print(f"{study:<16}thesis averaging already: its stop is the floor")
            continue
        inputs = [point_inputs(spec, i) for i in range(0, spec.n_points, args.every)]
        packed = pack([g for g, _ in inputs], [c for _, c in inputs], spec.solver)
        exact, sec_e = run(packed, args.threads)
        floor, sec_f = run({**packed, "mode": np.full_like(packed["mode"], layout.MODE_THESIS)}, args.threads)
        same = np.array_equal(exact[:, [thesis_v, thesis_p]], floor[:, [thesis_v, thesis_p]], equal_nan=True)
        rhs_e, rhs_f = exact[:, rhs].sum(), floor[:, rhs].sum()
        totals += (rhs_e, rhs_f, sec_e, sec_f)
        print(
            f"{study:<16}{len(inputs):>8}{int(rhs_e):>13,}{int(rhs_f):>13,}{rhs_f / rhs_e:>8.3f}"
            f"{sec_e:>9.2f}{sec_f:>9.2f}{sec_f / sec_e:>8.3f}  {'yes' if same else 'NO'}"
        )
    e, f, se, sf = totals
    if e:
        print(f"{'all':<16}{'':>8}{int(e):>13,}{int(f):>13,}{f / e:>8.3f}{se:>9.2f}{sf:>9.2f}{sf / se:>8.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
