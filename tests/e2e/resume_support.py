"""Helpers of the end-to-end tests that stop a run with SIGTERM and resume it
(test_rigid_bodies.py, test_pbd_rigid.py, test_resume_scenes.py): the
interrupted run, and the comparison of two output files dataset by dataset."""
import signal
import subprocess
import time

import h5py
import numpy as np


def datasets(path):
    """Every dataset but the checkpoint's, as (shape, dtype, bytes) by name."""
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and not name.startswith("physim/checkpoint"):
                value = obj[()]
                data = value.tolist() if obj.dtype.kind == "O" else np.asarray(value).tobytes()
                out[name] = (obj.shape, obj.dtype.str, data)
        f.visititems(visit)
    return out


def assert_same_datasets(whole, resumed, ignore=()):
    """The same datasets with the same shapes (row counts), dtypes and bytes,
    but for those named in `ignore`; the message names each differing one with
    both shapes."""
    a, b = datasets(whole), datasets(resumed)
    for name in ignore:
        a.pop(name, None)
        b.pop(name, None)
    assert a.keys() == b.keys(), f"datasets only in one file: {sorted(a.keys() ^ b.keys())}"
    differing = [f"{name} {a[name][0]} vs {b[name][0]}" for name in a if a[name] != b[name]]
    assert not differing, f"datasets differ after resume (uninterrupted vs resumed shape): {differing}"


def run_until_sigterm(physim_bin, scene, cwd, rows_dataset, rows_wanted, extra=()):
    """Runs `scene` into cwd/cut.h5, flushing every 0.02 s, and sends SIGTERM
    once the partial file's `rows_dataset` has `rows_wanted` rows; checks the
    interrupted exit (75) and returns the partial file's path."""
    partial = cwd / "cut.h5.partial"
    run = subprocess.Popen([physim_bin, "run", scene, "-o", "cut.h5", *extra, "--flush-interval", "0.02"], cwd=cwd,
                           stderr=subprocess.PIPE, text=True)
    while run.poll() is None:
        try:
            with h5py.File(partial, "r") as f:
                rows = f[rows_dataset].shape[0]
        except (OSError, KeyError):
            rows = 0
        if rows >= rows_wanted:
            run.send_signal(signal.SIGTERM)
            break
        time.sleep(0.005)
    _, stderr = run.communicate(timeout=120)
    assert run.returncode == 75, f"exit {run.returncode} (finished before the signal?)\n{stderr}"
    return partial
