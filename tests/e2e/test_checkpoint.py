"""End-to-end: signals, checkpoints and --resume (sim/checkpoint.hpp) with the real binary.

The oracle of every comparison is an uninterrupted run of the same scene: a run
stopped by a signal and resumed from its checkpoint must hold exactly the same
bits in every dataset (the checkpoint group aside), and a run killed with
SIGKILL must hold a prefix of them.
"""
import os
import pathlib
import random
import signal
import subprocess
import time

import h5py
import numpy as np
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CHAIN = SRC / "scenes" / "hanging_chain.yaml"
EXIT_USAGE, EXIT_INTERRUPTED = 2, 75

# A signal is sent once the run's partial file shows SIGNAL_AT of its samples
# (the run flushes every 20 ms for this), so it lands mid-run however loaded the
# machine is; a run that finishes first fails the test with a message saying so,
# rather than passing vacuously. SIGNAL_DELAY is the delay of the SIGKILL of a
# run without checkpoints after its partial file appears.
SIGNAL_AT = 0.2
SIGNAL_DELAY = 0.2
RATE = 30  # output.rate of hanging_chain.yaml

# (integrator, adaptive, simulated duration [s], signal): each method is stopped
# by a different one of the three signals physim handles. Under the sanitizers
# (PHYSIM_SANITIZED=1) the runs are 4 times shorter: the rk4 case took 170 s
# there on a loaded machine; a run that is still 15 times slower than in
# Release is still far from finishing before its signal.
SANITIZED = bool(os.environ.get("PHYSIM_SANITIZED"))
_SCALE = 4 if SANITIZED else 1
CASES = [
    ("rk4", "none", 600 // _SCALE, signal.SIGTERM),
    ("dopri5", "embedded", 800 // _SCALE, signal.SIGUSR1),
    ("implicit_euler", "none", 60 // _SCALE, signal.SIGINT),
]


def settings(integrator, adaptive, duration):
    args = ["--set", f"solver.integrator={integrator}", "--set", f"solver.adaptive={adaptive}",
            "--set", f"duration={duration}"]
    if adaptive == "embedded":
        args += ["--set", "solver.rtol=1e-10", "--set", "solver.atol=1e-10"]
    return args


def physim(*args, cwd, code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


def datasets(path):
    """Every dataset but the checkpoint's, as (shape, dtype, bytes) by name."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.startswith("physim/checkpoint"):
                value = obj[()]
                if obj.dtype.kind == "O":
                    value = np.array([v.decode() if isinstance(v, bytes) else v for v in value.ravel()])
                    out[name] = (obj.shape, "str", tuple(value))
                else:
                    out[name] = (obj.shape, obj.dtype.str, value.tobytes())
        f.visititems(visit)
    return out


def wait_until_closed(path, timeout=10.0):
    """Waits until no process has `path` open: after a SIGKILL of the run, the
    forked process finishing its last flush (output/crash_safe_flush.hpp).
    The timeout is scaled like the subprocess ones under the sanitizers (conftest.py)."""
    timeout *= float(os.environ.get("PHYSIM_TIMEOUT_SCALE", "20" if os.environ.get("PHYSIM_SANITIZED") else "1"))
    target = os.path.realpath(path)
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        holders = 0
        for fd_dir in pathlib.Path("/proc").glob("[0-9]*/fd"):
            try:
                holders += any(os.path.realpath(fd) == target for fd in fd_dir.iterdir())
            except OSError:
                continue
        if holders == 0:
            return
        time.sleep(0.005)
    raise AssertionError(f"{path} is still open {timeout} s after the kill")


def signal_mid_run(args, cwd, sig, partial, total_samples):
    """Starts `physim run ARGS`, sends `sig` once the partial file holds
    SIGNAL_AT of total_samples, and returns (exit code, stderr)."""
    proc = subprocess.Popen([BIN, *map(str, args), "--flush-interval", "0.02"], cwd=cwd, stderr=subprocess.PIPE,
                            text=True)
    while proc.poll() is None:
        try:
            with h5py.File(partial, "r") as f:
                rows = f["particles/points/position/time"].shape[0]
        except (OSError, KeyError):  # not created yet, or caught mid-flush
            rows = 0
        if rows >= SIGNAL_AT * total_samples:
            proc.send_signal(sig)
            break
        time.sleep(0.005)
    _, stderr = proc.communicate(timeout=120)
    return proc.returncode, stderr


def run_attrs(path):
    with h5py.File(path, "r") as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f["physim"].attrs.items()}


@pytest.mark.parametrize("integrator,adaptive,duration,sig", CASES, ids=[c[0] for c in CASES])
def test_signal_checkpoint_and_resume_equal_the_uninterrupted_run(tmp_path, integrator, adaptive, duration, sig):
    extra = settings(integrator, adaptive, duration)
    physim("run", CHAIN, "-o", tmp_path / "whole.h5", "-q", *extra, cwd=tmp_path, code=0)

    # Stop a second run with the signal: checkpoint, status interrupted, exit 75.
    partial = tmp_path / "cut.h5.partial"
    code, stderr = signal_mid_run(["run", CHAIN, "-o", "cut.h5", *extra], tmp_path, sig, partial,
                                  duration * RATE + 1)
    assert code == EXIT_INTERRUPTED, f"exit {code} (the run may have finished before the signal: lengthen it)\n{stderr}"
    assert partial.exists() and not (tmp_path / "cut.h5").exists()
    assert "--resume cut.h5.partial" in stderr
    attrs = run_attrs(partial)
    assert attrs["status"] == "interrupted" and attrs["exit_code"] == EXIT_INTERRUPTED
    with h5py.File(partial, "r") as f:
        checkpoint = f["physim/checkpoint"]
        rows = int(checkpoint.attrs["sample_rows"])
        assert 1 < rows < f["particles/points/position/time"].shape[0] + 1
        assert checkpoint["state"].dtype == np.float64
        assert checkpoint["state"].shape == (2 * 3 * f["particles/points/mass"].shape[0],)

    # Resume: the same datasets, bit for bit, and the same totals.
    physim("run", CHAIN, "--resume", partial, "-q", *extra, cwd=tmp_path, code=0)
    assert (tmp_path / "cut.h5").exists() and not partial.exists()
    whole, resumed = datasets(tmp_path / "whole.h5"), datasets(tmp_path / "cut.h5")
    assert whole.keys() == resumed.keys()
    differing = [name for name in whole if whole[name] != resumed[name]]
    assert not differing, f"datasets differ after resume: {differing}"
    a, b = run_attrs(tmp_path / "whole.h5"), run_attrs(tmp_path / "cut.h5")
    assert a == b


def test_resume_refuses_another_scene_other_overrides_and_no_checkpoint(tmp_path):
    extra = settings("rk4", "none", 600)
    partial = tmp_path / "cut.h5.partial"
    code, stderr = signal_mid_run(["run", CHAIN, "-o", "cut.h5", *extra], tmp_path, signal.SIGTERM, partial,
                                  600 * RATE + 1)
    assert code == EXIT_INTERRUPTED, stderr

    other = tmp_path / "other.yaml"
    other.write_text(CHAIN.read_text() + "\n# edited\n")
    err = physim("run", other, "--resume", partial, *extra, cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "another scene text" in err and "sha256" in err
    err = physim("run", CHAIN, "--resume", partial, *extra, "--set", "drag=0.2", cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "overrides" in err and "drag=0.2" in err
    err = physim("run", CHAIN, "--resume", tmp_path / "cut.h5", *extra, cwd=tmp_path, code=EXIT_USAGE).stderr
    assert "OUT.h5.partial" in err

    # A partial file without a checkpoint: a run killed before its first one.
    proc = subprocess.Popen([BIN, "run", str(CHAIN), "-o", "killed.h5", *extra], cwd=tmp_path,
                            stderr=subprocess.DEVNULL)
    # Killed SIGNAL_DELAY after its partial file exists: a fixed delay from the
    # start could fall before the file is created (a slow start-up: the
    # sanitized build, a loaded machine), leaving nothing to resume.
    while proc.poll() is None and not (tmp_path / "killed.h5.partial").exists():
        time.sleep(0.005)
    time.sleep(SIGNAL_DELAY)
    proc.kill()
    proc.wait(timeout=60)
    err = physim("run", CHAIN, "--resume", tmp_path / "killed.h5.partial", *extra, cwd=tmp_path,
                 code=EXIT_USAGE).stderr
    assert "no checkpoint" in err and "--checkpoint-every" in err


# SIGKILL: 20 moments drawn with a fixed seed over a run of about 0.6 s that
# flushes every 10 ms and checkpoints every 20 simulated seconds. Under the
# sanitizers (PHYSIM_SANITIZED=1) the same run takes about 15 times longer (9.3 s
# of CPU) and the test took 276 s, so the run is 10 times shorter there, with the
# same 12 checkpoints: the kills still span a run of about a second.
KILLS = 20
KILL_DURATION = 25 if SANITIZED else 250  # [s] simulated, rk4 at 1 ms: about 0.6 s of wall time here
KILL_CHECKPOINT_EVERY = KILL_DURATION / 12.5  # [s] simulated


def test_sigkill_at_random_moments_leaves_readable_prefixes_that_resume(tmp_path):
    extra = settings("rk4", "none", KILL_DURATION) + ["--flush-interval", "0.01",
                                                     "--checkpoint-every", str(KILL_CHECKPOINT_EVERY)]
    # The kill moments span the faster of two uninterrupted runs, so that a busy
    # machine during the first one does not push most kills past the end.
    walls = []
    for _ in range(2):
        start = time.monotonic()
        physim("run", CHAIN, "-o", tmp_path / "whole.h5", "-q", *extra, cwd=tmp_path, code=0)
        walls.append(time.monotonic() - start)
    wall = min(walls)
    whole = datasets(tmp_path / "whole.h5")
    with h5py.File(tmp_path / "whole.h5", "r") as f:
        total_samples = f["particles/points/position/time"].shape[0]

    rng = random.Random(9)
    seen_rows, resumed = set(), 0
    for kill in range(KILLS):
        out = f"k{kill}.h5"
        proc = subprocess.Popen([BIN, "run", str(CHAIN), "-o", out, "-q", *extra], cwd=tmp_path,
                                stderr=subprocess.DEVNULL)
        time.sleep(rng.uniform(0.0, wall))
        proc.kill()
        code = proc.wait(timeout=60)
        if code == 0:  # finished before the kill: the complete file must be the whole run
            assert datasets(tmp_path / out) == whole
            continue
        partial = tmp_path / (out + ".partial")
        if not partial.exists():  # killed before the file was created
            continue
        wait_until_closed(partial)
        # The file opens, says it was running (or complete, when killed between the
        # last status write and the rename), and every row it shows is the whole run's.
        with h5py.File(partial, "r") as f:
            status = f["physim"].attrs["status"]
            status = status.decode() if isinstance(status, bytes) else status
            assert status in ("running", "complete")
            rows = f["particles/points/position/time"].shape[0]
            has_checkpoint = "checkpoint" in f["physim"]
        if status == "complete":
            assert datasets(partial) == whole
            continue
        seen_rows.add(rows)
        assert rows <= total_samples
        for name, (shape, dtype, data) in datasets(partial).items():
            whole_shape, whole_dtype, whole_data = whole[name]
            assert shape[1:] == whole_shape[1:] and dtype == whole_dtype, name
            if dtype == "str" or not shape:
                assert data == whole_data, name
            else:
                assert data == whole_data[: len(data)], f"{name}: the first {shape[0]} rows differ"
        # Resume the first two killed runs that have a checkpoint: the whole run again.
        if has_checkpoint and resumed < 2:
            physim("run", CHAIN, "--resume", partial, "-q", *extra, cwd=tmp_path, code=0)
            assert datasets(tmp_path / out) == whole
            resumed += 1
    assert len(seen_rows) >= 5, f"the kills hit too few distinct moments: {sorted(seen_rows)}"
    assert resumed == 2
