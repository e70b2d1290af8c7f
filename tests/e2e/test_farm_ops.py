"""End-to-end fault injection for running physim unattended on a farm: checksums
and `info --verify`, the options a resumed run keeps, signals (INT, TERM, USR1,
HUP, repeated TERM), SIGKILL after a resume, thread caps under taskset, and
progress on a pipe and on a terminal. Each test asserts what is on disk
afterwards and what the exit code and the summary say.

The oracle of every resumed run is an uninterrupted run of the same scene:
sample for sample the same bits (tests/e2e/test_checkpoint.py argues why).
"""
import json
import os
import pathlib
import pty
import re
import select
import shlex
import shutil
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CHAIN = SRC / "scenes" / "hanging_chain.yaml"
EXIT_IO, EXIT_USAGE, EXIT_INTERRUPTED = 4, 2, 75
RATE = 30  # output.rate of hanging_chain.yaml
# Under the sanitizers (10 to 20 times slower) the runs that go to the end are
# 4 times shorter in simulated time (as in test_checkpoint.py).
SCALE = 4 if os.environ.get("PHYSIM_SANITIZED") else 1
FULL = 400 // SCALE  # [s] simulated, the progress runs: about 1 s of wall time in Release
# A chain long enough (in wall time) for a signal to land mid-run: 2000 s of
# simulated time at dt = 1 ms is 2e6 rk4 steps, seconds of wall time in Release.
LONG = ["--set", "duration=2000"]
# Samples far apart in wall time: one sample every 2 s of simulated time at
# dt = 1e-5 s is 2e5 rk4 steps (~0.2 s of wall time) between checkpoint
# boundaries, so a second signal 20 or 200 ms after the first lands before the
# boundary the first one waits for.
SPARSE = ["--set", "output.rate=0.5", "--set", "solver.dt=1e-5", "--set", "duration=200"]


def physim(*args, cwd, code=None, env=None, timeout=300):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


def rows(partial):
    try:
        with h5py.File(partial, "r") as f:
            return f["particles/points/position/time"].shape[0]
    except (OSError, KeyError):  # not created yet, or caught mid-flush
        return 0


def start(args, cwd):
    return subprocess.Popen([BIN, *map(str, args), "--flush-interval", "0.02"], cwd=cwd, stderr=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True)


def wait_for_rows(proc, partial, count, timeout=120):
    """Waits until the partial file holds `count` samples; fails if the run ends first."""
    deadline = time.monotonic() + timeout
    while rows(partial) < count:
        assert proc.poll() is None, f"the run ended (exit {proc.returncode}) before its signal"
        assert time.monotonic() < deadline
        time.sleep(0.005)


def attrs(path, group="physim"):
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f[group].attrs.items()}


def positions(path):
    with h5py.File(path, "r") as f:
        return f["particles/points/position/time"][:], f["particles/points/position/value"][:]


def flip_byte(path, dataset, byte=8):
    """Flips one byte inside the first chunk of `dataset` (a byte of a stored
    double: `byte` < the chunk's data size, before its 4-byte checksum)."""
    with h5py.File(path, "r") as f:
        info = f[dataset].id.get_chunk_info(0)
        assert f[dataset].fletcher32, f"{dataset} has no checksum"
        assert byte < info.size - 4
        offset = info.byte_offset + byte
    with open(path, "r+b") as raw:
        raw.seek(offset)
        value = raw.read(1)
        raw.seek(offset)
        raw.write(bytes([value[0] ^ 0x10]))


@pytest.fixture(scope="module")
def interrupted(tmp_path_factory):
    """A hanging chain stopped by SIGTERM: (directory, partial path, stderr)."""
    d = tmp_path_factory.mktemp("interrupted")
    partial = d / "cut.h5.partial"
    proc = start(["run", CHAIN, "-o", "cut.h5", *LONG, "--checkpoint-every", "50"], d)
    wait_for_rows(proc, partial, 200)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, stderr
    return d, partial, stderr


# --- checksums ---------------------------------------------------------------

