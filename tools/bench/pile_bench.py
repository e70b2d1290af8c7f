"""100 boxes falling into a pile, dt = 2 ms: physim beside MuJoCo and PyBullet
running the same pile in this script (the bodies of tools/make_rigid_scenes.py
box_pile(): a 5 x 5 x 4 lattice of randomly sized and oriented boxes over a
floor inside four walls 2 m apart, density 500, friction 0.5).

Phases: falling (t in [0, 1] s: free fall and the first impacts) and at rest
(t in [4, 5] s, after the pile has settled). Steps per second are medians of
`--repeats` rounds, each running physim, MuJoCo and PyBullet once in turn
(interleaved, so that load from elsewhere hits all three alike; the ratios are
medians of the per-round ratios); physim's are from wall-clock differences of runs of
different durations with output at 1 Hz (so process start-up and file writing
cancel). The ratio to each engine is physim / engine. Also reported: the
largest body speed at t = 5 s in each engine (has the pile come to rest?).

usage: tools/bench/run_pile [--repeats N] [--physim BINARY]   (the wrapper makes .venv-bench)
"""
import argparse
import json
import math
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[2]
PHYSIM = REPO / "build" / "app" / "physim"
sys.path.insert(0, str(REPO / "tools"))
import make_rigid_scenes  # noqa: E402

DT = 2.0e-3
FALL = (0.0, 1.0)
REST = (4.0, 5.0)


def pile_bodies():
    """The boxes of box_pile(): (size, position, quaternion wxyz) from its YAML."""
    import yaml
    scene = yaml.safe_load(make_rigid_scenes.box_pile(duration=REST[1]))
    return scene, [(b["size"], b["position"], b["orientation"]) for b in scene["rigid_bodies"]]


# --- physim -------------------------------------------------------------------

def physim_wall(scene_path, duration, workdir):
    start = time.perf_counter()
    subprocess.run([PHYSIM, "run", scene_path, "-o", "pile.h5", "-q", "--threads", "1", "--set",
                    f"duration={duration}", "--set", "output.rate=1"], cwd=workdir, check=True)
    return time.perf_counter() - start


def physim_final_speed(workdir):
    import h5py
    with h5py.File(workdir / "pile.h5", "r") as f:
        v = f["particles/rigid_bodies/velocity/value"][-1]
    return float(np.linalg.norm(v, axis=1).max())


def bench_physim(text, repeats):
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        scene = work / "box_pile.yaml"
        scene.write_text(text)
        walls = {d: [] for d in (0.002, FALL[1], REST[0], REST[1])}
        for _ in range(repeats):
            for d in walls:
                walls[d].append(physim_wall(scene, d, work))
        speed = physim_final_speed(work)  # the last run was the 5 s one
    med = {d: statistics.median(w) for d, w in walls.items()}
    fall = (FALL[1] - FALL[0]) / DT / (med[FALL[1]] - med[0.002])
    rest = (REST[1] - REST[0]) / DT / (med[REST[1]] - med[REST[0]])
    return {"falling_steps_per_s": fall, "rest_steps_per_s": rest, "final_max_speed": speed}


# --- MuJoCo -------------------------------------------------------------------

def mjcf(bodies):
    walls = "".join(
        f'<geom type="plane" size="0 0 1" pos="{x} {y} 0" zaxis="{nx} {ny} 0" friction="0.5"/>'
        for x, y, nx, ny in ((-1, 0, 1, 0), (1, 0, -1, 0), (0, -1, 0, 1), (0, 1, 0, -1)))
    boxes = "".join(
        f'<body pos="{p[0]} {p[1]} {p[2]}" quat="{q[0]} {q[1]} {q[2]} {q[3]}"><freejoint/>'
        f'<geom type="box" size="{s[0] / 2} {s[1] / 2} {s[2] / 2}" density="500" friction="0.5"/></body>'
        for s, p, q in bodies)
    return (f'<mujoco><option timestep="{DT}" gravity="0 0 -9.81"/><worldbody>'
            f'<geom type="plane" size="0 0 1" friction="0.5"/>{walls}{boxes}</worldbody></mujoco>')


def bench_mujoco(bodies, repeats):
    import mujoco
    model = mujoco.MjModel.from_xml_string(mjcf(bodies))
    falls, rests = [], []
    speed = 0.0
    for _ in range(repeats):
        data = mujoco.MjData(model)
        steps_fall = round((FALL[1] - FALL[0]) / DT)
        start = time.perf_counter()
        for _ in range(steps_fall):
            mujoco.mj_step(model, data)
        falls.append(steps_fall / (time.perf_counter() - start))
        for _ in range(round((REST[0] - FALL[1]) / DT)):
            mujoco.mj_step(model, data)
        steps_rest = round((REST[1] - REST[0]) / DT)
        start = time.perf_counter()
        for _ in range(steps_rest):
            mujoco.mj_step(model, data)
        rests.append(steps_rest / (time.perf_counter() - start))
        speed = float(np.linalg.norm(data.qvel.reshape(-1, 6)[:, :3], axis=1).max())
    return {"version": mujoco.__version__, "falling_steps_per_s": statistics.median(falls),
            "rest_steps_per_s": statistics.median(rests), "final_max_speed": speed}


