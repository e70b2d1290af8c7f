"""physim benchmarks: medians of repeated runs, each beside a baseline measured
in the same invocation. Not part of the test suite; CI never times these.

usage: tools/bench/run [--repeats N]
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
BUILD = REPO / "build"
PHYSIM = BUILD / "app" / "physim"


def wall(cmd, cwd, repeats):
    times = []
    for _ in range(repeats + 1):
        start = time.perf_counter()
        subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return statistics.median(times[1:])  # the first run warms the page cache


def end_to_end(repeats):
    scene = REPO / "tools" / "bench" / "tiny.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        startup = wall([PHYSIM, "--version"], tmp, repeats)
        validate = wall([PHYSIM, "validate", "-q", scene], tmp, repeats)
        run = wall([PHYSIM, "run", scene, "-o", "tiny.h5", "--threads", "1"], tmp, repeats)
    return {
        "benchmark": "end_to_end_tiny_scene",
        "repeats": repeats,
        "median_ms": {"physim --version": 1e3 * startup, "validate": 1e3 * validate, "run": 1e3 * run},
        "run_over_startup": run / startup,
        "target_ms": 20.0,
    }


def pairwise(repeats):
    proc = subprocess.run([BUILD / "tools" / "bench" / "physim_bench", str(repeats)], check=True,
                          capture_output=True, text=True)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=21)
    args = parser.parse_args()
    print(json.dumps(end_to_end(args.repeats), indent=2))
    for row in pairwise(max(5, args.repeats // 2)):
        print(json.dumps(row))


if __name__ == "__main__":
    main()
