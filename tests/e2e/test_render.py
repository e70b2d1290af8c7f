"""End-to-end: PNG frames from `physim run` and `physim render`, headless (no
display variable), byte-identical between the two paths and across llvmpipe
thread counts, exact --range selections, and clear failures."""
import hashlib
import json
import os
import pathlib
import re
import subprocess

import h5py
import pytest
from PIL import Image

BIN = os.environ.get("PHYSIM_BIN", "physim")
EXIT_USAGE, EXIT_IO = 2, 4

# A pendulum on a spring, sampled at 60 Hz and framed at 24 fps: most frames
# fall between samples (Hermite interpolation), every 5th sample is a frame.
SCENE = """\
duration: 0.5
gravity: [0, 0, -9.81]
solver: {integrator: rk4, dt: 1.0e-3}
output:
  rate: 60
  frames: {dir: frames, fps: 24, size: [48, 32], samples: 2}
particles:
  - {name: pivot, position: [0, 0, 1], radius: 0.05, fixed: true}
  - {name: bob, position: [0.6, 0, 1], radius: 0.1}
  - {name: tail, position: [1.0, 0, 0.9]}
springs:
  - {between: [pivot, bob], stiffness: 200.0}
  - {between: [bob, tail], stiffness: 50.0}
"""
FRAMES = 13  # k/24 <= 0.5 for k = 0..12


def headless_env(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env.update(extra)
    return env


def physim(*args, cwd, env=None, code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300,
                          env=env or headless_env())
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


def digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(pathlib.Path(folder).iterdir())}


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory):
    """One run with frames: (directory, trajectory path, summary)."""
    d = tmp_path_factory.mktemp("render")
    (d / "scene.yaml").write_text(SCENE)
    proc = physim("run", "scene.yaml", "-o", "out.h5", "--summary-json", "-", cwd=d, code=0)
    return d, d / "out.h5", json.loads(proc.stdout)


def test_run_writes_one_png_per_frame_with_provenance(trajectory):
    d, out, summary = trajectory
    names = sorted(p.name for p in (d / "frames").iterdir())
    assert names == [f"frame_{k:06d}.png" for k in range(FRAMES)]
    assert summary["frames"] == FRAMES and summary["render_seconds"] > 0
    with h5py.File(out) as f:
        sha = f["parameters"].attrs["scene_sha256"]
        sha = sha.decode() if isinstance(sha, bytes) else str(sha)
    for k in (0, 5, 12):
        image = Image.open(d / "frames" / f"frame_{k:06d}.png")
        assert image.size == (48, 32) and image.mode == "RGB"
        assert image.text["physim:scene_sha256"] == sha
        assert image.text["physim:frame"] == str(k)
        assert float(image.text["physim:time"]) == k / 24
        assert image.text["Software"].startswith("physim ")
        assert len(image.getcolors(maxcolors=48 * 32)) > 10  # sky, spheres, lines: not blank


def test_render_reproduces_the_run_frames_byte_for_byte(trajectory, tmp_path):
    d, out, _ = trajectory
    physim("render", out, "--frames", tmp_path / "again", "--quiet", cwd=tmp_path, code=0)
    assert digests(tmp_path / "again") == digests(d / "frames")


def test_frames_move_between_samples(trajectory):
    d, _, _ = trajectory
    hashes = list(digests(d / "frames").values())
    assert len(set(hashes)) == FRAMES  # the bob swings: every frame differs


def test_range_renders_exactly_the_requested_frames(trajectory, tmp_path):
    d, out, _ = trajectory
    physim("render", out, "--frames", tmp_path / "part", "--range", "3-7", "--quiet", cwd=tmp_path, code=0)
    part = digests(tmp_path / "part")
    assert sorted(part) == [f"frame_{k:06d}.png" for k in range(3, 8)]
    full = digests(d / "frames")
    assert all(part[name] == full[name] for name in part)
    # One frame, and a re-run of a range into the same directory: same bytes, no leftovers.
    physim("render", out, "--frames", tmp_path / "part", "--range", "12", "--quiet", cwd=tmp_path, code=0)
    physim("render", out, "--frames", tmp_path / "part", "--range", "3-7", "--quiet", cwd=tmp_path, code=0)
    again = digests(tmp_path / "part")
    assert sorted(again) == sorted(part) + ["frame_000012.png"]
    assert all(again[name] == full[name] for name in again)