# --- PyBullet -----------------------------------------------------------------

def bench_pybullet(bodies, repeats):
    import pybullet as p
    falls, rests = [], []
    speed = 0.0
    for _ in range(repeats):
        client = p.connect(p.DIRECT)
        p.setGravity(0, 0, -9.81, physicsClientId=client)
        p.setTimeStep(DT, physicsClientId=client)
        planes = [((0, 0, 0), (0, 0, 1)), ((-1, 0, 0), (1, 0, 0)), ((1, 0, 0), (-1, 0, 0)),
                  ((0, -1, 0), (0, 1, 0)), ((0, 1, 0), (0, -1, 0))]
        for point, normal in planes:
            shape = p.createCollisionShape(p.GEOM_PLANE, planeNormal=normal, physicsClientId=client)
            body = p.createMultiBody(0, shape, basePosition=point, physicsClientId=client)
            p.changeDynamics(body, -1, lateralFriction=0.5, physicsClientId=client)
        ids = []
        for s, pos, q in bodies:
            shape = p.createCollisionShape(p.GEOM_BOX, halfExtents=[x / 2 for x in s], physicsClientId=client)
            mass = 500.0 * s[0] * s[1] * s[2]
            body = p.createMultiBody(mass, shape, basePosition=pos, baseOrientation=[q[1], q[2], q[3], q[0]],
                                     physicsClientId=client)
            p.changeDynamics(body, -1, lateralFriction=0.5, physicsClientId=client)
            ids.append(body)
        steps_fall = round((FALL[1] - FALL[0]) / DT)
        start = time.perf_counter()
        for _ in range(steps_fall):
            p.stepSimulation(physicsClientId=client)
        falls.append(steps_fall / (time.perf_counter() - start))
        for _ in range(round((REST[0] - FALL[1]) / DT)):
            p.stepSimulation(physicsClientId=client)
        steps_rest = round((REST[1] - REST[0]) / DT)
        start = time.perf_counter()
        for _ in range(steps_rest):
            p.stepSimulation(physicsClientId=client)
        rests.append(steps_rest / (time.perf_counter() - start))
        speed = max(math.sqrt(sum(c * c for c in p.getBaseVelocity(b, physicsClientId=client)[0])) for b in ids)
        p.disconnect(physicsClientId=client)
    return {"version": "3.2.7", "falling_steps_per_s": statistics.median(falls),
            "rest_steps_per_s": statistics.median(rests), "final_max_speed": speed}


def median_of(runs):
    """Per-key medians of a list of result dicts (numbers only)."""
    out = dict(runs[-1])
    for key, value in runs[-1].items():
        if isinstance(value, (int, float)) and key != "final_max_speed":
            out[key] = statistics.median(r[key] for r in runs)
    return out


def main():
    global PHYSIM
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=3,
                        help="rounds; each runs physim, MuJoCo and PyBullet once, interleaved, so that a "
                             "load that comes and goes hits every engine alike; medians over the rounds")
    parser.add_argument("--physim", type=pathlib.Path, default=PHYSIM, help="the physim binary")
    args = parser.parse_args()
    PHYSIM = args.physim.resolve()  # the runs start in a scratch directory
    scene, bodies = pile_bodies()
    text = make_rigid_scenes.box_pile(duration=REST[1])
    result = {"benchmark": "box_pile_100", "dt": DT, "repeats": args.repeats,
              "load_average_before": os.getloadavg()}
    runs = {"physim": [], "mujoco": [], "pybullet": []}
    for _ in range(args.repeats):
        runs["physim"].append(bench_physim(text, 1))
        runs["mujoco"].append(bench_mujoco(bodies, 1))
        runs["pybullet"].append(bench_pybullet(bodies, 1))
    for engine, engine_runs in runs.items():
        result[engine] = median_of(engine_runs)
    for engine in ("mujoco", "pybullet"):
        result[f"ratio_to_{engine}"] = {
            phase: statistics.median(p[phase] / e[phase] for p, e in zip(runs["physim"], runs[engine]))
            for phase in ("falling_steps_per_s", "rest_steps_per_s")}
    result["load_average_after"] = os.getloadavg()
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
