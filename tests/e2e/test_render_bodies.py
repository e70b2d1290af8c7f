"""End-to-end: rigid bodies in frames. `physim run --frames` and `physim render`
draw the same bodies at the same interpolated poses (byte-identical PNGs, also
for a range that starts between samples), bodies move and turn between frames,
and the auto camera frames them."""
import hashlib
import os
import pathlib
import subprocess

import numpy as np
import pytest
from PIL import Image

BIN = os.environ.get("PHYSIM_BIN", "physim")

# Samples at 40 Hz, frames at 30 fps: most frames fall between samples, so the
# centres are Hermite-interpolated and the orientations slerped; every 3rd
# frame meets a sample (k/30 = j/40 when 4k = 3j).
SCENE = """\
duration: 0.5
gravity: [0, 0, -9.81]
solver: {integrator: rk4, dt: 1.0e-3}
output:
  rate: 40
  frames: {dir: frames, fps: 30, size: [64, 48], samples: 2}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0.5, friction: 0.5}
rigid_bodies:
  - {name: crate, shape: box, size: [0.4, 0.3, 0.2], density: 500.0, position: [0, 0, 0.6],
     angular_velocity: [0, 0, 6.0]}
  - {name: pill, shape: capsule, size: [0.05, 0.3], density: 1000.0, position: [0.8, 0, 0.6],
     orientation: [0.9238795325112867, 0.3826834323650898, 0, 0], angular_velocity: [3, 0, 0]}
  - {name: can, shape: cylinder, size: [0.1, 0.3], density: 800.0, position: [-0.8, 0, 0.6]}
  - {name: ball, shape: sphere, size: 0.1, density: 1000.0, position: [0, 0.8, 1.0], velocity: [1.0, 0, 0]}
"""
FRAMES = 16  # k/30 <= 0.5 for k = 0..15


def env():
    return {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "PHYSIM_RENDER_MODULE")}


def physim(*args, cwd):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300, env=env())
    assert proc.returncode == 0, proc.stderr
    return proc


def digests(folder):
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(pathlib.Path(folder).iterdir())}


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("bodies")
    (d / "scene.yaml").write_text(SCENE)
    physim("run", "scene.yaml", "-o", "out.h5", "-q", cwd=d)
    return d


def test_run_and_render_give_the_same_body_frames(run_dir, tmp_path):
    ran = digests(run_dir / "frames")
    assert list(ran) == [f"frame_{k:06d}.png" for k in range(FRAMES)]
    physim("render", run_dir / "out.h5", "--frames", tmp_path / "again", "-q", cwd=tmp_path)
    assert digests(tmp_path / "again") == ran
    # A range starting between samples (frame 5 = 1/6 s lies between samples 6 and 7).
    physim("render", run_dir / "out.h5", "--frames", tmp_path / "part", "--range", "5-9", "-q", cwd=tmp_path)
    part = digests(tmp_path / "part")
    assert part == {name: ran[name] for name in part} and len(part) == 5


def test_bodies_are_drawn_and_move(run_dir):
    frames = [np.asarray(Image.open(run_dir / "frames" / f"frame_{k:06d}.png")).astype(int) for k in range(FRAMES)]
    # The bodies' green (palette::kBodyColor, g > r and g > b by 30+ levels after shading) is in every frame.
    for image in frames:
        r, g, b = image[..., 0], image[..., 1], image[..., 2]
        assert np.count_nonzero((g > r + 30) & (g > b + 15)) > 10
    # Consecutive frames differ (falling, spinning): interpolated frames are not copies of samples.
    for a, b in zip(frames, frames[1:]):
        assert np.abs(a - b).max() > 30


def test_a_trajectory_with_the_bodies_removed_is_refused(run_dir, tmp_path):
    """The scene in the file must match the file's bodies: a doctored trajectory is an I/O error."""
    import shutil
    import h5py
    doctored = tmp_path / "doctored.h5"
    shutil.copy(run_dir / "out.h5", doctored)
    with h5py.File(doctored, "r+") as f:
        del f["particles/rigid_bodies"]
    proc = subprocess.run([BIN, "render", str(doctored), "--frames", str(tmp_path / "f")], capture_output=True,
                          text=True, env=env())
    assert proc.returncode == 4, proc.stderr
    assert "rigid bodies" in proc.stderr
