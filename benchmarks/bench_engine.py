"""Benchmark: the Mars wheel of Table 2.3 with rftcore against SciPy solve_ivp + vectorised NumPy.

Run by hand:  .venv/bin/python benchmarks/bench_engine.py
Prints both answers (they must agree within 0.1%), the time ratio, and the
nanoseconds per segment evaluation (kernel time / (RHS calls x segments)).
The two are timed in alternation (ROUNDS rounds of one SciPy run and 10
rftcore runs; best of each), so that a shared machine's slow spells fall on both.
Then (issue 22) the end-to-end Mars point in exact mode, run to its cap and stopped early (RHS calls and time),
and the idle tail of a 1000-point chunk on 2 threads under the old and the new thread split.
"""

import math
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from reference import ORDER_MAG, TABLE_1_1, average_scipy  # noqa: E402  (the NumPy twin of the tests)

from rftcore import Conditions, SolverSettings, four_spoke, sweep  # noqa: E402
from rftcore.api.cubes import point_inputs  # noqa: E402
from rftcore.api.packing import pack  # noqa: E402
from rftcore.api.simulation import run_blocks  # noqa: E402
from rftcore.config import load_config  # noqa: E402
from rftcore.kernels import batch, layout  # noqa: E402
from rftcore.studies.sweep_cubes import sweep_spec  # noqa: E402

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


def lean_rhs(geometry, conditions):
    """A hand-optimised NumPy RHS of the same equations, for context beside the tests' literal twin.

    The twin evaluates eqs. 1.3-1.4 as printed (twelve cos/sin of 2 pi (m beta / pi + n gamma / 2 pi) over every
    segment); this one keeps cos/sin(2 beta_0), rotates them by angle addition, takes gamma's cos/sin from the
    velocity, and works on the buried segments only: about what a careful NumPy programmer would write.
    """
    zeta = conditions.medium.zeta_hat * conditions.gravity * ORDER_MAG  # eq. 2.9 (rho = 1), N/m^3 per Table 1.1 unit
    coef = {k: {mn: v * zeta for mn, v in table.items()} for k, table in TABLE_1_1.items()}
    x0, z0, length = geometry.x, geometry.z, geometry.length * conditions.width
    c2b0, s2b0 = np.cos(2 * geometry.beta), np.sin(2 * geometry.beta)
    omega, m, g = conditions.omega, conditions.mass, conditions.gravity

    def rhs(t, y):
        c, s = math.cos(omega * t), math.sin(omega * t)
        rz = -s * x0 + c * z0
        buried = y[3] + rz < 0
        rz = rz[buried]
        rx = c * x0[buried] + s * z0[buried]
        depth_area = -(y[3] + rz) * length[buried]
        vx, vz = y[0] + omega * rz, y[1] - omega * rx
        speed = np.hypot(vx, vz)
        cg, sg = -vx / speed, -vz / speed
        c2, s2 = c * c - s * s, 2 * s * c
        c2b, s2b = c2b0[buried] * c2 - s2b0[buried] * s2, s2b0[buried] * c2 + c2b0[buried] * s2
        fx = np.zeros_like(rz)
        fz = np.zeros_like(rz)
        for mm, (cm, sm) in {-1: (c2b, -s2b), 0: (1.0, 0.0), 1: (c2b, s2b)}.items():
            for n, (cn, sn) in {0: (cm, sm), 1: (cm * cg - sm * sg, sm * cg + cm * sg)}.items():
                fz = fz + coef["A"].get((mm, n), 0.0) * cn + coef["B"].get((mm, n), 0.0) * sn
                fx = fx + coef["C"].get((mm, n), 0.0) * cn + coef["D"].get((mm, n), 0.0) * sn
        fx, fz = fx * depth_area, fz * depth_area
        torque = np.sum(rx * fz - rz * fx)
        return np.array([(fx.sum() - conditions.drawbar) / m, (fz.sum() - m * g) / m, y[0], y[1], omega * torque])

    return rhs


def average_lean(geometry, conditions, duration):
    """average_scipy's crossing-3..6 average with :func:`lean_rhs`."""

    def vz_up(t, y):
        return y[1]

    vz_up.direction = 1.0
    sol = solve_ivp(
        lean_rhs(geometry, conditions), (0.0, duration), np.zeros(5), method="RK45", rtol=1e-4, atol=1e-7, events=vz_up
    )
    t_ev, y_ev = sol.t_events[0], sol.y_events[0]
    t_ev, y_ev = t_ev[t_ev > 0], y_ev[t_ev > 0]
    dt = t_ev[5] - t_ev[2]
    return (y_ev[5, 2] - y_ev[2, 2]) / dt, (y_ev[5, 4] - y_ev[2, 4]) / dt, sol.nfev


