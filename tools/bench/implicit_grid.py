"""Implicit Euler on a stiff spring grid: wall time per simulated second against
the explicit method at its stable step, both through `physim run`.

The scene (written here): a 64 x 64 grid of particles 1 cm apart in the x-z
plane, 1 g each, joined by structural springs (horizontal and vertical
neighbours, k = 1e6 N/m, rest length = the initial spacing, no damping), the top
row fixed, under gravity. Its fastest mode sets the explicit step:
omega_max^2 is the largest eigenvalue of M^-1 K, K the stiffness matrix of the
springs at the initial (unstretched) configuration, with the fixed particles
removed; computed here with scipy.sparse.linalg.eigsh. rk4's stability interval
on the imaginary axis reaches 2 sqrt(2) ~ 2.83, so rk4 runs at dt = 2.8 / omega_max.
implicit_euler runs at dt = 1e-3, 1e-2 and 1e-1 s (omega_max dt ~ 63, 630, 6300),
and, for context, dopri5 at its default tolerances.

Each configuration is run `--repeats` times, round robin (median; default 3), with
`--summary-json -` and `--threads 1`; its wall_seconds covers loading the scene,
building the model, integrating and writing the trajectory, so a one-step run of
the same scene is timed too and reported as the fixed overhead, and the figure
per simulated second is given both raw and with that overhead taken off.

usage: implicit_grid.py [--physim PATH] [--repeats N] [--json OUT] [--size N]
"""
import argparse
import json
import math
import pathlib
import statistics
import subprocess
import sys
import tempfile

import numpy as np

try:
    import scipy.sparse as sparse
    import scipy.sparse.linalg as sparse_linalg
except ImportError:
    sys.exit("implicit_grid.py needs scipy in this interpreter: "
             f"{sys.executable} -m pip install scipy (tools/bench/run_adaptive does this)")

REPO = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_PHYSIM = REPO / "build-bench" / "app" / "physim"

SPACING = 0.01       # [m]
MASS = 1.0e-3        # [kg]
STIFFNESS = 1.0e6    # [N/m]
GRAVITY = -9.81      # [m/s^2], along z
RATE = 10.0          # [Hz] samples per simulated second (dt is rounded to fit 1/RATE)
RK4_STABILITY = 2.8  # omega dt for rk4, just inside its imaginary-axis limit 2 sqrt(2)
IMPLICIT_STEPS = (1.0e-3, 1.0e-2, 1.0e-1)  # [s] implicit_euler's steps


def grid(size):
    """Particle positions (row-major, row 0 on top), springs as index pairs, and
    the fixed flags (the top row)."""
    positions = [(SPACING * i, 0.0, -SPACING * j) for j in range(size) for i in range(size)]
    springs = []
    for j in range(size):
        for i in range(size):
            p = j * size + i
            if i + 1 < size:
                springs.append((p, p + 1))
            if j + 1 < size:
                springs.append((p, p + size))
    fixed = [j == 0 for j in range(size) for _ in range(size)]
    return positions, springs, fixed


def write_scene(path, size, duration):
    positions, springs, fixed = grid(size)
    lines = [
        f"# Written by tools/bench/implicit_grid.py: {size} x {size} particles {SPACING} m apart, "
        f"{MASS} kg each, structural springs k = {STIFFNESS:g} N/m, top row fixed.",
        f"name: stiff_grid_{size}",
        f"duration: {duration!r}",
        "solver: {integrator: implicit_euler, dt: 1.0e-3}",
        f"output: {{rate: {RATE!r}}}",
        f"gravity: [0, 0, {GRAVITY!r}]",
        "particles:",
    ]
    for (x, y, z), is_fixed in zip(positions, fixed):
        extra = ", fixed: true" if is_fixed else ""
        lines.append(f"  - {{position: [{x!r}, {y!r}, {z!r}], mass: {MASS!r}{extra}}}")
    lines.append("springs:")
    for a, b in springs:
        lines.append(f"  - {{between: [{a}, {b}], stiffness: {STIFFNESS!r}}}")
    path.write_text("\n".join(lines) + "\n")
    return len(positions), len(springs)


def omega_max(size):
    """sqrt of the largest eigenvalue of M^-1 K over the free coordinates, K the
    springs' stiffness at rest length: sum over springs of k (e_a - e_b)(e_a - e_b)^T
    (x) u u^T, u the unit vector along the spring."""
    positions, springs, fixed = grid(size)
    x = np.array(positions)
    rows, cols, vals = [], [], []
    for a, b in springs:
        u = x[b] - x[a]
        u /= np.linalg.norm(u)
        block = STIFFNESS * np.outer(u, u)
        for p, q, sign in ((a, a, 1.0), (b, b, 1.0), (a, b, -1.0), (b, a, -1.0)):
            for r in range(3):
                for c in range(3):
                    if block[r, c] != 0.0:
                        rows.append(3 * p + r)
                        cols.append(3 * q + c)
                        vals.append(sign * block[r, c])
    n = 3 * len(positions)
    stiffness = sparse.csr_matrix((vals, (rows, cols)), shape=(n, n))
    free = np.repeat(~np.array(fixed), 3)
    reduced = stiffness[free][:, free]
    largest = sparse_linalg.eigsh(reduced, k=1, which="LA", return_eigenvectors=False)[0]
    return math.sqrt(largest / MASS)


