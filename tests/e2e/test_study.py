"""End-to-end: `physim study` through the real binary, and tools/plot_study.py on its table."""
import csv
import io
import json
import math
import os
import pathlib
import re
import subprocess
import sys

import h5py
import numpy as np
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
EXIT_USAGE, EXIT_SCENE, EXIT_IO = 2, 3, 4
COLUMNS = ["scene", "integrator", "method", "order", "control", "tolerance", "rtol", "atol", "dt", "dt_effective",
           "status", "final_error", "final_position_error", "final_velocity_error", "rms_error", "energy_drift",
           "rhs_evaluations", "accepted_steps", "rejected_steps", "wall_seconds", "repeats", "samples",
           "final_time", "reference", "failure_reason"]
INTEGERS = {"order", "rhs_evaluations", "accepted_steps", "rejected_steps", "repeats", "samples"}
TEXT = {"scene", "integrator", "method", "control", "status", "reference", "failure_reason"}

#: Free fall is quadratic in t, so rk4 is exact up to round-off: at most 420
#: steps of positions near 10 m with an ulp of 2e-15 each (measured: 3e-14).
FREE_FALL_ROUND_OFF = 1e-12
#: Two dop853 references at rtol = atol = 1e-14 (one starting from the scene's
#: dt, one from Hairer's starting step) agree to about 1e-13, so the errors they
#: give a swept run differ by no more than this.
REFERENCE_AGREEMENT = 1e-11  # measured: 3e-14


def physim(*args, cwd=None, check_code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=120)
    if check_code is not None:
        assert proc.returncode == check_code, f"exit {proc.returncode}\nstdout: {proc.stdout}\nstderr: {proc.stderr}"
    return proc


def registered():
    proc = physim("integrators", "--json", check_code=0)
    return {entry["name"] for entry in json.loads(proc.stdout)}


def parse_csv(text):
    """CSV rows with the JSON's types: ints, floats, None for empty numeric cells."""
    rows = list(csv.DictReader(io.StringIO(text)))
    for row in rows:
        for key, value in row.items():
            if key in TEXT:
                continue
            row[key] = None if value == "" else (int(value) if key in INTEGERS else float(value))
    return rows


def by_setting(rows):
    return {(r["method"], r["tolerance"] if r["control"] != "none" else r["dt"]): r for r in rows}


def test_csv_and_json_agree_and_have_every_column(tmp_path):
    methods = "rk4,euler" + (",dopri5" if "dopri5" in registered() else "")
    physim("study", SRC / "scenes/spring_oscillator.yaml", "--integrators", methods, "--dts", "5e-3,2.5e-3",
           *(["--tolerances", "1e-5:1e-7:2"] if "dopri5" in methods else []), "--repeats", "2",
           "--csv", tmp_path / "s.csv", "--json", tmp_path / "s.json", check_code=0)
    text = (tmp_path / "s.csv").read_text()
    assert text.splitlines()[0] == ",".join(COLUMNS)
    from_csv = parse_csv(text)
    from_json = json.loads((tmp_path / "s.json").read_text())
    # rk4 and euler at two steps; dopri5 at two tolerances and, as --dts is given, two fixed steps.
    assert len(from_csv) == len(from_json) == 4 + (4 if "dopri5" in methods else 0)
    for a, b in zip(from_csv, from_json):
        assert list(b) == COLUMNS
        assert a == b  # the CSV's shortest round-trip numbers read back to the JSON's exact ones
        assert b["status"] == "complete" and b["repeats"] == 2 and b["samples"] == 401
        assert b["final_error"] > 0 and b["rms_error"] > 0 and b["wall_seconds"] > 0
        assert b["final_error"] == max(b["final_position_error"], b["final_velocity_error"])
        fixed = b["control"] == "none"
        assert (b["dt"] is None) != fixed and (b["tolerance"] is None) == fixed
        assert b["rhs_evaluations"] >= b["accepted_steps"] > 0
    # rk4's error falls by ~16 when the step halves.
    rows = by_setting(from_json)
    ratio = rows[("rk4", 5e-3)]["final_error"] / rows[("rk4", 2.5e-3)]["final_error"]
    assert abs(math.log2(ratio) - 4) < 0.2


