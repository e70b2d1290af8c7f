"""End-to-end: rigid bodies through `physim run` into /particles/rigid_bodies.
Orientation read back from HDF5 rotates body vectors as the analytic motion
does; the time-independent datasets hold the closed-form mass properties; the
energies include rotation; two runs give identical bytes."""
import math
import os
import subprocess

import h5py
import numpy as np
import pytest
import yaml

from resume_support import assert_same_datasets, run_until_sigterm
import test_run  # SANITIZED_DURATIONS: the scenes it shortens under the sanitizers

# A sphere (isotropic inertia: omega stays constant exactly) spinning at 2 rad/s
# about (1, 1, 1)/sqrt(3) while it drifts, next to a box.
SPIN = """\
duration: 2.0
solver: {integrator: dopri5, rtol: 1.0e-10, atol: 1.0e-13}
output: {rate: 50}
rigid_bodies:
  - {name: ball, shape: sphere, size: 0.2, mass: 3.0, position: [0, 0, 1], velocity: [0.5, 0, 0],
     angular_velocity: [1.1547005383792517, 1.1547005383792517, 1.1547005383792517]}
  - {name: crate, shape: box, size: [1.0, 0.5, 0.25], density: 500, position: [3, 0, 0],
     orientation: [0.7071067811865476, 0, 0, 0.7071067811865476], angular_velocity: [0, 0, 0.5]}
"""


