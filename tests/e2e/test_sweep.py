"""End-to-end: `physim sweep` writes a manifest and runs nothing; GNU parallel runs
the points through `physim run --sweep M --index I`; `physim sweep --collect`
gathers them into a table, checked against the files and against physics.
"""
import csv
import io
import itertools
import os
import pathlib
import shutil
import subprocess

import h5py
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXIT_USAGE, EXIT_SCENE = 2, 3

# A ball released from rest at height H: its total energy is m |g| H (potential
# -m g.x, zero kinetic), and dopri5 integrates constant acceleration exactly, so
# the energy stays that to rounding. ENERGY_TOLERANCE: a few ulps of E over the
# ~10 accepted steps (relative 1e-15 each), with a 10x margin.
FREE_FALL = """duration: 1.0
solver: {integrator: dopri5}
gravity: [0, 0, -9.81]
particles:
  - {name: ball, position: [0, 0, 10], mass: 0.5}
"""
HEIGHT = 10.0
ENERGY_TOLERANCE = 1e-13
MASSES = ["0.5", "2"]
GRAVITIES = ["[0,0,-9.81]", "[0,0,-1.62]"]


def physim(*args, cwd, code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


def make_sweep(tmp_path):
    (tmp_path / "fall.yaml").write_text(FREE_FALL)
    proc = physim("sweep", "fall.yaml", "--grid", "particles[ball].mass=" + ",".join(MASSES),
                  "--grid", "gravity=" + ",".join(GRAVITIES), "--set", "output.rate=20", cwd=tmp_path, code=0)
    assert "4 points" in proc.stderr
    return tmp_path / "fall.sweep.tsv"


def test_sweep_writes_the_product_and_runs_nothing(tmp_path):
    manifest = make_sweep(tmp_path)
    assert not (tmp_path / "fall_sweep").exists() and not list(tmp_path.glob("*.h5"))
    lines = [l for l in manifest.read_text().splitlines() if not l.startswith("#")]
    expected = list(itertools.product(MASSES, GRAVITIES))  # last --grid fastest
    assert len(lines) == len(expected)
    for i, (line, (m, g)) in enumerate(zip(lines, expected)):
        assert line.split("\t") == [str(i), f"fall_sweep/fall_{i}.h5", "output.rate=20",
                                    f"particles[ball].mass={m}", f"gravity={g}"]


def test_a_sweep_under_gnu_parallel_gives_every_output_and_the_right_table(tmp_path):
    if shutil.which("parallel") is None:
        pytest.skip("GNU parallel is not installed (Debian package 'parallel', tools/setup.sh)")
    manifest = make_sweep(tmp_path)
    run = ["parallel", "--will-cite", "--joblog", "jobs.log", "--halt", "never", BIN, "run", "fall.yaml",
           "--sweep", manifest.name, "--index", "{}", "-q", ":::"]
    # First two points, then all four with --resume-failed: only the new ones run.
    subprocess.run(run + ["0", "1"], cwd=tmp_path, check=True, timeout=120)
    subprocess.run(run[:4] + ["--resume-failed"] + run[4:] + ["0", "1", "2", "3"], cwd=tmp_path, check=True,
                   timeout=120)
    log = [row for row in csv.DictReader((tmp_path / "jobs.log").open(), delimiter="\t")]
    assert sorted(int(row["Exitval"]) for row in log) == [0, 0, 0, 0]  # each point ran once
    assert len(log) == 4

    table = physim("sweep", "--collect", manifest.name, cwd=tmp_path, code=0)
    assert table.stderr == ""  # every point complete: no warning
    rows = list(csv.DictReader(io.StringIO(table.stdout)))
    assert [int(r["index"]) for r in rows] == [0, 1, 2, 3]
    for row, (m, g) in zip(rows, itertools.product(MASSES, GRAVITIES)):
        out = tmp_path / row["output"]
        assert row["status"] == "complete" and row["exit_code"] == "0" and out.exists()
        assert row["particles[ball].mass"] == m and row["gravity"] == g
        with h5py.File(out, "r") as f:
            assert f["physim"].attrs["status"] in ("complete", b"complete")
            assert int(row["samples"]) == f["particles/points/position/time"].shape[0] == 21
            assert float(row["final_energy"]) == f["observables/total_energy/value"][-1]
            assert int(row["accepted_steps"]) == f["physim/solver/time"].shape[0]
            assert list(f["parameters"].attrs["overrides"]) == ["output.rate=20", f"particles[ball].mass={m}",
                                                                f"gravity={g}"]
        energy = float(m) * abs(float(g.strip("[]").split(",")[2])) * HEIGHT
        assert float(row["initial_energy"]) == pytest.approx(energy, rel=ENERGY_TOLERANCE)
        assert abs(float(row["relative_energy_drift"])) < ENERGY_TOLERANCE


def test_collect_reports_missing_points_and_run_checks_the_manifest(tmp_path):
    manifest = make_sweep(tmp_path)
    physim("run", "fall.yaml", "--sweep", manifest.name, "--index", "2", "-q", cwd=tmp_path, code=0)
    table = physim("sweep", "--collect", manifest.name, cwd=tmp_path, code=0)
    statuses = [r["status"] for r in csv.DictReader(io.StringIO(table.stdout))]
    assert statuses == ["missing", "missing", "complete", "missing"]
    assert "3 of 4 points are not complete" in table.stderr

    err = physim("run", "fall.yaml", "--sweep", manifest.name, "--index", "4", cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "has 4 points (0 .. 3)" in err
    (tmp_path / "fall.yaml").write_text(FREE_FALL.replace("10]", "11]"))
    err = physim("run", "fall.yaml", "--sweep", manifest.name, "--index", "0", cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "is not the scene" in err
    err = physim("sweep", "fall.yaml", "--grid", "particles[ball].mass=1,-1", cwd=tmp_path, code=EXIT_SCENE).stderr
    assert "sweep point 1 is not a valid scene" in err and "mass" in err
    err = physim("sweep", "fall.yaml", "--grid", "solver.rtol", cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "expected KEY=V1,V2" in err


def test_collect_takes_the_first_and_last_sample_of_a_run_whose_energy_changes(tmp_path):
    # The free fall above keeps its energy, so its table cannot tell the last
    # sample's energy from any other. Under drag the energy falls at every
    # sample: the table's initial and final energy must be the file's first and
    # last total_energy rows, exactly (the same doubles, printed to round-trip).
    (tmp_path / "fall.yaml").write_text(FREE_FALL + "drag: 0.5\n")
    physim("sweep", "fall.yaml", "--grid", "particles[ball].mass=0.5,2", "--set", "output.rate=20", cwd=tmp_path,
           code=0)
    physim("run", "fall.yaml", "--sweep", "fall.sweep.tsv", "--index", "1", "-q", cwd=tmp_path, code=0)
    table = physim("sweep", "--collect", "fall.sweep.tsv", cwd=tmp_path, code=0)
    row = list(csv.DictReader(io.StringIO(table.stdout)))[1]
    with h5py.File(tmp_path / row["output"], "r") as f:
        energy = f["observables/total_energy/value"][:]
    assert energy[-1] < energy[-2] < energy[0]  # the test can tell the rows apart
    assert float(row["initial_energy"]) == energy[0]
    assert float(row["final_energy"]) == energy[-1]
    assert float(row["relative_energy_drift"]) == pytest.approx((energy[-1] - energy[0]) / abs(energy[0]), rel=1e-15)


CLOTH = """duration: 0.01
gravity: [0, 0, -9.81]
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [10, 10], axes: [[1, 0, 0], [0, 1, 0]],
         stiffness: {stretch: 100, shear: 10}}]
"""
#: A 2048 x 2048 implicit cloth: 4.2 M particles, 16.8 M springs, estimated
#: about 39 GB (implicit_euler's Newton matrices), far above the 1 GB named
#: below and, on most machines, above the machine.
HUGE_POINT = ["--grid", "cloth[0].resolution=[10,10],[2048,2048]", "--set", "solver.integrator=implicit_euler"]


def machine_memory_bytes():
    with open("/proc/meminfo") as f:
        return int(next(line for line in f if line.startswith("MemTotal:")).split()[1]) * 1024


def test_a_point_above_max_memory_refuses_the_sweep_before_its_generators_expand(tmp_path):
    (tmp_path / "c.yaml").write_text(CLOTH)
    proc = physim("sweep", "c.yaml", *HUGE_POINT, "--max-memory", "1G", cwd=tmp_path, code=6)
    assert "sweep point 1:" in proc.stderr and "counted before the generators ran" in proc.stderr
    assert not (tmp_path / "c.sweep.tsv").exists()
    physim("sweep", "c.yaml", *HUGE_POINT, "--max-memory", "lots", cwd=tmp_path, code=EXIT_USAGE)
    # Points that fit are expanded and validated as before.
    physim("sweep", "c.yaml", "--grid", "cloth[0].resolution=[10,10],[20,20]", "--max-memory", "1G", "-q",
           cwd=tmp_path, code=0)
    assert (tmp_path / "c.sweep.tsv").exists()


@pytest.mark.skipif(machine_memory_bytes() > 35e9, reason="the machine could hold the 39 GB point")
def test_a_point_too_large_for_this_machine_is_noted_not_expanded_and_its_run_refused(tmp_path):
    import resource
    (tmp_path / "c.yaml").write_text(CLOTH)
    proc = physim("sweep", "c.yaml", *HUGE_POINT, cwd=tmp_path, code=0)
    assert "note: sweep point 1 is checked up to its generators only" in proc.stderr
    # Not expanded: expanding the point takes about 4.8 GB (measured).
    assert resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss < 500_000  # [KiB]
    run = physim("run", "c.yaml", "--sweep", "c.sweep.tsv", "--index", "1", "-q", cwd=tmp_path, code=6)
    assert "counted before the generators ran" in run.stderr
    assert not list((tmp_path / "c_sweep").glob("*.h5"))
