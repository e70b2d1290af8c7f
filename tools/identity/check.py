#!/usr/bin/env python3
"""Byte identity of every shipped scene across a change that must not change behaviour.

    tools/identity/check.py record BIN MANIFEST.json   # with the binary before the change
    tools/identity/check.py compare BIN MANIFEST.json  # with the binary after it

For every scene in scenes/, physim runs it on 1 and on 2 threads, once without
frames and once with `--frames` (duration cut to the first 0.25 s for the frame runs,
which are otherwise minutes of rendering: the frames of the first quarter second are
the same pixels a full run draws there). Every file a run writes (the .h5, the
.xmf sidecar, each PNG) is hashed with SHA-256. `record` writes the hashes;
`compare` reruns and lists every file whose bytes differ, exiting 1 if any does.

The version string (physim --version) is written into the .h5: a run of a binary
with another version differs there only. Bump the version after the comparison,
or record the baseline with a binary of the same version.

Run time: about 6 minutes for all 35 scenes on 2 cores (Release build).
"""
import argparse
import concurrent.futures
import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

REPO = pathlib.Path(__file__).resolve().parents[2]
FRAME_DURATION = "0.25"


def variants():
    """(label, extra arguments, whether frames are written)."""
    return [
        ("t1", ["--threads", "1"], False),
        ("t2", ["--threads", "2"], False),
        ("t1_frames", ["--threads", "1", "--set", f"duration={FRAME_DURATION}"], True),
        ("t2_frames", ["--threads", "2", "--set", f"duration={FRAME_DURATION}"], True),
    ]


def digest(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def run_one(binary, scene, label, extra, frames):
    """Runs one scene variant in a scratch directory; returns {relative path: sha256} and the exit code."""
    with tempfile.TemporaryDirectory(prefix="physim-identity-") as scratch:
        # The scene is named as given on the command line in the output's
        # provenance: run it as scenes/NAME.yaml from a copy of scenes/, so that
        # two checkouts in different directories write the same bytes.
        work = pathlib.Path(scratch)
        shutil.copytree(scene.parent, work / "scenes")
        cmd = [binary, "run", f"scenes/{scene.name}", "-o", "out.h5", "--quiet", *extra]
        if frames:
            cmd += ["--frames", "frames"]
        proc = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        files = {}
        for path in sorted(work.rglob("*")):
            if path.is_file() and path.relative_to(work).parts[0] != "scenes":
                files[str(path.relative_to(work))] = digest(path)
        return {"exit_code": proc.returncode, "files": files}


def run_all(binary, jobs):
    scenes = sorted((REPO / "scenes").glob("*.yaml"))
    tasks = {}
    results = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for scene in scenes:
            for label, extra, frames in variants():
                key = f"{scene.stem}/{label}"
                tasks[pool.submit(run_one, binary, scene, label, extra, frames)] = key
        for future in concurrent.futures.as_completed(tasks):
            results[tasks[future]] = future.result()
            print(f"identity: {tasks[future]}: exit {results[tasks[future]]['exit_code']}", file=sys.stderr)
    return dict(sorted(results.items()))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=["record", "compare"])
    parser.add_argument("binary")
    parser.add_argument("manifest")
    parser.add_argument("--jobs", type=int, default=1,
                        help="runs at a time (default 1: the 2-thread runs then really get two cores)")
    args = parser.parse_args()
    binary = str(pathlib.Path(args.binary).resolve())
    results = run_all(binary, args.jobs)
    if args.mode == "record":
        pathlib.Path(args.manifest).write_text(json.dumps(results, indent=1) + "\n")
        print(f"identity: recorded {len(results)} runs into {args.manifest}", file=sys.stderr)
        return 0
    baseline = json.loads(pathlib.Path(args.manifest).read_text())
    differences = []
    for key in sorted(set(baseline) | set(results)):
        old, new = baseline.get(key), results.get(key)
        if old is None or new is None:
            differences.append(f"{key}: only in the {'new' if old is None else 'baseline'} runs")
            continue
        if old["exit_code"] != new["exit_code"]:
            differences.append(f"{key}: exit code {old['exit_code']} -> {new['exit_code']}")
        for name in sorted(set(old["files"]) | set(new["files"])):
            if old["files"].get(name) != new["files"].get(name):
                differences.append(f"{key}: {name} differs")
    for line in differences:
        print(f"identity: {line}")
    files = sum(len(r["files"]) for r in results.values())
    print(f"identity: {len(results)} runs, {files} files, {len(differences)} differences", file=sys.stderr)
    return 1 if differences else 0


if __name__ == "__main__":
    sys.exit(main())