@pytest.mark.parametrize("bad", ["5-3", "abc", "-3", "3-", "1.5", "2-x", "0-5:0", "0-5:", "0-5:x", "0-4:-1"])
def test_bad_ranges_are_usage_errors(trajectory, tmp_path, bad):
    _, out, _ = trajectory
    proc = physim("render", out, "--frames", tmp_path / "f", f"--range={bad}", cwd=tmp_path, code=EXIT_USAGE)
    assert "--range" in proc.stderr
    assert not (tmp_path / "f").exists() or not any((tmp_path / "f").iterdir())


def test_a_range_is_clamped_to_the_shot_and_takes_a_step(trajectory, tmp_path):
    """Farm chunks: a fixed chunk size whatever the shot's length (frames 0 to 12 here)."""
    d, out, _ = trajectory
    full = digests(d / "frames")
    physim("render", out, "--frames", tmp_path / "f", "--range", "10-20", "--quiet", cwd=tmp_path, code=0)
    assert sorted(digests(tmp_path / "f")) == [f"frame_{k:06d}.png" for k in (10, 11, 12)]
    physim("render", out, "--frames", tmp_path / "g", "--range", "1-249:5", "--quiet", cwd=tmp_path, code=0)
    stepped = digests(tmp_path / "g")
    assert sorted(stepped) == [f"frame_{k:06d}.png" for k in (1, 6, 11)]
    assert all(stepped[name] == full[name] for name in stepped)
    proc = physim("render", out, "--frames", tmp_path / "h", "--range", "40-59", cwd=tmp_path, code=0)
    assert "starts after the last frame (12" in proc.stderr and "nothing to render" in proc.stderr
    assert not (tmp_path / "h").exists() or not any((tmp_path / "h").iterdir())


def test_render_reports_progress_lines_on_a_pipe_and_none_when_quiet(trajectory, tmp_path):
    _, out, _ = trajectory
    proc = physim("render", out, "--frames", tmp_path / "f", "--progress-interval", "0.0001", cwd=tmp_path, code=0)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("physim: progress: render")]
    assert lines and all(re.match(r"physim: progress: render \d+\.\d% done=\d+/13 frames frames=\d+ ", line)
                         for line in lines), proc.stderr
    quiet = physim("render", out, "--frames", tmp_path / "g", "--progress-interval", "0.0001", "-q", cwd=tmp_path,
                   code=0)
    assert quiet.stderr == ""


def test_render_needs_a_frames_directory(trajectory, tmp_path):
    _, out, _ = trajectory
    physim("render", out, cwd=tmp_path, code=EXIT_USAGE)


def test_unreadable_trajectories_are_io_errors(tmp_path):
    proc = physim("render", tmp_path / "missing.h5", "--frames", tmp_path / "f", cwd=tmp_path, code=EXIT_IO)
    assert "missing.h5" in proc.stderr
    (tmp_path / "text.h5").write_text("not hdf5")
    physim("render", tmp_path / "text.h5", "--frames", tmp_path / "f", cwd=tmp_path, code=EXIT_IO)
    with h5py.File(tmp_path / "foreign.h5", "w") as f:
        f["x"] = [1.0]
    proc = physim("render", tmp_path / "foreign.h5", "--frames", tmp_path / "f", cwd=tmp_path, code=EXIT_IO)
    assert "not a physim trajectory" in proc.stderr


def test_llvmpipe_thread_count_does_not_change_the_pixels(trajectory, tmp_path):
    _, out, _ = trajectory
    results = []
    for threads in ("0", "1", "2"):
        target = tmp_path / f"t{threads}"
        physim("render", out, "--frames", target, "--range", "4-6", "--quiet", cwd=tmp_path,
               env=headless_env(LP_NUM_THREADS=threads), code=0)
        results.append(digests(target))
    assert results[0] == results[1] == results[2]