def run(binary, scene_text, tmp_path, name="out.h5"):
    scene = tmp_path / "scene.yaml"
    scene.write_text(scene_text)
    out = tmp_path / name
    proc = subprocess.run([binary, "run", scene, "-o", out], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    return out


def rotation(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rodrigues(axis, angle, v):
    axis = np.asarray(axis) / np.linalg.norm(axis)
    return (v * math.cos(angle) + np.cross(axis, v) * math.sin(angle)
            + axis * np.dot(axis, v) * (1 - math.cos(angle)))


def test_orientation_read_back_rotates_a_body_vector_as_the_analytic_spin(physim_bin, tmp_path):
    out = run(physim_bin, SPIN, tmp_path)
    with h5py.File(out, "r") as f:
        g = f["particles/rigid_bodies"]
        t = g["orientation/time"][:]
        q = g["orientation/value"][:]
        assert q.shape == (len(t), 2, 4)
        assert g["orientation/value"].attrs["components"] == "w x y z"
        for k in range(len(t)):
            world = rotation(q[k, 0]) @ np.array([1.0, 0.0, 0.0])
            expected = rodrigues([1, 1, 1], 2.0 * t[k], np.array([1.0, 0.0, 0.0]))
            # dopri5 at rtol 1e-10 over ~100 steps: errors of order 1e-9; 1e-7 is a
            # bound that a rotation taken the wrong way (R^T for R) misses by 1.
            assert np.linalg.norm(world - expected) < 1e-7, t[k]
        # The crate turns about z at 0.5 rad/s from 90 degrees: its body x points along
        # world (cos, sin) of pi/2 + 0.5 t.
        x_axis = rotation(q[-1, 1]) @ np.array([1.0, 0.0, 0.0])
        angle = math.pi / 2 + 0.5 * t[-1]
        assert np.allclose(x_axis, [math.cos(angle), math.sin(angle), 0.0], atol=1e-7)
        # Positions and velocities in the same layout as the particles' (value[T][B][3]).
        x = g["position/value"][:]
        assert np.allclose(x[-1, 0], [0.5 * t[-1], 0, 1], atol=1e-9)
        assert np.allclose(g["velocity/value"][-1, 0], [0.5, 0, 0], atol=1e-12)
        assert np.allclose(g["angular_velocity/value"][-1, 0], [1.1547005383792517] * 3, atol=1e-9)


def test_time_independent_datasets_hold_the_mass_properties(physim_bin, tmp_path):
    out = run(physim_bin, SPIN, tmp_path)
    with h5py.File(out, "r") as f:
        g = f["particles/rigid_bodies"]
        assert [n.decode() if isinstance(n, bytes) else n for n in g["name"][:]] == ["ball", "crate"]
        assert [s.decode() if isinstance(s, bytes) else s for s in g["shape"][:]] == ["sphere", "box"]
        m_box = 500 * 1.0 * 0.5 * 0.25
        assert np.allclose(g["mass"][:], [3.0, m_box], rtol=1e-15)
        assert g["mass"].attrs["unit"] == b"kg"  # H5MD: fixed-length ASCII
        inertia = g["inertia"][:]
        assert inertia.shape == (2, 3, 3)
        assert np.allclose(inertia[0], np.eye(3) * 0.4 * 3.0 * 0.2 ** 2, rtol=1e-15)
        assert np.allclose(np.diag(inertia[1]), m_box / 12 * np.array([0.5 ** 2 + 0.25 ** 2, 1 + 0.25 ** 2, 1.25]),
                           rtol=1e-15)
        assert np.allclose(g["size"][:], [[0.2, 0, 0], [1.0, 0.5, 0.25]])
        # The particles' group holds no points: this scene has none.
        assert "points" not in f["particles"]


def test_energies_and_momenta_include_translation_and_rotation(physim_bin, tmp_path):
    out = run(physim_bin, SPIN, tmp_path)
    with h5py.File(out, "r") as f:
        ke = f["observables/kinetic_energy/value"][:]
        lin = f["observables/linear_momentum/value"][:]
        ang = f["observables/angular_momentum/value"][:]
        inertia = f["particles/rigid_bodies/inertia"][:]
    w_ball = np.full(3, 1.1547005383792517)
    m_box = 500 * 0.125
    # The crate's world inertia about z is its body I_zz whatever its turn about z.
    expected = 0.5 * 3.0 * 0.25 + 0.5 * w_ball @ inertia[0] @ w_ball + 0.5 * inertia[1][2, 2] * 0.25
    assert ke[0] == pytest.approx(expected, rel=1e-14)
    assert np.allclose(ke, ke[0], rtol=1e-9)
    assert np.allclose(lin[0], [1.5, 0, 0], rtol=1e-15)
    # About the origin: L_ball + L_crate + x_ball x P_ball, x_ball x P = (0, 0, 1) x (1.5, 0, 0).
    l_expected = inertia[0] @ w_ball + np.array([0, 0, inertia[1][2, 2] * 0.5]) + np.array([0, 1.5, 0])
    assert np.allclose(ang[0], l_expected, rtol=1e-14)
    assert np.allclose(ang, ang[0], atol=1e-12)
    assert m_box > 0


def test_two_runs_give_identical_bytes(physim_bin, tmp_path):
    a = run(physim_bin, SPIN, tmp_path, "a.h5")
    b = run(physim_bin, SPIN, tmp_path, "b.h5")
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("scene", ["tumbling_box", "spinning_top", "crate_ball_spring", "crates_on_floor",
                                   "ten_box_stack", "dominoes", "mixed_pile"])
def test_shipped_rigid_scenes_run(source_dir, scene):
    # test_run.py::test_every_scene_runs_to_a_complete_h5md_file runs every scene in
    # scenes/ in full, checks the complete file and, where the scene has rigid bodies,
    # that the orientations stay unit quaternions; running them here again cost 110 s
    # under the sanitizers. Here: each is shipped, has bodies (so that check applies)
    # and is not among the scenes it shortens under the sanitizers.
    text = yaml.safe_load((source_dir / "scenes" / f"{scene}.yaml").read_text())
    assert text.get("rigid_bodies")
    assert scene not in test_run.SANITIZED_DURATIONS


def test_study_refuses_rigid_bodies_rather_than_measuring_nothing(physim_bin, source_dir, tmp_path):
    # Its metrics compare particle states; a zero error for bodies would be a lie.
    proc = subprocess.run([physim_bin, "study", source_dir / "scenes" / "tumbling_box.yaml"], capture_output=True,
                          text=True, timeout=60, cwd=tmp_path)
    assert proc.returncode == 2
    assert "does not measure rigid bodies" in proc.stderr
    assert proc.stdout == ""


def test_frames_of_a_rigid_scene_are_written(physim_bin, source_dir, tmp_path):
    # A run with bodies and frames works.
    proc = subprocess.run([physim_bin, "run", source_dir / "scenes" / "crate_ball_spring.yaml", "-o", tmp_path / "o.h5",
                           "--frames", tmp_path / "frames", "--quiet", "--set", "duration=0.2"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert len(list((tmp_path / "frames").glob("*.png"))) == 7


def test_a_body_on_a_too_stiff_spring_fails_with_exit_5(physim_bin, tmp_path):
    # euler at dt = 0.05 s on omega = sqrt(k/m) = 3e4 rad/s: the energy watch stops it.
    scene = """\
duration: 1.0
solver: {integrator: euler, dt: 0.05}
output: {rate: 20}
particles:
  - {name: hook, position: [0, 0, 2], fixed: true}
rigid_bodies:
  - {name: ball, shape: sphere, size: 0.1, mass: 0.01, position: [0.3, 0, 1.5], angular_velocity: [0, 0, 1]}
springs:
  - {between: [hook, {body: ball, anchor: [0, 0, 0.1]}], stiffness: 1.0e7, rest_length: 0.1}
"""
    path = tmp_path / "stiff.yaml"
    path.write_text(scene)
    proc = subprocess.run([physim_bin, "run", path, "-o", tmp_path / "o.h5"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 5
    assert "divergence" in proc.stderr and "implicit_euler does not take rigid bodies" in proc.stderr
    with h5py.File(tmp_path / "o.h5.partial", "r") as f:
        assert f["physim"].attrs["exit_code"] == 5


def test_the_stiffness_hint_names_the_scene_index_of_a_spring_after_body_springs(physim_bin, tmp_path):
    # springs[0] has a body end and is kept apart from the particle springs; the
    # unstable particle spring is still springs[1] of the scene.
    scene = """\
duration: 1.0
solver: {integrator: rk4, dt: 0.01}
particles:
  - {name: hook, position: [0, 0, 2], fixed: true}
  - {name: a, position: [0, 0, 1]}
rigid_bodies:
  - {name: ball, shape: sphere, size: 0.1, mass: 1, position: [1, 0, 1]}
springs:
  - {between: [hook, {body: ball}], stiffness: 10}
  - {between: [hook, a], stiffness: 1.0e8}
"""
    path = tmp_path / "stiff.yaml"
    path.write_text(scene)
    proc = subprocess.run([physim_bin, "run", path, "-o", tmp_path / "o.h5"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 5
    assert "springs[1] between 'hook' and 'a'" in proc.stderr


def test_contact_runs_are_identical_on_one_and_two_threads(physim_bin, source_dir, tmp_path):
    outs = []
    for threads in (1, 2):
        out = tmp_path / f"t{threads}.h5"
        proc = subprocess.run([physim_bin, "run", source_dir / "scenes" / "crates_on_floor.yaml", "-o", out,
                               "--threads", str(threads), "--set", "duration=1"], capture_output=True, text=True,
                              timeout=120)
        assert proc.returncode == 0, proc.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]


def test_a_pile_run_twice_gives_identical_bytes(physim_bin, source_dir, tmp_path):
    # 100 bodies in contact: broad-phase pairs, manifolds and warm starts all in a
    # fixed order, so the file is the same byte for byte.
    outs = []
    for name in ("a.h5", "b.h5"):
        out = tmp_path / name
        proc = subprocess.run([physim_bin, "run", source_dir / "scenes" / "mixed_pile.yaml", "-o", out,
                               "--set", "duration=1.5"], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        outs.append(out.read_bytes())
    assert outs[0] == outs[1]


def test_resume_with_a_warm_started_contact_cache_equals_the_uninterrupted_run(physim_bin, source_dir, tmp_path):
    # The ten-box stack rests on warm-started impulses: a resumed run must get the
    # cache from the checkpoint (/physim/checkpoint/contact_cache) to continue
    # bit for bit. SIGTERM once the partial file holds a fifth of the samples (4 s).
    # Under the sanitizers the run is 8 s cut at its half: the cut still comes at
    # 4 s, on the settled stack, and the two runs cost 16 s of simulated time, not 40.
    scene = source_dir / "scenes" / "ten_box_stack.yaml"
    duration, fraction = (8, 0.5) if os.environ.get("PHYSIM_SANITIZED") else (20, 0.2)
    extra = ["--set", f"duration={duration}"]
    whole = tmp_path / "whole.h5"
    proc = subprocess.run([physim_bin, "run", scene, "-o", whole, "-q", *extra], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    partial = run_until_sigterm(physim_bin, scene, tmp_path, "particles/rigid_bodies/position/time",
                                fraction * (duration * 50 + 1), extra)
    with h5py.File(partial, "r") as f:
        cache = f["physim/checkpoint/contact_cache"][:]
        assert cache[0] == 40  # 4 points on the floor and under each of the 9 boxes above
    proc = subprocess.run([physim_bin, "run", scene, "--resume", partial, "-q", *extra], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert_same_datasets(whole, tmp_path / "cut.h5")
