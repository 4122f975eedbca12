"""Benchmark: the Mars wheel of Table 2.3 with rftcore against SciPy solve_ivp + vectorised NumPy.

Run by hand:  .venv/bin/python benchmarks/bench_engine.py
Prints both answers (they must agree within 0.1%), the time ratio, and the
nanoseconds per segment evaluation (kernel time / (RHS calls x segments)).
The two are timed in alternation (ROUNDS rounds of one SciPy run and 10
rftcore runs; best of each), so that a shared machine's slow spells fall on both.
"""

import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference import average_scipy  # noqa: E402  (the NumPy twin of the tests)

from rftcore import Conditions, SolverSettings, four_spoke, sweep  # noqa: E402
from rftcore import engine  # noqa: E402
from rftcore.simulate import _pack  # noqa: E402

DEG = math.pi / 180
DURATION = 25.0  # A.1
ROUNDS = 3


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        times.append(time.perf_counter() - t0)
    return min(times), value


def main():
    geometry = four_spoke(150 * DEG, 0.1)
    conditions = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
    solver = SolverSettings(duration=DURATION)
    args = _pack([geometry], [conditions], solver)
    out = np.empty((1, engine.N_OUT))
    engine.run_points(0, 1, out=out, **args)  # compile / load cache
    sweep(geometry, conditions, solver)
    t_kernel = t_api = t_scipy = math.inf
    for _ in range(ROUNDS):
        t, (v_ref, p_ref, nfev) = best_of(lambda: average_scipy(geometry, conditions, DURATION), 1)
        t_scipy = min(t_scipy, t)
        t_kernel = min(t_kernel, best_of(lambda: engine.run_points(0, 1, out=out, **args), 10)[0])
        t_api = min(t_api, best_of(lambda: sweep(geometry, conditions, solver), 3)[0])
    v_ours, p_ours, n_rhs = out[0, engine.O_V_AVG], out[0, engine.O_POWER_AVG], out[0, engine.O_N_RHS]
    # SciPy integrates the whole duration; rftcore stops after the 6th crossing: compare per RHS call too
    print(f"rftcore   v = {v_ours:.6f} m/s  P = {p_ours:.5f} W  {t_kernel * 1e3:8.2f} ms kernel, {t_api * 1e3:.2f} ms API, {n_rhs:.0f} RHS calls")
    print(f"scipy     v = {v_ref:.6f} m/s  P = {p_ref:.5f} W  {t_scipy * 1e3:8.2f} ms, {nfev} RHS calls")
    rel = max(abs(v_ours / v_ref - 1), abs(p_ours / p_ref - 1))
    print(f"agreement: max relative difference {rel:.2e} ({'ok' if rel < 1e-3 else 'FAIL'} at 0.1%)")
    print(f"speed-up (wall, same answer): {t_scipy / t_kernel:.0f}x   per RHS call: {(t_scipy / nfev) / (t_kernel / n_rhs):.0f}x")
    print(f"ns per segment evaluation: {t_kernel / (n_rhs * geometry.n_segments) * 1e9:.2f} "
          f"({geometry.n_segments} segments, integrator overhead included)")
    # a batch: 64 bend angles on all threads
    geoms = [four_spoke(th * DEG, 0.1) for th in np.linspace(90, 270, 64)]
    for threads in (1, 2):
        t, _ = best_of(lambda: sweep(geoms, conditions, solver, threads=threads), 2)
        print(f"sweep of 64 wheels on {threads} thread(s): {t:.2f} s ({t / 64 * 1e3:.1f} ms per wheel)")
    return 0 if rel < 1e-3 else 1


if __name__ == "__main__":
    sys.exit(main())