def test_stdout_carries_only_the_table(tmp_path):
    proc = physim("study", SRC / "scenes/spring_oscillator.yaml", "--integrators", "rk4", "--dts", "5e-3",
                  "--repeats", "1", check_code=0)
    assert proc.stdout.splitlines()[0] == ",".join(COLUMNS) and len(proc.stdout.splitlines()) == 2
    assert "reference:" in proc.stderr
    quiet = physim("study", SRC / "scenes/spring_oscillator.yaml", "--integrators", "rk4", "--dts", "5e-3",
                   "--repeats", "1", "--quiet", "--json", "-", check_code=0)
    assert quiet.stderr == "" and json.loads(quiet.stdout)[0]["method"] == "rk4"


def write_analytic_free_fall(tmp_path):
    """A `physim run` trajectory of free_fall whose samples are replaced by the exact solution."""
    path = tmp_path / "exact.h5"
    physim("run", SRC / "scenes/free_fall.yaml", "-o", path, "--quiet", cwd=tmp_path, check_code=0)
    with h5py.File(path, "r+") as f:
        t = f["particles/points/position/time"][:]
        x = f["particles/points/position/value"]
        v = f["particles/points/velocity/value"]
        x0 = x[0, 0].copy()
        g = np.array([0.0, 0.0, -9.81])
        x[:, 0, :] = x0[None, :] + 0.5 * g[None, :] * t[:, None] ** 2
        v[:, 0, :] = g[None, :] * t[:, None]
    return path


def test_free_fall_errors_against_the_analytic_solution(tmp_path):
    exact = write_analytic_free_fall(tmp_path)
    proc = physim("study", SRC / "scenes/free_fall.yaml", "--integrators", "rk4,euler", "--dts", f"{1 / 120!r},0.004",
                  "--reference", exact, "--repeats", "1", "--json", "-", check_code=0)
    rows = json.loads(proc.stdout)
    assert all(r["reference"].startswith(f"file {exact}") for r in rows)
    for row in rows:
        if row["integrator"] == "rk4":
            assert row["final_error"] < FREE_FALL_ROUND_OFF and row["rms_error"] < FREE_FALL_ROUND_OFF
        else:
            # Explicit Euler's position error on free fall is exactly g T h / 2; its velocity is exact.
            expected = 9.81 * 1.4 * row["dt_effective"] / 2
            assert row["final_position_error"] == pytest.approx(expected, rel=1e-9)
            assert row["final_velocity_error"] < FREE_FALL_ROUND_OFF


def test_a_reference_file_reproduces_the_default_reference(tmp_path):
    names = registered()
    methods = "rk4" + (",dopri5" if "dopri5" in names else "")
    sweep = ["--integrators", methods, "--dts", "5e-3,2.5e-3", "--repeats", "1", "--json", "-"]
    if "dopri5" in names:
        sweep += ["--tolerances", "1e-5,1e-12"]  # the reference: dop853 at the 1e-14 floor
    scene = SRC / "scenes/spring_oscillator.yaml"
    default = json.loads(physim("study", scene, *sweep, check_code=0).stdout)

    # The default reference, rerun by `physim run` from its description.
    description = default[0]["reference"]
    match = re.fullmatch(r"dop853 rtol=(\S+) atol=(\S+)", description)
    if match:
        settings = ["solver.integrator=dop853", f"solver.rtol={match[1]}", f"solver.atol={match[2]}"]
    else:
        dt = re.match(r"rk4 dt=(\S+)", description)[1]
        settings = ["solver.integrator=rk4", "solver.adaptive=none", f"solver.dt={dt}"]
    ref = tmp_path / "ref.h5"
    physim("run", scene, "-o", ref, "--quiet", *[a for s in settings for a in ("--set", s)], check_code=0)
    from_file = json.loads(physim("study", scene, *sweep, "--reference", ref, check_code=0).stdout)

    assert len(from_file) == len(default)
    for a, b in zip(default, from_file):
        for key in ("final_error", "rms_error", "final_position_error", "final_velocity_error"):
            assert abs(a[key] - b[key]) <= REFERENCE_AGREEMENT, (a["method"], key, a[key], b[key])
        assert a["rhs_evaluations"] == b["rhs_evaluations"]
        assert b["reference"].startswith(f"file {ref}")