def run(physim, scene, workdir, overrides):
    """One `physim run`; returns its summary."""
    cmd = [str(physim), "run", str(scene), "-o", str(workdir / "grid.h5"), "--summary-json", "-",
           "--threads", "1", "--quiet"]
    for override in overrides:
        cmd += ["--set", override]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {proc.returncode}: {proc.stderr.strip()}")
    return json.loads(proc.stdout)


def measure_all(physim, scene, workdir, configurations, repeats):
    """Runs every (integrator, dt, duration) configuration `repeats` times, round
    robin (so load that comes and goes on a shared machine spreads over all of
    them alike), plus each one's one-step run (load, model, two samples written)
    as its fixed overhead; returns one result per configuration, with medians."""
    runs = {i: [] for i in range(len(configurations))}
    overheads = {i: [] for i in range(len(configurations))}
    for _ in range(repeats):
        for i, (integrator, dt, duration) in enumerate(configurations):
            base = [f"solver.integrator={integrator}", f"solver.dt={dt!r}"]
            runs[i].append(run(physim, scene, workdir, base + [f"duration={duration!r}"]))
            overheads[i].append(run(physim, scene, workdir, base + [f"duration={dt!r}"])["wall_seconds"])
    results = []
    for i, (integrator, dt, duration) in enumerate(configurations):
        summaries = runs[i]
        wall = statistics.median(s["wall_seconds"] for s in summaries)
        overhead = statistics.median(overheads[i])
        last = summaries[-1]
        results.append({
            "integrator": integrator, "adaptive": last["adaptive"], "dt_requested": dt, "dt": last["dt"],
            "mean_step": duration / last["accepted_steps"], "duration": duration,
            "accepted_steps": last["accepted_steps"], "rejected_steps": last["rejected_steps"],
            "rhs_evaluations": last["rhs_evaluations"], "status": last["status"],
            "relative_energy_drift": last["relative_energy_drift"],
            "wall_seconds": wall, "wall_seconds_all": [s["wall_seconds"] for s in summaries],
            "overhead_seconds": overhead,
            "seconds_per_simulated_second": wall / duration,
            "net_seconds_per_simulated_second": max(wall - overhead, 0.0) / duration,
        })
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--physim", default=str(DEFAULT_PHYSIM))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--size", type=int, default=64, help="particles per grid side")
    parser.add_argument("--rk4-duration", type=float, default=0.1, help="[s] simulated by rk4")
    parser.add_argument("--implicit-duration", type=float, default=0.5, help="[s] simulated by implicit_euler")
    parser.add_argument("--dopri5-duration", type=float, default=0.02, help="[s] simulated by dopri5")
    parser.add_argument("--json", help="write every figure to this file")
    args = parser.parse_args()

    omega = omega_max(args.size)
    rk4_dt = RK4_STABILITY / omega
    with tempfile.TemporaryDirectory() as tmp:
        workdir = pathlib.Path(tmp)
        scene = workdir / "stiff_grid.yaml"
        particles, springs = write_scene(scene, args.size, args.implicit_duration)
        configurations = [("rk4", rk4_dt, args.rk4_duration)]
        configurations += [("implicit_euler", dt, args.implicit_duration) for dt in IMPLICIT_STEPS]
        # For context: the default adaptive method at its default tolerances
        # (rtol 1e-6, atol 1e-9), started at rk4's step.
        configurations.append(("dopri5", rk4_dt, args.dopri5_duration))
        results = measure_all(args.physim, scene, workdir, configurations, args.repeats)
    baseline = results[0]["seconds_per_simulated_second"]
    baseline_net = results[0]["net_seconds_per_simulated_second"]
    for r in results:
        r["speedup_vs_rk4"] = baseline / r["seconds_per_simulated_second"]
        r["net_speedup_vs_rk4"] = (baseline_net / r["net_seconds_per_simulated_second"]
                                   if r["net_seconds_per_simulated_second"] > 0 else None)

    print(f"## Implicit Euler on a {args.size} x {args.size} stiff spring grid\n")
    print(f"{particles} particles ({args.size} fixed), {springs} springs k = {STIFFNESS:g} N/m, m = {MASS} kg; "
          f"omega_max = {omega:.1f} rad/s (2 sqrt(k/m) = {2 * math.sqrt(STIFFNESS / MASS):.1f}); "
          f"rk4 stable step 2.8/omega_max = {rk4_dt:.4e} s. Medians of {args.repeats} `physim run` "
          "(--threads 1); 'net' takes off the one-step run's wall time (load, model, output).\n")
    print("| integrator | step [s] | ω_max step | simulated [s] | steps | wall [s] | s per simulated s "
          "| net s per simulated s | speed-up vs rk4 (net) | energy drift |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        net = r["net_speedup_vs_rk4"]
        name = r["integrator"] + (" (adaptive, mean step)" if r["adaptive"] != "none" else "")
        print(f"| {name} | {r['mean_step']:.4g} | {omega * r['mean_step']:.3g} | {r['duration']:g} "
              f"| {r['accepted_steps']} | {r['wall_seconds']:.3f} | {r['seconds_per_simulated_second']:.3g} "
              f"| {r['net_seconds_per_simulated_second']:.3g} | {r['speedup_vs_rk4']:.1f}× "
              f"({'–' if net is None else f'{net:.1f}×'}) | {r['relative_energy_drift']:.3g} |")
    if args.json:
        out = {"size": args.size, "particles": particles, "springs": springs, "omega_max": omega,
               "rk4_dt": rk4_dt, "repeats": args.repeats, "results": results}
        pathlib.Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        pathlib.Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
