#!/usr/bin/env python3
"""NVIDIA Warp on the CPU running the cloth of cloth_bench.cpp: an n x n sheet,
stretch and shear springs (k = 1000 N/m, kd = 0.01 N s/m), 10 g per particle,
top edge pinned, gravity, semi-implicit (symplectic) Euler at dt = 1/960 s, in
Warp's own style (one kernel per spring pass with atomic adds, one integrate
kernel, like warp.sim's eval_springs and integrate_particles). Prints one JSON
object per size: the median of `repeats` timed runs in particle-steps per second.

Needs `warp-lang` (PyPI), e.g. in a side venv:
    python3 -m venv /tmp/warpenv && /tmp/warpenv/bin/pip install warp-lang numpy
    /tmp/warpenv/bin/python tools/bench/warp_cloth.py [repeats]
It is not installed by tools/setup.sh and not part of the tests."""
import json
import statistics
import sys
import time

import numpy as np
import warp as wp

DT = 1.0 / 960.0


@wp.kernel
def spring_forces(x: wp.array(dtype=wp.vec3), v: wp.array(dtype=wp.vec3), a: wp.array(dtype=int),
                  b: wp.array(dtype=int), rest: wp.array(dtype=float), ks: wp.array(dtype=float),
                  kd: wp.array(dtype=float), f: wp.array(dtype=wp.vec3)):
    k = wp.tid()
    i = a[k]
    j = b[k]
    l = x[i] - x[j]
    length = wp.length(l)
    if length > 0.0:
        d = l / length
        m = ks[k] * (length - rest[k]) + kd[k] * wp.dot(v[i] - v[j], d)
        wp.atomic_sub(f, i, m * d)
        wp.atomic_add(f, j, m * d)


@wp.kernel
def integrate(x: wp.array(dtype=wp.vec3), v: wp.array(dtype=wp.vec3), f: wp.array(dtype=wp.vec3),
              inv_mass: wp.array(dtype=float), gravity: wp.vec3, dt: float):
    i = wp.tid()
    w = inv_mass[i]
    if w > 0.0:
        v[i] = v[i] + (f[i] * w + gravity) * dt
        x[i] = x[i] + v[i] * dt


def cloth(n):
    ids = np.arange(n * n).reshape(n, n)  # ids[j, i] = i + n j
    pairs = [(ids[:, :-1], ids[:, 1:]), (ids[:-1, :], ids[1:, :]), (ids[:-1, :-1], ids[1:, 1:]), (ids[:-1, 1:], ids[1:, :-1])]
    a = np.concatenate([p[0].ravel() for p in pairs]).astype(np.int32)
    b = np.concatenate([p[1].ravel() for p in pairs]).astype(np.int32)
    jj, ii = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    x = np.stack([ii.ravel() / (n - 1), np.zeros(n * n), jj.ravel() / (n - 1)], axis=1)  # axes x and z
    rest = np.linalg.norm(x[a] - x[b], axis=1)
    inv_mass = np.full(n * n, 100.0)
    inv_mass[ids[-1, :]] = 0.0  # top edge pinned
    return x, a, b, rest, inv_mass


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    wp.init()
    device = "cpu"
    for n in (32, 64, 128):
        x0, a, b, rest, inv_mass = cloth(n)
        steps = max(16, int(round(1.5e7 / (n * n) / 16)) * 16)
        springs = len(a)
        args = dict(a=wp.array(a, dtype=int, device=device), b=wp.array(b, dtype=int, device=device),
                    rest=wp.array(rest, dtype=float, device=device),
                    ks=wp.array(np.full(springs, 1000.0), dtype=float, device=device),
                    kd=wp.array(np.full(springs, 0.01), dtype=float, device=device))
        w = wp.array(inv_mass, dtype=float, device=device)

        def run():
            x = wp.array(x0, dtype=wp.vec3, device=device)
            v = wp.zeros(n * n, dtype=wp.vec3, device=device)
            f = wp.zeros(n * n, dtype=wp.vec3, device=device)
            for _ in range(steps):
                f.zero_()
                wp.launch(spring_forces, dim=springs, inputs=[x, v, args["a"], args["b"], args["rest"], args["ks"],
                                                              args["kd"], f], device=device)
                wp.launch(integrate, dim=n * n, inputs=[x, v, f, w, wp.vec3(0.0, 0.0, -9.81), DT], device=device)
            wp.synchronize_device(device)
            assert np.isfinite(x.numpy()).all()

        run()  # warm-up (compiles the kernels)
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            run()
            times.append(time.perf_counter() - start)
        seconds = statistics.median(times)
        print(json.dumps({"cloth": n, "springs": springs, "steps": steps, "method": "warp_semi_implicit",
                          "warp": wp.config.version, "precision": "float32", "seconds": seconds,
                          "particle_steps_per_s": steps * n * n / seconds}), flush=True)


if __name__ == "__main__":
    main()