def test_every_fixed_numeric_dataset_carries_a_checksum_and_a_clean_file_verifies(tmp_path):
    # Fixed-size datasets (masses, connectivity, the checkpoint's vectors) carry
    # a Fletcher32 checksum; the appendable series do not: their last chunk is
    # rewritten at each flush, and a SIGKILL tearing it would make the rows the
    # file already showed unreadable (output/h5_series.cpp).
    out = tmp_path / "a.h5"
    physim("run", CHAIN, "-o", out, "--set", "duration=1", "--checkpoint-every", "0.5", "-q", cwd=tmp_path, code=0)
    with h5py.File(out, "r") as f:
        numeric = []
        f.visititems(lambda name, obj: numeric.append(obj) if isinstance(obj, h5py.Dataset)
                     and obj.dtype.kind in "fiu" and obj.size > 0 else None)
        fixed = [d for d in numeric if d.maxshape[0] is not None]
        series = [d for d in numeric if d.maxshape[0] is None]
        assert len(fixed) >= 2 and len(series) > 10
        assert all(d.fletcher32 for d in fixed), [d.name for d in fixed if not d.fletcher32]
        assert not any(d.fletcher32 for d in series), [d.name for d in series if d.fletcher32]
        checksummed = len(fixed)
    proc = physim("info", "--verify", out, cwd=tmp_path, code=0)
    assert re.search(r"verify: +ok, \d+ datasets read \(\d+ with checksums\)", proc.stdout), proc.stdout
    report = json.loads(physim("info", "--verify", "--json", out, cwd=tmp_path, code=0).stdout)["verify"]
    assert report["ok"] and report["corrupt"] == [] and report["checksummed"] == checksummed


def test_checksummed_files_stay_byte_identical_whatever_the_heap_holds(tmp_path):
    """Chunks are filled row by row and checksummed whole: a chunk's unwritten
    tail must not carry heap garbage into the file (MALLOC_PERTURB_ makes glibc
    fill every allocation with a pattern), nor depend on the thread count."""
    digests = set()
    for k, (perturb, threads) in enumerate([("0", "1"), ("165", "1"), ("77", "2")]):
        out = tmp_path / f"a{k}.h5"
        env = dict(os.environ, MALLOC_PERTURB_=perturb)
        physim("run", SRC / "scenes" / "crates_on_floor.yaml", "-o", out, "--set", "duration=0.37", "--threads",
               threads, "-q", cwd=tmp_path, code=0, env=env)
        digests.add(out.read_bytes())
    assert len(digests) == 1


def test_a_changed_byte_in_a_fixed_trajectory_dataset_is_reported_by_verify(tmp_path):
    out = tmp_path / "a.h5"
    physim("run", CHAIN, "-o", out, "--set", "duration=1", "-q", cwd=tmp_path, code=0)
    flip_byte(out, "particles/points/mass", byte=8 * 7)
    proc = physim("info", "--verify", out, cwd=tmp_path, code=EXIT_IO)
    assert "CORRUPT" in proc.stdout and "/particles/points/mass" in proc.stdout
    assert "checksum mismatch" in proc.stderr
    report = json.loads(physim("info", "--verify", "--json", out, cwd=tmp_path, code=EXIT_IO).stdout)["verify"]
    assert not report["ok"] and [c["path"] for c in report["corrupt"]] == ["/particles/points/mass"]


def test_a_corrupt_checkpoint_is_refused_on_resume_and_left_as_it_is(interrupted, tmp_path):
    d, partial, _ = interrupted
    copy = tmp_path / "cut.h5.partial"
    shutil.copy(partial, copy)
    physim("info", "--verify", copy, cwd=tmp_path, code=0)  # clean before the flip
    flip_byte(copy, "physim/checkpoint/state", byte=8 * 3 + 5)
    before = copy.read_bytes()
    proc = physim("run", CHAIN, *LONG, "--resume", copy, cwd=tmp_path, code=EXIT_IO)
    assert "it is corrupt" in proc.stderr and "/physim/checkpoint/state" in proc.stderr, proc.stderr
    assert "checksum mismatch" in proc.stderr
    assert copy.read_bytes() == before  # nothing written
    assert not (tmp_path / "cut.h5").exists()
    verify = physim("info", "--verify", copy, cwd=tmp_path, code=EXIT_IO)
    assert "/physim/checkpoint/state" in verify.stdout


# --- options kept by --resume ----------------------------------------------------

