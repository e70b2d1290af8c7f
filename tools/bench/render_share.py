"""Rendering's share of a run's wall time, through `physim run --summary-json -`.

Two scenes, written here, each run for 1 simulated second with 1280 x 720
frames at 30 fps (31 frames, samples 2) and without frames, round robin,
medians of --repeats runs:
- grid: 64 x 64 particles 1 cm apart (1 g), structural springs k = 1000 N/m,
  top row fixed, gravity, rk4 at dt = 1e-3 s (a cloth stand-in: 4096 markers,
  8064 lines);
- pile: 100 spheres of radius 5 cm in a 5 x 5 x 4 block falling under gravity
  (no planes or collisions in this build), rk4 at dt = 1e-3 s: the simulation
  costs almost nothing, so this is rendering's share at its largest;
- bodies: 100 rigid bodies (boxes, balls, capsules, cans in turn) in a 10 x 10
  grid 0.5 m apart, dropped from 0.3-0.6 m onto a floor (restitution 0.3,
  friction 0.5), some spinning, rk4 at dt = 1e-3 s.
The share is the summary's render_seconds / wall_seconds of the run with frames;
the extra wall time against the run without frames is reported too.

usage: render_share.py [--physim PATH] [--repeats N] [--json OUT] [--only NAME]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[2]


def grid_scene(n=64):
    lines = ["duration: 1.0", "gravity: [0, 0, -9.81]", "solver: {integrator: rk4, dt: 1.0e-3}",
             "output: {rate: 30}", "particles:"]
    for j in range(n):
        for i in range(n):
            fixed = ", fixed: true" if j == 0 else ""
            lines.append(f"  - {{position: [{0.01 * i:.2f}, 0, {1.0 - 0.01 * j:.2f}], mass: 1.0e-3{fixed}}}")
    lines.append("springs:")
    for j in range(n):
        for i in range(n):
            p = j * n + i
            if i + 1 < n:
                lines.append(f"  - {{between: [{p}, {p + 1}], stiffness: 1000.0}}")
            if j + 1 < n:
                lines.append(f"  - {{between: [{p}, {p + n}], stiffness: 1000.0}}")
    return "\n".join(lines) + "\n"


def pile_scene():
    lines = ["duration: 1.0", "gravity: [0, 0, -9.81]", "solver: {integrator: rk4, dt: 1.0e-3}",
             "output: {rate: 30}", "particles:"]
    for k in range(100):
        x, y, z = 0.11 * (k % 5), 0.11 * ((k // 5) % 5), 5.0 + 0.1 * (k // 25)
        lines.append(f"  - {{position: [{x:.2f}, {y:.2f}, {z:.2f}], radius: 0.05}}")
    return "\n".join(lines) + "\n"


def bodies_scene():
    lines = ["duration: 1.0", "gravity: [0, 0, -9.81]", "solver: {integrator: rk4, dt: 1.0e-3}",
             "output: {rate: 30}", "planes:", "  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.3, friction: 0.5}",
             "rigid_bodies:"]
    shapes = ["shape: box, size: [0.2, 0.15, 0.1]", "shape: sphere, size: 0.06",
              "shape: capsule, size: [0.04, 0.15]", "shape: cylinder, size: [0.04, 0.15]"]
    for k in range(100):
        x, y, z = 0.5 * (k % 10), 0.5 * (k // 10), 0.3 + 0.03 * (k % 11)
        lines.append(f"  - {{name: b{k}, {shapes[k % 4]}, density: 500.0, position: [{x:.2f}, {y:.2f}, {z:.2f}], "
                     f"angular_velocity: [{(k % 3) - 1}, {(k % 5) - 2}, 1]}}")
    return "\n".join(lines) + "\n"


def run(physim, scene, folder, frames):
    args = [physim, "run", scene, "-o", str(folder / "out.h5"), "--summary-json", "-", "--threads", "1", "--quiet"]
    if frames:
        args += ["--frames", str(folder / "frames"), "--set", "output.frames.size=[1280, 720]",
                 "--set", "output.frames.fps=30"]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--physim", default=str(REPO / "build" / "app" / "physim"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json")
    parser.add_argument("--only", help="one scene: grid_64x64, pile_100_spheres or bodies_100_on_floor")
    args = parser.parse_args()
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        scenes = (("grid_64x64", grid_scene()), ("pile_100_spheres", pile_scene()),
                  ("bodies_100_on_floor", bodies_scene()))
        for name, text in scenes:
            if args.only and name != args.only:
                continue
            scene = folder / f"{name}.yaml"
            scene.write_text(text)
            with_frames, without = [], []
            for _ in range(args.repeats):
                with_frames.append(run(args.physim, scene, folder, True))
                without.append(run(args.physim, scene, folder, False))
            wall = statistics.median(s["wall_seconds"] for s in with_frames)
            render = statistics.median(s["render_seconds"] for s in with_frames)
            plain = statistics.median(s["wall_seconds"] for s in without)
            results[name] = {
                "frames": with_frames[0]["frames"],
                "wall_seconds_with_frames": round(wall, 3),
                "render_seconds": round(render, 3),
                "ms_per_frame_in_run": round(1000 * render / with_frames[0]["frames"], 1),
                "render_share": round(render / wall, 3),
                "wall_seconds_without_frames": round(plain, 3),
                "slowdown": round(wall / plain, 2),
            }
    text = json.dumps(results, indent=2)
    print(text)
    if args.json:
        pathlib.Path(args.json).write_text(text + "\n")


if __name__ == "__main__":
    main()
