"""End-to-end: resource limits (sim/resources.hpp). The estimates are checked
against what the run really takes: peak resident memory (VmHWM, reported as
`peak_memory_bytes` in the summary) and
the size of the file written. Limits that would be exceeded stop the run with
exit code 6 and the estimate, before anything is written.
"""
import json
import os
import pathlib
import subprocess

import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXIT_USAGE, EXIT_RESOURCE = 2, 6

# The memory estimate must be an upper bound of the measured peak, and not a
# wild one: at most MEMORY_SLACK times it (the model is per-byte-of-YAML and
# per-vector; measured 1.4x on the 20000-bead chain, 2.5x on a 2-particle scene,
# where the fixed allowances dominate a 17 MB process).
MEMORY_SLACK = 3.0
# The output estimate: an upper bound within OUTPUT_SLACK of the file's size
# (measured 1.13x; the rest is HDF5's object headers and heap slack), plus the
# estimate's fixed 96 KiB allowance, which alone exceeds a small file's 74 kB.
OUTPUT_SLACK = 1.5
OUTPUT_FIXED = 96 * 1024


def chain(n, duration=0.05):
    lines = [f"duration: {duration}", "solver: {integrator: rk4, dt: 1.0e-3}", "output: {rate: 20}",
             "gravity: [0, 0, -9.81]", "particles:"]
    lines += [f"  - {{position: [{0.01 * i}, 0, 0], mass: 0.1, fixed: {str(i == 0).lower()}}}" for i in range(n)]
    lines += ["springs:"] + [f"  - {{between: [{i}, {i + 1}], stiffness: 100.0}}" for i in range(n - 1)]
    return "\n".join(lines) + "\n"




@pytest.mark.parametrize("n,integrator,adaptive", [(2, "rk4", "none"), (10000, "rk4", "none"),
                                                    (10000, "dopri5", "embedded"),
                                                    (10000, "implicit_euler", "none")])
def test_estimates_bound_the_real_memory_and_output(tmp_path, n, integrator, adaptive):
    (tmp_path / "s.yaml").write_text(chain(n))
    args = ["run", "s.yaml", "-o", "s.h5", "-q", "--set", f"solver.integrator={integrator}",
            "--set", f"solver.adaptive={adaptive}"]
    proc = subprocess.run([BIN, *args, "--summary-json", "-"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300, check=True)
    summary = json.loads(proc.stdout)
    # physim's own VmHWM: wait4's ru_maxrss would count the forking Python process
    # that it was before its exec.
    rss = summary["peak_memory_bytes"]
    size = (tmp_path / "s.h5").stat().st_size
    memory, output = summary["estimated_memory_bytes"], summary["estimated_output_bytes"]
    # A sanitized binary (tools/sanitize.sh) carries ASan's shadow memory: its RSS says nothing about physim's.
    if not os.environ.get("PHYSIM_SANITIZED"):
        assert rss <= memory <= MEMORY_SLACK * rss, f"memory: measured {rss}, estimated {memory}"
    assert size <= output <= OUTPUT_SLACK * size + OUTPUT_FIXED, f"output: written {size}, estimated {output}"


@pytest.mark.parametrize("size,flag", [("[64, 48]", False), ("[1280, 720]", False), (None, True)])
def test_the_estimate_bounds_a_run_with_frames(tmp_path, size, flag):
    """Frames load the render module (OSMesa, libLLVM, llvmpipe's threads) and
    draw into supersampled buffers: the estimate counts both, whether frames
    come from output.frames or from --frames."""
    scene = chain(2, duration=0.05)
    frames = f"  frames: {{fps: 20, size: {size}, samples: 2}}\n"
    if flag:  # --frames alone: the default 640 x 480 at samples 2
        args = ["--frames", "f"]
    else:
        scene = scene.replace("output: {rate: 20}", "output:\n  rate: 20\n" + frames.rstrip("\n"))
        args = []
    (tmp_path / "s.yaml").write_text(scene)
    proc = subprocess.run([BIN, "run", "s.yaml", "-o", "s.h5", "-q", *args, "--summary-json", "-"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads(proc.stdout)
    assert summary["frames"] > 0
    rss, memory = summary["peak_memory_bytes"], summary["estimated_memory_bytes"]
    if not os.environ.get("PHYSIM_SANITIZED"):
        assert rss <= memory <= MEMORY_SLACK * rss, f"memory: measured {rss}, estimated {memory}"


def test_max_memory_refuses_with_the_estimate_and_writes_nothing(tmp_path):
    (tmp_path / "s.yaml").write_text(chain(1000))
    proc = subprocess.run([BIN, "run", "s.yaml", "-o", "s.h5", "--max-memory", "20M"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == EXIT_RESOURCE
    assert "needs about" in proc.stderr and "--max-memory 20M is 20 MB" in proc.stderr
    assert "1e+03 particles" in proc.stderr or "1000 particles" in proc.stderr
    assert list(tmp_path.iterdir()) == [tmp_path / "s.yaml"]
    ok = subprocess.run([BIN, "run", "s.yaml", "-o", "s.h5", "--max-memory", "1Gi", "-q"], cwd=tmp_path,
                        capture_output=True, text=True, timeout=60)
    assert ok.returncode == 0, ok.stderr
    bad = subprocess.run([BIN, "run", "s.yaml", "--max-memory", "lots"], cwd=tmp_path, capture_output=True,
                         text=True, timeout=60)
    assert bad.returncode == EXIT_USAGE and "expected a size" in bad.stderr


@pytest.mark.parametrize("duration", ["1e12", "1e300"])
def test_an_output_beyond_the_free_disk_is_refused_without_overflow(tmp_path, duration):
    (tmp_path / "s.yaml").write_text(chain(3))
    proc = subprocess.run([BIN, "run", "s.yaml", "-o", "s.h5", "--set", f"duration={duration}"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == EXIT_RESOURCE, proc.stderr
    assert "the output would take about" in proc.stderr and "are free in" in proc.stderr
    assert list(tmp_path.iterdir()) == [tmp_path / "s.yaml"]