def test_the_continue_command_is_exact_and_resume_keeps_the_checkpoint_interval(tmp_path):
    """SIGTERM, resume with the printed command, SIGKILL the resumed run: its
    periodic checkpoints went on at the stored interval, so a second resume
    (without any option) continues from late in the resumed run and ends
    with the bits of the uninterrupted run."""
    settings = ["--set", f"duration={600 // SCALE}", "--set", "gravity=[0, 0, -9.5]", "--set", "drag=0.125"]
    whole = tmp_path / "whole.h5"
    physim("run", CHAIN, "-o", whole, "-q", *settings, cwd=tmp_path, code=0)

    partial = tmp_path / "cut.h5.partial"
    proc = start(["run", CHAIN, "-o", "cut.h5", *settings, "--checkpoint-every", "20"], tmp_path)
    wait_for_rows(proc, partial, 100 // SCALE * RATE)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, stderr
    assert attrs(partial, "parameters")["checkpoint_every"] == 20.0
    first_checkpoint = attrs(partial, "physim/checkpoint")["time"]

    # The printed command, run by a shell as printed.
    command = re.search(r"continue with: (.*)$", stderr, re.M).group(1)
    assert "--set 'gravity=[0, 0, -9.5]'" in command and "--checkpoint-every 20" in command, command
    words = shlex.split(command)
    assert words[0] == "physim" and words[-2:] == ["--resume", "cut.h5.partial"]
    assert "--flush-interval 0.02" in command  # start() gave it: every option as given
    resumed = subprocess.Popen([BIN, *words[1:]], cwd=tmp_path,
                               stderr=subprocess.PIPE, text=True)
    target = int((first_checkpoint + 200 // SCALE) * RATE)
    wait_for_rows(resumed, partial, target)
    resumed.kill()
    resumed.communicate(timeout=60)
    time.sleep(0.2)  # the crash-safe flush child finishes (output/crash_safe_flush.hpp)
    later = attrs(partial, "physim/checkpoint")["time"]
    assert later >= first_checkpoint + 200 // SCALE - 20, (first_checkpoint, later)  # checkpoints every 20 s went on

    # Resume again with no option at all: the file has the overrides and the interval.
    physim("run", CHAIN, "--resume", partial, "-q", cwd=tmp_path, code=0)
    t_a, x_a = positions(whole)
    t_b, x_b = positions(tmp_path / "cut.h5")
    assert np.array_equal(t_a, t_b) and np.array_equal(x_a, x_b)


def test_a_sweep_point_interrupted_gets_the_sweep_command(tmp_path):
    shutil.copy(CHAIN, tmp_path / "chain.yaml")
    (tmp_path / "sub").mkdir()
    physim("sweep", "chain.yaml", "--grid", "drag=0.1,0.2", "--set", "duration=2000", "-o", "sub/m.tsv",
           "--output-dir", "sub/out", "-q", cwd=tmp_path, code=0)
    partial = tmp_path / "sub" / "out" / "chain_1.h5.partial"
    proc = start(["run", "chain.yaml", "--sweep", "sub/m.tsv", "--index", "1"], tmp_path)
    wait_for_rows(proc, partial, 100)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, stderr
    assert "continue with: physim run chain.yaml --sweep sub/m.tsv --index 1" in stderr, stderr
    assert "--resume" not in stderr.split("continue with:")[1]
    # --collect from elsewhere resolves the outputs relative to the manifest.
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    table = physim("sweep", "--collect", tmp_path / "sub" / "m.tsv", "-q", cwd=elsewhere, code=0).stdout
    lines = table.strip().splitlines()
    assert lines[1].split(",")[2] == "missing" and lines[2].split(",")[2] == "interrupted", table


# --- signals ---------------------------------------------------------------------

@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGUSR1, signal.SIGHUP],
                         ids=["INT", "TERM", "USR1", "HUP"])
def test_each_stop_signal_checkpoints_and_exits_75(tmp_path, sig):
    partial = tmp_path / "cut.h5.partial"
    summary = tmp_path / "summary.json"
    proc = start(["run", CHAIN, "-o", "cut.h5", *LONG, "--summary-json", summary], tmp_path)
    wait_for_rows(proc, partial, 100)
    proc.send_signal(sig)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, stderr
    a = attrs(partial)
    assert a["status"] == "interrupted" and a["exit_code"] == EXIT_INTERRUPTED
    with h5py.File(partial, "r") as f:
        assert "physim/checkpoint/state" in f
    s = json.loads(summary.read_text())
    assert s["status"] == "interrupted" and s["exit_code"] == EXIT_INTERRUPTED
    physim("info", "--verify", partial, cwd=tmp_path, code=0)


@pytest.mark.parametrize("gap", [0.02, 0.2], ids=["20ms", "200ms"])
def test_a_second_term_before_the_boundary_still_gets_the_checkpoint(tmp_path, gap):
    """GNU parallel's kill sequence: TERM, TERM again, then KILL much later."""
    partial = tmp_path / "cut.h5.partial"
    proc = start(["run", CHAIN, "-o", "cut.h5", *SPARSE], tmp_path)
    wait_for_rows(proc, partial, 3)
    proc.send_signal(signal.SIGTERM)
    time.sleep(gap)
    proc.send_signal(signal.SIGTERM)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_INTERRUPTED, stderr
    assert attrs(partial)["status"] == "interrupted"
    with h5py.File(partial, "r") as f:
        assert f["physim/checkpoint"].attrs["sample_rows"] >= 3


def test_a_second_ctrl_c_stops_at_once(tmp_path):
    partial = tmp_path / "cut.h5.partial"
    proc = start(["run", CHAIN, "-o", "cut.h5", *SPARSE], tmp_path)
    wait_for_rows(proc, partial, 3)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.02)
    proc.send_signal(signal.SIGINT)
    proc.communicate(timeout=120)
    # Either the second Ctrl-C killed it, or the boundary came first (exit 75):
    # the file is readable and never claims to be complete.
    assert proc.returncode in (-signal.SIGINT, EXIT_INTERRUPTED)
    time.sleep(0.2)
    assert attrs(partial)["status"] in ("running", "interrupted")