def test_reference_files_that_do_not_match_are_refused(tmp_path):
    exact = write_analytic_free_fall(tmp_path)
    common = ["--integrators", "rk4", "--dts", "0.005", "--repeats", "1"]
    # Another scene, other physical overrides, another clock: usage errors.
    proc = physim("study", SRC / "scenes/spring_oscillator.yaml", *common, "--reference", exact, check_code=EXIT_USAGE)
    assert "another scene" in proc.stderr
    proc = physim("study", SRC / "scenes/free_fall.yaml", *common, "--reference", exact,
                  "--set", "gravity=[0,0,-1]", check_code=EXIT_USAGE)
    assert "overrides" in proc.stderr
    proc = physim("study", SRC / "scenes/free_fall.yaml", *common, "--reference", exact,
                  "--set", "output.rate=50", check_code=EXIT_USAGE)
    assert "overrides" in proc.stderr or "samples" in proc.stderr
    # Solver overrides of the reference run do not matter; a missing file is an I/O error.
    physim("study", SRC / "scenes/free_fall.yaml", *common, "--reference", exact, check_code=0)
    physim("study", SRC / "scenes/free_fall.yaml", *common, "--reference", tmp_path / "none.h5", check_code=EXIT_IO)


def test_usage_scene_and_io_errors(tmp_path):
    scene = SRC / "scenes/spring_oscillator.yaml"
    proc = physim("study", scene, "--integrators", "rk5", check_code=EXIT_USAGE)
    assert "did you mean 'rk4'" in proc.stderr
    for bad in (["--dts", "1e-2:1e-3"], ["--dts", "1e-2:1e-3:0"], ["--dts", "-1,2"], ["--tolerances", "2"],
                ["--tolerances", "1e-3:1e-6:x"], ["--integrators", "rk4", "--tolerances", "1e-6"],
                ["--set", "solver.integrator=rk4"], ["--set", "solver.rtol=1e-3"], ["--repeats", "0"],
                ["--csv", "-", "--json", "-"], ["--integrators", "rk4,rk4"], ["--no-such-flag"]):
        args = bad if "--repeats" in bad else [*bad, "--repeats", "1"]
        physim("study", scene, *args, check_code=EXIT_USAGE)
    proc = physim("study", scene, "--integrators", "rk4", "--tolerances", "1e-6", check_code=EXIT_USAGE)
    assert "--dts" in proc.stderr and "rk4+doubling" in proc.stderr

    bad_scene = tmp_path / "bad.yaml"
    bad_scene.write_text("duration: -1\nparticles:\n  - {position: [0, 0, 0]}\n")
    physim("study", bad_scene, "--dts", "0.01", check_code=EXIT_SCENE)
    physim("study", tmp_path / "missing.yaml", "--dts", "0.01", check_code=EXIT_IO)
    physim("study", scene, "--integrators", "rk4", "--dts", "0.005", "--csv", tmp_path, check_code=EXIT_IO)


