#!/usr/bin/env python3
"""Cost of progress output: the same run with --quiet and with plain progress
lines on a pipe, interleaved run by run (A B A B ...: the fair comparison on a
loaded machine), medians of --repeats runs each. The scene has many small steps
(the hanging chain at dt = 1e-4 s, 10 particles: about 1 us per step), where a
per-step cost would show most. Prints one JSON object.

    tools/bench/progress_bench.py [--physim build/app/physim] [--repeats 9] [--duration 60]
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--physim", default=str(REPO / "build" / "app" / "physim"))
    parser.add_argument("--repeats", type=int, default=9)
    parser.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    parser.add_argument("--interval", type=float, default=0.01,
                        help="--progress-interval of the progress runs [s] (far below the default 10 s: the worst case)")
    args = parser.parse_args()
    scene = REPO / "scenes" / "hanging_chain.yaml"
    common = ["run", str(scene), "-o", "p.h5", "--threads", "1", "--set", "solver.dt=1e-4",
              "--set", f"duration={args.duration}"]
    modes = {"quiet": ["--quiet"], "progress": ["--progress-interval", str(args.interval)]}
    times = {m: [] for m in modes}
    lines = 0
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            for mode, extra in modes.items():
                start = time.perf_counter()
                proc = subprocess.run([args.physim, *common, *extra], cwd=tmp, stderr=subprocess.PIPE, text=True,
                                      check=True)
                times[mode].append(time.perf_counter() - start)
                if mode == "progress":
                    lines = proc.stderr.count("physim: progress:")
    quiet, progress = statistics.median(times["quiet"]), statistics.median(times["progress"])
    print(json.dumps({"benchmark": "progress_overhead", "steps": round(args.duration / 1e-4),
                      "quiet_seconds": quiet, "progress_seconds": progress, "ratio": progress / quiet,
                      "progress_lines": lines, "repeats": args.repeats}))


if __name__ == "__main__":
    main()