# --- threads -----------------------------------------------------------------------

@pytest.mark.skipif(shutil.which("taskset") is None, reason="no taskset")
def test_threads_follow_the_affinity_mask(tmp_path):
    proc = subprocess.run(["taskset", "-c", "0", BIN, "run", CHAIN, "-o", tmp_path / "a.h5", "--set", "duration=1",
                           "--threads", "0", "--summary-json", "-"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["threads"] == 1
    proc = subprocess.run(["taskset", "-c", "0", BIN, "run", CHAIN, "-o", tmp_path / "b.h5", "--set", "duration=1",
                           "--threads", "4", "--summary-json", "-"], capture_output=True, text=True, timeout=120)
    assert json.loads(proc.stdout)["threads"] == 1
    assert "--threads 4 capped at 1" in proc.stderr and "affinity mask: 1 CPUs" in proc.stderr


def test_a_huge_thread_count_is_capped_and_finishes(tmp_path):
    proc = physim("run", CHAIN, "-o", tmp_path / "a.h5", "--set", "duration=1", "--threads", "100000",
                  "--summary-json", "-", cwd=tmp_path, code=0, timeout=60)
    assert json.loads(proc.stdout)["threads"] <= len(os.sched_getaffinity(0))
    assert "--threads 100000 capped at" in proc.stderr
    assert "capped" not in physim("run", CHAIN, "-o", tmp_path / "b.h5", "--set", "duration=1", "--threads",
                                  "100000", "-q", cwd=tmp_path, code=0).stderr


# --- progress ----------------------------------------------------------------------

PROGRESS_LINE = re.compile(rf"^physim: progress: run (\d+\.\d)% t=([0-9.e+-]+)/{FULL} s steps=(\d+) "
                           r"rate=([0-9.e+-]+)/s elapsed=([0-9.e+-]+) s eta=([0-9.e+-]+) s$")


def test_progress_lines_on_a_pipe_parse_and_do_not_change_the_output(tmp_path):
    proc = physim("run", CHAIN, "-o", tmp_path / "a.h5", "--set", f"duration={FULL}", "--progress-interval", "0.05",
                  cwd=tmp_path, code=0)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("physim: progress:")]
    assert len(lines) >= 3, proc.stderr
    parsed = [PROGRESS_LINE.match(line) for line in lines]
    assert all(parsed), lines
    times = [float(m.group(2)) for m in parsed]
    steps = [int(m.group(3)) for m in parsed]
    assert times == sorted(times) and steps == sorted(steps) and 0 < times[0] and times[-1] <= FULL
    for m in parsed:  # fixed steps of 1/30/34 s: steps and t agree
        assert abs(float(m.group(1)) - 100 * float(m.group(2)) / FULL) < 0.1
    quiet = physim("run", CHAIN, "-o", tmp_path / "b.h5", "--set", f"duration={FULL}", "--progress-interval", "0.05",
                   "--quiet", cwd=tmp_path, code=0)
    assert quiet.stderr == ""
    assert (tmp_path / "a.h5").read_bytes() == (tmp_path / "b.h5").read_bytes()


def test_progress_on_a_terminal_is_one_line_redrawn_in_place(tmp_path):
    master, slave = pty.openpty()
    proc = subprocess.Popen([BIN, "run", CHAIN, "-o", tmp_path / "a.h5", "--set", f"duration={FULL}"], cwd=tmp_path,
                            stderr=slave, stdout=subprocess.DEVNULL)
    os.close(slave)
    text = b""
    while True:
        ready, _, _ = select.select([master], [], [], 60)
        if not ready:
            break
        try:
            chunk = os.read(master, 4096)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        text += chunk
    proc.wait(timeout=120)
    os.close(master)
    assert proc.returncode == 0
    out = text.decode()
    draws = out.count("\r\x1b[K")
    assert draws >= 2 and "ETA" in out and "steps/s" in out and " %" in out, out[:400]
    assert "\n" not in out.replace("\r\n", "")  # no plain lines on a terminal


# --- smaller items -------------------------------------------------------------------

def test_info_lists_bodies_rejected_steps_and_dt(tmp_path):
    out = tmp_path / "pile.h5"
    physim("run", SRC / "scenes" / "crates_on_floor.yaml", "-o", out, "--set", "duration=0.2", "-q", cwd=tmp_path,
           code=0)
    text = physim("info", out, cwd=tmp_path, code=0).stdout
    assert "rigid bodies" in text and "particles: 0" not in text, text
    assert re.search(r"\d+ accepted, \d+ rejected", text) and re.search(r"^dt: +[0-9.e-]+ \.\. ", text, re.M)
    j = json.loads(physim("info", "--json", out, cwd=tmp_path, code=0).stdout)
    with h5py.File(out, "r") as f:
        assert j["body_count"] == f["particles/rigid_bodies/mass"].shape[0] > 0
        dt = f["physim/solver/dt"][:]
    assert j["dt_min"] == dt.min() and j["dt_max"] == dt.max() and j["rejected_steps"] == 0


def test_tolerances_given_to_a_fixed_step_method_warn_once_in_run_and_validate(tmp_path):
    scene = tmp_path / "s.yaml"
    scene.write_text("duration: 0.1\nsolver: {integrator: rk4, rtol: 1.0e-8, dt: 1.0e-3}\n"
                     "output: {rate: 50}\nparticles: [{position: [0, 0, 0], velocity: [1, 0, 0]}]\n")
    run = physim("run", scene, "-o", tmp_path / "a.h5", cwd=tmp_path, code=0).stderr
    assert run.count("warning: solver.rtol: ignored") == 1 and "s.yaml:2:" in run, run
    validate = physim("validate", scene, cwd=tmp_path, code=0).stderr
    assert validate.count("warning: solver.rtol: ignored") == 1 and "ok (with 1 warnings)" in validate


def test_shipped_examples_run_without_warnings(tmp_path):
    for args in (["--set", "solver.dt=5e-4", "--set", "gravity=[0,0,-1.62]"], []):
        proc = physim("run", CHAIN, "-o", tmp_path / "a.h5", "--set", "duration=0.5", *args, cwd=tmp_path, code=0)
        assert proc.stderr == "", proc.stderr
    proc = physim("run", SRC / "scenes" / "newtons_cradle.yaml", "-o", tmp_path / "b.h5", "--set", "duration=0.2",
                  cwd=tmp_path, code=0)
    assert proc.stderr == ""
    validate = physim("validate", *sorted((SRC / "scenes").glob("*.yaml")), cwd=tmp_path, code=0).stderr
    assert "warning" not in validate and "note" not in validate, validate


def test_option_errors_print_limits_briefly(tmp_path):
    for option in ["--threads", "--checkpoint-every", "--flush-interval", "--progress-interval"]:
        proc = physim("run", CHAIN, option, "-1", cwd=tmp_path, code=EXIT_USAGE)
        assert "179769" not in proc.stderr and len(proc.stderr) < 300, proc.stderr


def test_study_reports_progress_in_the_same_style(tmp_path):
    proc = physim("study", SRC / "scenes" / "spring_oscillator.yaml", "--integrators", "rk4", "--dts",
                  "5e-3,2.5e-3,1.25e-3", "--repeats", "1", "--progress-interval", "0.0001", cwd=tmp_path, code=0)
    lines = [line for line in proc.stderr.splitlines() if line.startswith("physim: progress: study")]
    assert lines and all(re.match(r"physim: progress: study \d+\.\d% done=\d/3 runs runs=\d rate=", line)
                         for line in lines), proc.stderr
    assert "progress" not in physim("study", SRC / "scenes" / "spring_oscillator.yaml", "--integrators", "rk4",
                                    "--dts", "5e-3", "--repeats", "1", "-q", cwd=tmp_path, code=0).stderr