def test_a_run_that_fails_is_a_row_not_an_abort(tmp_path):
    # Explicit Euler on the chain's 1e5 N/m spring diverges at any of these steps.
    proc = physim("study", SRC / "scenes/stiff_spring_chain.yaml", "--integrators", "euler,rk4",
                  "--dts", "0.01,0.001", "--repeats", "1", "--json", "-", "--quiet", check_code=0)
    rows = by_setting(json.loads(proc.stdout))
    failed = rows[("euler", 0.01)]
    assert failed["status"] == "failed" and failed["failure_reason"]
    assert failed["final_error"] is None and failed["rms_error"] is None
    assert rows[("rk4", 0.001)]["status"] == "complete"


def test_plot_study_draws_a_png_from_csv_and_json_tables(tmp_path):
    scene = SRC / "scenes/spring_oscillator.yaml"
    physim("study", scene, "--integrators", "rk4,midpoint", "--dts", "5e-3:1.25e-3:3", "--repeats", "1",
           "--csv", tmp_path / "a.csv", check_code=0)
    physim("study", scene, "--integrators", "verlet", "--dts", "5e-3:1.25e-3:3", "--repeats", "1",
           "--json", tmp_path / "b.json", check_code=0)
    png = tmp_path / "study.png"
    proc = subprocess.run([sys.executable, SRC / "tools/plot_study.py", tmp_path / "a.csv", tmp_path / "b.json",
                           "-o", png, "--error", "rms", "--guides", "2,4"], timeout=60, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
    assert width > 400 and height > 200


STUDY_CLOTH = """duration: 10
gravity: [0, 0, -9.81]
output: {rate: 100}
cloth: [{name: c, corner: [0, 0, 0], size: [1, 1], resolution: [100, 100], axes: [[1, 0, 0], [0, 1, 0]],
         stiffness: {stretch: 100, shear: 10}}]
"""


def test_a_study_that_would_not_fit_in_memory_is_refused_before_it_runs(tmp_path):
    # A study keeps its reference and the measured run, every sample: 10^4
    # particles x 6 values x 1001 samples x 8 bytes x 2 = 0.98 GB on top of the
    # run's own memory. Refused (exit 6) at once, naming the kept trajectories,
    # with nothing on stdout (no table of a study that did not run).
    scene = tmp_path / "cloth.yaml"
    scene.write_text(STUDY_CLOTH)
    proc = physim("study", scene, "--integrators", "rk4", "--dts", "0.001", "--max-memory", "512M", check_code=6)
    assert proc.stdout == ""
    assert "2 trajectories of 1001 samples kept to compare" in proc.stderr and "--max-memory 512M" in proc.stderr
    assert "reference:" not in proc.stderr  # refused before the reference run
    physim("study", scene, "--max-memory", "lots", check_code=EXIT_USAGE)


@pytest.mark.skipif(bool(os.environ.get("PHYSIM_SANITIZED")), reason="ASan's shadow memory is not physim's")
def test_the_study_memory_estimate_is_near_the_measured_peak(tmp_path):
    # The estimate the refusal prints against the peak RSS of the same study
    # (1 s: 101 samples; the kept trajectories are 98 MB of about 115 MB). The
    # run's part is calibrated to 0.94-1.07x of measured peaks (estimates
    # benchmark) and the trajectories are counted exactly, so the ratio lies
    # within [0.8, 1.25] (measured here: 1.14x at 1 s, 1.03x at 3 s).
    import resource
    scene = tmp_path / "cloth.yaml"
    scene.write_text(STUDY_CLOTH)
    args = ["study", scene, "--integrators", "rk4", "--dts", "0.001", "--repeats", "1", "--set", "duration=1"]
    refused = physim(*args, "--max-memory", "20M", check_code=6)
    value, unit = re.search(r"needs about ([0-9.]+) (MB|GB)", refused.stderr).groups()
    estimate = float(value) * (1e6 if unit == "MB" else 1e9)
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    physim(*args, "-q", check_code=0)
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024.0
    assert peak > before * 1024.0, "the study's peak must exceed the earlier children's to be measured"
    assert 0.8 <= estimate / peak <= 1.25, (estimate, peak)
