"""Benchmark: the 3D law's loads on a 10,000-facet wheel mesh at one state (docs/rft3d.md).

Run by hand:  .venv/bin/python benchmarks/bench_rft3d.py
1. Loads at one state of a grousered wheel meshed into about 10,000 facets, 2 cm sinkage (target: under 0.5 ms
   a call, the mesh packed once: what the sinkage solve and the dynamics pay per evaluation); and sunk to the
   axle, half of them buried.
2. The same through rftcore.api.rft3d.loads, packing and validation included.
3. Loads at 1,000 states in one call (microseconds a state).
4. A 3D sweep (rftcore.api.rft3d.sweep: free runs of 8 turns, the grousered rim of 4 mm segments, 4 points) on one
   and on two threads, alternately twice: the ratio (the kernel releases the GIL).
Best of REPEAT runs each, after a warm-up call (the compile or the cache load is not timed).
"""

import time

import numpy as np
from bench_interaction import best_of  # the same best-of timer (run from benchmarks/, its folder is on sys.path)

from rftcore.api import rft3d
from rftcore.api.settings import Conditions
from rftcore.model.media3d import Medium3D
from rftcore.model.mesh import extruded
from rftcore.model.outlines import grousered

REPEAT = 20


def main():
    wheel = grousered(0.1, 12, 0.01, 0.004, segment_length=0.00168)
    mesh = extruded(wheel, 0.15, n_width=3, n_radial=3)
    medium = Medium3D.matched()
    packed = rft3d.pack_mesh(mesh, medium, 9.81)
    state = np.array([[0.02, 0.07, 0.0, 0.0, 1.0, 0.3]])  # h, vx, vy, vz, omega, phase: slip 0.36
    packed(state)
    t = best_of(lambda: packed(state), REPEAT)
    print(
        f"kernel: one state, {mesh.n_facets} facets: {t * 1e3:.3f} ms (target < 0.5 ms): "
        f"{'PASS' if t < 0.5e-3 else 'FAIL'}"
    )
    deep = state.copy()
    deep[0, 0] = mesh.outer_radius  # the axle at the surface: the lower half buried
    t = best_of(lambda: packed(deep), REPEAT)
    print(f"kernel: one state sunk to the axle (half the facets buried): {t * 1e3:.3f} ms")
    t = best_of(lambda: rft3d.loads(mesh, 0.02, slip=0.3, omega=1.0, slip_angle=0.1, medium=medium), REPEAT)
    print(f"api loads (packing and validation included): {t * 1e3:.3f} ms")
    rng = np.random.default_rng(0)
    n = 1000
    states = np.column_stack(
        [rng.uniform(0, 0.04, n), rng.uniform(-0.05, 0.1, n), rng.uniform(-0.02, 0.02, n), np.zeros(n),
         np.ones(n), rng.uniform(0, 2 * np.pi, n)]
    )  # fmt: skip
    packed(states)
    t = best_of(lambda: packed(states), 5)
    print(f"kernel: {n} states in one call: {t * 1e3:.2f} ms, {t / n * 1e6:.1f} us a state")
    rim = extruded(grousered(0.1, 12, 0.01, 0.005, segment_length=0.004), 0.1)
    conditions = [Conditions(omega=2.0, mass=10.0, width=0.1)] * 4
    rft3d.sweep(rim, conditions[:1], slip_angle=0.1)  # warm-up
    times = {1: [], 2: []}
    for threads in (1, 2, 1, 2):
        t = time.perf_counter()
        rft3d.sweep(rim, conditions, slip_angle=[0.0, 0.1, 0.2, 0.3], threads=threads)
        times[threads].append(time.perf_counter() - t)
    one, two = min(times[1]), min(times[2])
    print(f"sweep: 4 free runs, {rim.n_facets} facets: {one:.2f} s on 1 thread, {two:.2f} s on 2 ({one / two:.2f}x)")


if __name__ == "__main__":
    main()
