"""End-to-end: rigid bodies under xpbd (pbd/body_projector.hpp) through `physim run`.

The body prediction and contacts keep no state outside y (contacts are found
anew every substep), so a run stopped by SIGTERM and resumed from its
checkpoint holds the same bits as an uninterrupted one; and every body pass is
serial in a fixed order, so 1 and 2 threads write the same bytes."""
import subprocess

import h5py

from resume_support import assert_same_datasets, run_until_sigterm

# An 8 x 8 sheet of sphere particles on a crate, next to a ball, on a floor:
# body-plane, body-particle and (sheet edge over the ball) contacts.
SCENE = """\
duration: 10.0
gravity: [0, 0, -9.81]
solver: {integrator: xpbd, dt: 2.0e-3, substeps: 4, iterations: 2}
output: {rate: 50}
collisions: {friction: 0.4, restitution: 0}
planes:
  - {point: [0, 0, 0], normal: [0, 0, 1], restitution: 0, friction: 0.6}
rigid_bodies:
  - {name: crate, shape: box, size: [0.3, 0.3, 0.3], mass: 2.0, position: [0, 0, 0.15], friction: 0.5}
  - {name: ball, shape: sphere, size: 0.1, mass: 0.5, position: [0.4, 0, 0.1], friction: 0.5}
cloth:
  - {name: sheet, corner: [-0.3, -0.3, 0.45], size: [0.6, 0.6], resolution: [8, 8], mass: 0.2,
     stiffness: {stretch: 1000, shear: 100, bend: 1}, damping: 0.02, particle_radius: 0.02}
"""


def test_xpbd_bodies_resume_bit_for_bit(physim_bin, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE)
    whole = tmp_path / "whole.h5"
    proc = subprocess.run([physim_bin, "run", scene, "-o", whole, "-q"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    partial = run_until_sigterm(physim_bin, scene, tmp_path, "particles/points/position/time", 0.2 * (10 * 50 + 1))
    proc = subprocess.run([physim_bin, "run", scene, "--resume", partial, "-q"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert_same_datasets(whole, tmp_path / "cut.h5")
    # The sheet lies on the crate: the run is not of bodies that never touched anything.
    with h5py.File(whole, "r") as f:
        z = f["particles/points/position/value"][-1, :, 2]
        assert z.max() < 0.3 + 0.02 + 0.01 and z.max() > 0.3


def test_xpbd_bodies_one_and_two_threads_write_the_same_bytes(physim_bin, source_dir, tmp_path):
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}.h5"
        proc = subprocess.run([physim_bin, "run", source_dir / "scenes" / "cloth_on_crate_xpbd.yaml", "-o", out,
                               "--threads", str(threads), "--set", "duration=0.5"], capture_output=True, text=True,
                              timeout=120)
        assert proc.returncode == 0, proc.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]