def test_frames_flag_and_overrides_reach_both_paths(tmp_path):
    """`--frames DIR` enables frames for a scene without output.frames; `--set
    output.frames...` is recorded and honoured by `render`; an adaptive run's
    samples (dense output) give the same frames through both paths."""
    (tmp_path / "plain.yaml").write_text(
        "duration: 0.25\ngravity: [0, 0, -9.81]\n"
        "particles:\n  - {position: [0, 0, 1], velocity: [1, 0, 2], radius: 0.1}\n"
        "  - {position: [0.5, 0, 1]}\n")
    physim("run", "plain.yaml", "-o", "plain.h5", "--frames", "a", "--set", "output.frames.fps=20",
           "--set", "output.frames.size=[32, 24]", "--quiet", cwd=tmp_path, code=0)
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == [f"frame_{k:06d}.png" for k in range(6)]
    assert Image.open(tmp_path / "a" / names[0]).size == (32, 24)
    physim("render", "plain.h5", "--frames", "b", "--quiet", cwd=tmp_path, code=0)
    assert digests(tmp_path / "a") == digests(tmp_path / "b")


def test_no_frames_without_asking(tmp_path):
    (tmp_path / "plain.yaml").write_text("duration: 0.1\nparticles:\n  - {position: [0, 0, 0]}\n")
    proc = physim("run", "plain.yaml", "--summary-json", "-", cwd=tmp_path, code=0)
    assert "frames" not in json.loads(proc.stdout)
    assert not (tmp_path / "frames").exists()


def test_a_failed_run_keeps_its_frames_and_render_reads_the_partial_file(tmp_path):
    # An explicit Euler step far beyond the stability limit: the energy watch stops the run.
    (tmp_path / "unstable.yaml").write_text(
        "duration: 2.0\nsolver: {integrator: symplectic_euler, dt: 0.05}\noutput: {rate: 20}\n"
        "particles:\n  - {name: a, position: [0, 0, 0], fixed: true}\n"
        "  - {name: b, position: [1, 0, 0], velocity: [0, 1, 0]}\n"
        "springs:\n  - {between: [a, b], stiffness: 5000.0}\n")
    proc = physim("run", "unstable.yaml", "-o", "u.h5", "--frames", "a", "--quiet", cwd=tmp_path)
    assert proc.returncode == 5, proc.stderr
    partial = tmp_path / "u.h5.partial"
    assert partial.exists()
    physim("render", partial, "--frames", "b", "--quiet", cwd=tmp_path, code=0)
    assert digests(tmp_path / "a") == digests(tmp_path / "b")


def test_a_scene_without_particles_renders_its_sky_through_both_paths(tmp_path):
    # No /particles group: render takes the observables' clock.
    (tmp_path / "empty.yaml").write_text(
        "duration: 0.2\noutput: {frames: {fps: 10, size: [32, 24]}}\n")
    physim("run", "empty.yaml", "-o", "empty.h5", "--quiet", cwd=tmp_path, code=0)
    with h5py.File(tmp_path / "empty.h5") as f:
        assert "particles" not in f
    physim("render", "empty.h5", "--frames", "again", "--quiet", cwd=tmp_path, code=0)
    first = digests(tmp_path / "empty_frames")  # the default: <OUT stem>_frames beside OUT
    assert sorted(first) == [f"frame_{k:06d}.png" for k in range(3)]
    assert first == digests(tmp_path / "again")
    assert len(Image.open(tmp_path / "empty_frames" / "frame_000000.png").getcolors(maxcolors=32 * 24)) > 3


def test_a_trajectory_without_a_clock_is_an_io_error(trajectory, tmp_path):
    _, out, _ = trajectory
    broken = tmp_path / "broken.h5"
    broken.write_bytes(out.read_bytes())
    with h5py.File(broken, "a") as f:
        del f["particles"]
        del f["observables"]
    proc = physim("render", broken, "--frames", tmp_path / "f", cwd=tmp_path, code=EXIT_IO)
    assert "holds no samples" in proc.stderr
