"""Benchmark: quasi-static loads at many states, and one quasi-static slip curve (docs/interaction.md).

Run by hand:  .venv/bin/python benchmarks/bench_interaction.py
1. Loads at 10,000 states of a 2000-segment cylinder in one call (target: under 20 microseconds a state).
2. One 30-point quasi-static slip curve with its sinkage solves, the R = 0.13 m, W = 0.16 m cylinder under
   130 N (200 segments, contact ramp 0.01 m/s, 8 phases; target: under 0.1 s a curve).
Best of REPEAT runs each, after a warm-up call (the compile or the cache load is not timed).
"""

import time

import numpy as np

from rftcore import cylinder
from rftcore.api.interaction import loads, slip_curve

REPEAT = 5


def best_of(fn, repeat=REPEAT):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    rng = np.random.default_rng(0)
    big = cylinder(0.13, 2000)
    n = 10_000
    h = rng.uniform(0.0, 0.05, n)
    slip = rng.uniform(-0.5, 0.9, n)
    state = dict(slip=slip, vz=rng.uniform(-0.02, 0.02, n), omega=1.0, phase=rng.uniform(0, 2 * np.pi, n))
    call = lambda: loads(big, h, width=0.16, contact_smoothing=0.01, **state)  # noqa: E731
    call()
    t = best_of(call)
    per_state = t / n
    print(
        f"loads: {n} states x 2000 segments in one call: {t * 1e3:.2f} ms, {per_state * 1e6:.2f} us a state "
        f"(target < 20 us): {'PASS' if per_state < 20e-6 else 'FAIL'}"
    )

    wheel = cylinder(0.13, 200)
    slips = np.linspace(-0.5, 0.9, 30)
    curve = lambda: slip_curve(  # noqa: E731
        wheel, slips, 130 / 9.81, width=0.16, contact_smoothing=0.01, phase_average=8
    )
    result = curve()
    t = best_of(curve)
    print(
        f"slip curve: 30 points with their sinkage solves (200 segments, 8 phases): {t * 1e3:.1f} ms "
        f"(target < 100 ms): {'PASS' if t < 0.1 else 'FAIL'}; {np.count_nonzero(result['status'] == 0)}/30 ok"
    )
    big_curve = lambda: slip_curve(  # noqa: E731
        big, slips, 130 / 9.81, width=0.16, contact_smoothing=0.01
    )
    big_curve()
    t = best_of(big_curve)
    print(f"slip curve: 30 points, 2000 segments, 1 phase: {t * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
