#!/usr/bin/env python3
"""Estimate accuracy: physim's memory and output estimates against the truth.

For every shipped scene (scenes/*.yaml) this runs `physim run` once, with its
full duration unless --duration cuts it, and compares:

- memory: `estimated_memory_bytes` of --summary-json against the child's peak
  resident set (resource.getrusage(RUSAGE_CHILDREN).ru_maxrss, one child per
  process so the maximum is this run's);
- output: `estimated_output_bytes` against the bytes the run left on disk
  (OUT.h5 and its .xmf sidecar, plus frames when asked).

    tools/bench/estimates.py [--bin build/app/physim] [--duration S] [--markdown]

Ratios are estimate / actual; the CI test (tests/e2e/test_estimates.py) requires
0.75 to 1.25 for both. Runs one scene at a time (a subprocess per run, so that
RUSAGE_CHILDREN's maximum is that run's).
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]

MEASURE = r"""
import json, resource, subprocess, sys
proc = subprocess.run(sys.argv[1:], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
usage = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps({"rc": proc.returncode, "maxrss": usage.ru_maxrss * 1024,
                  "stdout": proc.stdout.decode(errors="replace"),
                  "stderr": proc.stderr.decode(errors="replace")}))
"""


def measure(command, cwd=None):
    """Runs `command` in a fresh Python child; returns rc, peak RSS [B], stdout, stderr."""
    out = subprocess.run([sys.executable, "-c", MEASURE, *command], stdout=subprocess.PIPE, check=True, cwd=cwd)
    return json.loads(out.stdout)


def tree_bytes(directory):
    """Bytes of every file under `directory` (the output, its sidecar, frames)."""
    return sum(p.stat().st_size for p in pathlib.Path(directory).rglob("*") if p.is_file())


def run_scene(binary, scene, workdir, extra):
    """One run in an empty directory (relative frame directories land there too)."""
    run_dir = workdir / scene.stem
    run_dir.mkdir()
    command = [str(pathlib.Path(binary).resolve()), "run", str(scene.resolve()), "-o", scene.stem + ".h5",
               "--summary-json", "-", "-q", "--threads", "1", *extra]
    m = measure(command, cwd=run_dir)
    written = tree_bytes(run_dir)
    shutil.rmtree(run_dir)
    try:
        summary = json.loads(m["stdout"])
    except json.JSONDecodeError:
        summary = {}
    return {
        "scene": scene.stem,
        "rc": m["rc"],
        "rss": m["maxrss"],
        "bytes": written,
        "est_memory": summary.get("estimated_memory_bytes"),
        "est_output": summary.get("estimated_output_bytes"),
        "stderr": m["stderr"].strip().splitlines()[-1:] if m["rc"] else [],
    }


def ratio(estimate, actual):
    if estimate is None or not actual:
        return float("nan")
    return estimate / actual


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default=str(ROOT / "build" / "app" / "physim"))
    parser.add_argument("--duration", type=float, default=None, help="--set duration=S for every scene")
    parser.add_argument("--scenes", nargs="*", default=None, help="scene files (default: scenes/*.yaml)")
    parser.add_argument("--json", default=None, help="write the rows as JSON to PATH")
    parser.add_argument("--markdown", action="store_true", help="print a Markdown table")
    args = parser.parse_args()
    scenes = [pathlib.Path(s) for s in args.scenes] if args.scenes else sorted((ROOT / "scenes").glob("*.yaml"))
    extra = ["--set", f"duration={args.duration}"] if args.duration else []
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for scene in scenes:
            row = run_scene(args.bin, scene, pathlib.Path(tmp), extra)
            rows.append(row)
            if not args.markdown:
                print(f"{row['scene']:24s} rc={row['rc']} rss={row['rss'] / 1e6:8.2f} MB est={(row['est_memory'] or 0) / 1e6:8.2f} MB "
                      f"({ratio(row['est_memory'], row['rss']):5.2f}x)  file={row['bytes'] / 1e3:9.1f} kB "
                      f"est={(row['est_output'] or 0) / 1e3:9.1f} kB ({ratio(row['est_output'], row['bytes']):5.2f}x) {row['stderr']}",
                      flush=True)
    if args.markdown:
        print("| scene | peak RSS | memory estimate | ratio | written | output estimate | ratio |")
        print("|---|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            print(f"| `{r['scene']}` | {r['rss'] / 1e6:.1f} MB | {(r['est_memory'] or 0) / 1e6:.1f} MB | "
                  f"{ratio(r['est_memory'], r['rss']):.2f} | {r['bytes'] / 1e3:.0f} kB | "
                  f"{(r['est_output'] or 0) / 1e3:.0f} kB | {ratio(r['est_output'], r['bytes']):.2f} |")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    memory = max(abs(ratio(r["est_memory"], r["rss"]) - 1) for r in rows)
    output = max(abs(ratio(r["est_output"], r["bytes"]) - 1) for r in rows)
    print(f"worst deviation: memory {memory:.0%}, output {output:.0%}", file=sys.stderr)


if __name__ == "__main__":
    main()
