"""End-to-end: rigid bodies under xpbd (pbd/body_projector.hpp) through `physim run`.

The body prediction and contacts keep no state outside y (contacts are found
anew every substep), so a run stopped by SIGTERM and resumed from its
checkpoint holds the same bits as an uninterrupted one; and every body pass is
serial in a fixed order, so 1 and 2 threads write the same bytes."""
import signal
import subprocess
import time

import h5py
import numpy as np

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


def datasets(path):
    """Every dataset but the checkpoint's, as bytes by name."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.startswith("physim/checkpoint"):
                value = obj[()]
                data = value.tolist() if obj.dtype.kind == "O" else np.asarray(value).tobytes()
                out[name] = (obj.shape, obj.dtype.str, data)
        f.visititems(visit)
    return out


def test_xpbd_bodies_resume_bit_for_bit(physim_bin, tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE)
    whole = tmp_path / "whole.h5"
    proc = subprocess.run([physim_bin, "run", scene, "-o", whole, "-q"], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    partial = tmp_path / "cut.h5.partial"
    run = subprocess.Popen([physim_bin, "run", scene, "-o", "cut.h5", "--flush-interval", "0.02"], cwd=tmp_path,
                           stderr=subprocess.PIPE, text=True)
    while run.poll() is None:
        try:
            with h5py.File(partial, "r") as f:
                rows = f["particles/points/position/time"].shape[0]
        except (OSError, KeyError):
            rows = 0
        if rows >= 0.2 * (10 * 50 + 1):
            run.send_signal(signal.SIGTERM)
            break
        time.sleep(0.005)
    _, stderr = run.communicate(timeout=120)
    assert run.returncode == 75, f"exit {run.returncode} (finished before the signal?)\n{stderr}"
    proc = subprocess.run([physim_bin, "run", scene, "--resume", partial, "-q"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    a, b = datasets(whole), datasets(tmp_path / "cut.h5")
    assert a.keys() == b.keys()
    differing = [name for name in a if a[name] != b[name]]
    assert not differing, f"datasets differ after resume: {differing}"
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
