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


def peak_rss_mb(cmd, cwd):
    """Peak resident set of one run of `cmd` [MB], from the kernel's rusage of that child."""
    proc = subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, cmd
    return usage.ru_maxrss / 1024.0  # ru_maxrss is in KiB on Linux


def interleaved_startup(binaries, repeats):
    """--version and the tiny run of several binaries, alternating run by run
    (A B A B ...), so that a change in the machine's load hits all of them alike."""
    scene = REPO / "tools" / "bench" / "tiny.yaml"
    commands = {"physim --version": lambda b: [b, "--version"],
                "run": lambda b: [b, "run", scene, "-o", "tiny.h5", "--threads", "1"]}
    times = {(b, name): [] for b in binaries for name in commands}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(repeats + 1):
            for name, make in commands.items():
                for b in binaries:
                    start = time.perf_counter()
                    subprocess.run(make(b), cwd=tmp, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                    if r > 0:  # the first round warms the page cache
                        times[(b, name)].append(time.perf_counter() - start)
    return {
        "benchmark": "startup_interleaved",
        "repeats": repeats,
        "median_ms": {str(b): {name: 1e3 * statistics.median(times[(b, name)]) for name in commands} for b in binaries},
        "load_average": os.getloadavg(),
    }


def end_to_end(repeats, physim=PHYSIM):
    scene = REPO / "tools" / "bench" / "tiny.yaml"
    with tempfile.TemporaryDirectory() as tmp:
        startup = wall([physim, "--version"], tmp, repeats)
        validate = wall([physim, "validate", "-q", scene], tmp, repeats)
        run = wall([physim, "run", scene, "-o", "tiny.h5", "--threads", "1"], tmp, repeats)
        rss = {"physim --version": peak_rss_mb([physim, "--version"], tmp),
               "run": peak_rss_mb([physim, "run", scene, "-o", "tiny.h5", "--threads", "1"], tmp)}
    return {
        "benchmark": "end_to_end_tiny_scene",
        "binary": str(physim),
        "repeats": repeats,
        "median_ms": {"physim --version": 1e3 * startup, "validate": 1e3 * validate, "run": 1e3 * run},
        "peak_rss_mb": rss,
        "run_over_startup": run / startup,
        "target_ms": 20.0,
        "load_average": os.getloadavg(),
    }


def pairwise(repeats):
    proc = subprocess.run([BUILD / "tools" / "bench" / "physim_bench", str(repeats)], check=True,
                          capture_output=True, text=True)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def constraint_chains(repeats):
    proc = subprocess.run([BUILD / "tools" / "bench" / "constraint_bench", str(repeats)], check=True,
                          capture_output=True, text=True)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeats", type=int, default=21)
    parser.add_argument("--startup-only", action="store_true", help="only the end-to-end figures")
    parser.add_argument("--compare", type=pathlib.Path, action="append", default=[],
                        help="another physim binary timed in the same run, interleaved (e.g. an older build)")
    args = parser.parse_args()
    print(json.dumps(end_to_end(args.repeats), indent=2))
    for other in args.compare:
        print(json.dumps(end_to_end(args.repeats, other), indent=2))
    if args.compare:
        print(json.dumps(interleaved_startup([PHYSIM, *args.compare], args.repeats), indent=2))
    if args.startup_only:
        return
    for row in pairwise(max(5, args.repeats // 2)):
        print(json.dumps(row))
    for row in constraint_chains(max(21, args.repeats)):
        print(json.dumps(row))


if __name__ == "__main__":
    main()
