"""End-to-end: collision scenes through the real binary. Contact output exists
only with a collision pass, the bouncing ball's impacts and energies match
REFERENCES.md, and the gas stays in its box with its energy."""
import os
import pathlib
import subprocess

import h5py
import numpy as np

SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BIN = os.environ.get("PHYSIM_BIN", str(SRC / "build" / "app" / "physim"))


def run(scene, tmp_path, *extra):
    out = tmp_path / "out.h5"
    proc = subprocess.run([BIN, "run", str(scene), "-o", str(out), "--quiet", *extra], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return out


def test_contact_output_only_with_collisions(tmp_path):
    with h5py.File(run(SRC / "scenes/spring_oscillator.yaml", tmp_path), "r") as f:
        assert "contact_count" not in f["observables"]
        assert "impulse" not in f["physim/solver"] and "impulses" not in f["physim/solver"]
    with h5py.File(run(SRC / "scenes/bouncing_ball.yaml", tmp_path), "r") as f:
        count = f["observables/contact_count/value"][:]
        assert count.dtype == np.int32 and count.shape == f["particles/points/position/time"].shape
        solver = f["physim/solver"]
        assert solver["impulse"].attrs["unit"] in (b"N s", "N s")
        assert solver["impulses"][:].sum() > 10


def test_bouncing_ball_energy_steps_down_by_the_restitution_loss(tmp_path):
    # Between impacts the energy is m g (r + e^(2n) H); the solver log gives the
    # impacts (steps with impulses), the samples the energy.
    with h5py.File(run(SRC / "scenes/bouncing_ball.yaml", tmp_path), "r") as f:
        t = f["observables/total_energy/time"][:]
        energy = f["observables/total_energy/value"][:]
        solver = f["physim/solver"]
        impact_times = solver["time"][:][solver["impulses"][:] > 0]
        m, g, r, h, e = 0.5, 9.81, 0.1, 1.0, 0.8
        t1 = np.sqrt(2 * h / g)
        expected_impacts = t1 * (1 + 2 * np.cumsum(e ** np.arange(0, 10)) - 2)
        np.testing.assert_allclose(impact_times[:10], expected_impacts, rtol=1e-6)
        for k in range(len(t)):
            n = int(np.searchsorted(impact_times, t[k], side="left"))
            if n > 12:
                break
            assert abs(energy[k] - m * g * (r + e ** (2 * n) * h)) <= 1e-9 * energy[0]


def test_gas_box_keeps_every_sphere_inside_and_its_energy(tmp_path):
    # Under the sanitizers (PHYSIM_SANITIZED=1) a quarter of the run (1 s took
    # 67 s there), and a quarter of the collisions: the rate is steady (6834 in
    # 1 s, 1713 in 0.25 s in Release).
    fraction = 0.25 if os.environ.get("PHYSIM_SANITIZED") else 1.0
    with h5py.File(run(SRC / "scenes/gas_box.yaml", tmp_path, "--set", f"duration={fraction}"), "r") as f:
        x = f["particles/points/position/value"][:]
        assert x.min() >= 0.01 - 1e-9 and x.max() <= 0.99 + 1e-9
        energy = f["observables/total_energy/value"][:]
        collisions = int(f["physim/solver/impulses"][:].sum())
        assert collisions > 5000 * fraction
        # 8 ulps per elastic impulse, relative to the total (as in the unit test).
        assert abs(energy[-1] - energy[0]) <= 8 * np.finfo(float).eps * collisions * energy[0]


def test_overshoot_and_response_can_be_overridden(tmp_path):
    for setting in ["collisions.overshoot=project", "collisions.response=penalty"]:
        run(SRC / "scenes/bouncing_ball.yaml", tmp_path, "--set", setting)


def test_collision_runs_are_byte_identical(tmp_path):
    for name in ["bouncing_ball", "newtons_cradle"]:
        outputs = []
        for k in range(2):
            out = tmp_path / f"{name}{k}.h5"
            proc = subprocess.run([BIN, "run", str(SRC / "scenes" / f"{name}.yaml"), "-o", str(out), "--quiet"],
                                  capture_output=True, text=True, timeout=300)
            assert proc.returncode == 0, proc.stderr
            outputs.append(out.read_bytes())
        assert outputs[0] == outputs[1], name