def main():
    geometry = four_spoke(150 * DEG, 0.1)
    conditions = Conditions(omega=25 * DEG, mass=50.0, width=0.2, gravity=3.71, drawbar=0.5)
    # Thesis mode integrates on to the exact duration to check its window against the settled motion
    # (docs/model.md); here both sides integrate the same 25 s of A.1: exact_turns = 25 s of turns.
    solver = SolverSettings(duration=DURATION, exact_turns=DURATION * conditions.omega / (2 * math.pi))
    args = pack([geometry], [conditions], solver)
    out = np.empty((1, layout.N_OUT))
    batch.run_points(0, 1, out=out, **args)  # compile / load cache
    sweep(geometry, conditions, solver)
    t_kernel = t_api = t_scipy = t_lean = math.inf
    for _ in range(ROUNDS):
        t, (v_ref, p_ref, nfev) = best_of(lambda: average_scipy(geometry, conditions, DURATION), 1)
        t_scipy = min(t_scipy, t)
        t, (v_lean, p_lean, nfev_lean) = best_of(lambda: average_lean(geometry, conditions, DURATION), 1)
        t_lean = min(t_lean, t)
        t_kernel = min(t_kernel, best_of(lambda: batch.run_points(0, 1, out=out, **args), 10)[0])
        t_api = min(t_api, best_of(lambda: sweep(geometry, conditions, solver), 3)[0])
    # the thesis window (crossings 3..6); its settled check needs more than these 25 s, so v_avg itself is NaN
    v_ours, p_ours, n_rhs = out[0, layout.O_THESIS_V], out[0, layout.O_THESIS_POWER], out[0, layout.O_N_RHS]
    # SciPy integrates the whole duration; rftcore stops after the 6th crossing: compare per RHS call too
    print(
        f"rftcore   v = {v_ours:.6f} m/s  P = {p_ours:.5f} W  {t_kernel * 1e3:8.2f} ms kernel, "
        f"{t_api * 1e3:.2f} ms API, {n_rhs:.0f} RHS calls"
    )
    print(f"scipy     v = {v_ref:.6f} m/s  P = {p_ref:.5f} W  {t_scipy * 1e3:8.2f} ms, {nfev} RHS calls")
    rel = max(abs(v_ours / v_ref - 1), abs(p_ours / p_ref - 1))
    print(f"agreement: max relative difference {rel:.2e} ({'ok' if rel < 1e-3 else 'FAIL'} at 0.1%)")
    print(
        f"speed-up (wall, same answer): {t_scipy / t_kernel:.0f}x   "
        f"per RHS call: {(t_scipy / nfev) / (t_kernel / n_rhs):.0f}x"
    )
    rel_lean = max(abs(v_lean / v_ref - 1), abs(p_lean / p_ref - 1))
    print(
        f"context: hand-optimised NumPy RHS  v = {v_lean:.6f}  P = {p_lean:.5f}  {t_lean * 1e3:.2f} ms, "
        f"{nfev_lean} RHS calls "
        f"(agrees with the twin to {rel_lean:.1e}): rftcore is {t_lean / t_kernel:.0f}x faster"
    )
    print(
        f"ns per segment evaluation: {t_kernel / (n_rhs * geometry.n_segments) * 1e9:.2f} "
        f"({geometry.n_segments} segments, integrator overhead included)"
    )
    # The end-to-end Mars point in exact and in thesis mode (its default duration, 8 turns as the cap): each point
    # stops once its answers are determined (SolverSettings.stop_early, docs/model.md "Early stop") against the
    # full run.
    for averaging in ("exact", "thesis"):
        runs = {}
        for stop_early in (False, True):
            mode_solver = SolverSettings(averaging=averaging, stop_early=stop_early)
            sweep(geometry, conditions, mode_solver)
            runs[stop_early] = best_of(lambda s=mode_solver: sweep(geometry, conditions, s), 5)
        (t_full, full), (t_stop, stop) = runs[False], runs[True]
        print(
            f"{averaging}-mode Mars point, end to end: full {full['n_rhs'][0]} RHS calls {t_full * 1e3:.2f} ms, "
            f"stopped early {stop['n_rhs'][0]} RHS calls {t_stop * 1e3:.2f} ms "
            f"(t {full['t_reached'][0]:.1f} -> {stop['t_reached'][0]:.1f} s; {t_full / t_stop:.1f}x); "
            f"v {full['v_avg'][0]:.7f} -> {stop['v_avg'][0]:.7f} m/s, status {full['status'][0]} -> "
            f"{stop['status'][0]}"
        )
    # a batch: 64 bend angles on all threads
    geoms = [four_spoke(th * DEG, 0.1) for th in np.linspace(90, 270, 64)]
    for threads in (1, 2):
        t, _ = best_of(lambda threads=threads: sweep(geoms, conditions, solver, threads=threads), 2)
        print(f"sweep of 64 wheels on {threads} thread(s): {t:.2f} s ({t / 64 * 1e3:.1f} ms per wheel)")
    thread_tail()
    return 0 if rel < 1e-3 else 1


def thread_tail(n_points: int = 1000):
    """The idle tail of a 2-thread chunk: time from the first thread's finish to the last's (one core idle).

    The first ``n_points`` of the default four_spoke sweep, split in fixed ranges of 16 points (the old split)
    and in the shrinking ranges of :func:`rftcore.api.simulation.run_blocks` (the new one).
    """
    root = Path(__file__).resolve().parents[1]
    config = load_config(root / "config/config.yaml", root / "workflow/schemas/config.schema.yaml")
    spec = sweep_spec("four_spoke", config)
    inputs = [point_inputs(spec, i) for i in range(min(n_points, spec.n_points))]
    args = pack([g for g, _ in inputs], [c for _, c in inputs], spec.solver)
    out = np.empty((len(inputs), layout.N_OUT))
    work = lambda a, b: batch.run_points(a, b, out=out, **args)  # noqa: E731
    for block, name in ((16, "fixed ranges of 16"), (None, "shrinking ranges")):
        tails, walls = [], []
        for _ in range(3):
            t0 = time.perf_counter()
            finish = run_blocks(len(inputs), 2, work, block)
            walls.append(max(finish) - t0)
            tails.append(max(finish) - min(finish))
        print(
            f"thread split, {len(inputs)}-point four_spoke chunk on 2 threads, {name}: "
            f"tail {min(tails) * 1e3:.1f} ms (median {sorted(tails)[1] * 1e3:.1f} ms) of {min(walls):.2f} s"
        )


if __name__ == "__main__":
    sys.exit(main())
