"""End-to-end: I/O faults end with exit code 4, a clear message, and never a
file that claims to be complete (app/README.md "Output faults").

A full disk and a read-only directory need a small tmpfs: the tests mount one
when they run as root and mount(8) works (a privileged container, a CI VM);
otherwise they are skipped with the reason. Root ignores permission bits, so a
read-only *mount*, not chmod, is what makes a directory unwritable for root.
"""
import contextlib
import os
import pathlib
import subprocess

import h5py
import pytest

BIN = os.environ.get("PHYSIM_BIN", "physim")
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CHAIN = SRC / "scenes" / "hanging_chain.yaml"
EXIT_SCENE, EXIT_IO = 3, 4

# The tmpfs holds 1 MiB. 200 simulated seconds of the chain with dopri5 at
# 1e-13 take 32 000 steps and write 1.16 MB, almost all of it solver rows. An
# adaptive run's row count is only known after it: the estimate assumes the
# chunks the writer sizes from duration / solver.dt, so a first step of 1 s
# (200 rows expected) and a sample every 5 s make it 0.19 MB, which passes the
# free-space check, while the run fills the disk mid-way.
# 200 s with rk4 (10 MB, all of it predictable) is refused up front (exit 6).
LONG = ["--set", "duration=200", "--set", "solver.integrator=dopri5", "--set", "solver.adaptive=embedded",
        "--set", "solver.rtol=1e-13", "--set", "solver.atol=1e-13", "--set", "solver.dt=1",
        "--set", "output.rate=0.2", "-q"]
PREDICTABLE = ["--set", "duration=200", "-q"]
SHORT = ["--set", "duration=1", "-q"]
TMPFS_SIZE = "1m"
EXIT_RESOURCE = 6


def physim(*args, cwd, code=None):
    proc = subprocess.run([BIN, *map(str, args)], cwd=cwd, capture_output=True, text=True, timeout=300)
    if code is not None:
        assert proc.returncode == code, f"exit {proc.returncode}\nstderr: {proc.stderr}"
    return proc


@contextlib.contextmanager
def tmpfs(where, options):
    if os.geteuid() != 0:
        pytest.skip("needs root to mount a tmpfs (disk full / read-only directory)")
    where.mkdir()
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], check=False)


def status_of(path):
    with h5py.File(path, "r") as f:
        value = f["physim"].attrs["status"]
        return value.decode() if isinstance(value, bytes) else value


# Flushing once a second, the disk fills in a data write before the first flush
# (the file keeps its layout and no sample); flushing every sample, it fills in a
# flush, which must then write nothing (crash_safe_flush.hpp reserves the space first).
@pytest.mark.parametrize("flush_interval", ["1", "0"], ids=["fills-in-a-write", "fills-in-a-flush"])
def test_disk_full_exits_4_and_leaves_a_readable_incomplete_file(tmp_path, flush_interval):
    physim("run", CHAIN, "-o", tmp_path / "whole.h5", *LONG, cwd=tmp_path, code=0)
    with h5py.File(tmp_path / "whole.h5", "r") as f:
        whole_x = f["particles/points/position/value"][()]

    with tmpfs(tmp_path / "full", f"size={TMPFS_SIZE}") as mnt:
        proc = physim("run", CHAIN, "-o", mnt / "out.h5", "--flush-interval", flush_interval, *LONG,
                      cwd=tmp_path, code=EXIT_IO)
        assert "No space left on device" in proc.stderr and "out.h5.partial" in proc.stderr
        assert not (mnt / "out.h5").exists()
        partial = mnt / "out.h5.partial"
        # The file HDF5 last flushed completely: it opens, says running, and its rows are the whole run's.
        assert status_of(partial) == "running"
        with h5py.File(partial, "r") as f:
            x = f["particles/points/position/value"][()]
        assert (1 if flush_interval == "0" else 0) <= len(x) < len(whole_x)
        assert x.tobytes() == whole_x[: len(x)].tobytes()


def test_an_output_that_cannot_fit_is_refused_before_writing(tmp_path):
    with tmpfs(tmp_path / "small", f"size={TMPFS_SIZE}") as mnt:
        proc = physim("run", CHAIN, "-o", mnt / "out.h5", *PREDICTABLE, cwd=tmp_path, code=EXIT_RESOURCE)
        assert "the output would take about" in proc.stderr and "are free in" in proc.stderr
        assert list(mnt.iterdir()) == []


def test_read_only_directory_exits_4_naming_the_path(tmp_path):
    with tmpfs(tmp_path / "ro", f"ro,size={TMPFS_SIZE}") as mnt:
        proc = physim("run", CHAIN, "-o", mnt / "out.h5", *SHORT, cwd=tmp_path, code=EXIT_IO)
        assert "Read-only file system" in proc.stderr and str(mnt / "out.h5") in proc.stderr
        assert list(mnt.iterdir()) == []


def test_output_path_that_is_a_directory_exits_4_and_writes_nothing(tmp_path):
    (tmp_path / "taken.h5").mkdir()
    proc = physim("run", CHAIN, "-o", tmp_path / "taken.h5", "-q", cwd=tmp_path, code=EXIT_IO)
    assert "Is a directory" in proc.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken.h5"]
    (tmp_path / "taken.h5").rmdir()
    (tmp_path / "taken.h5.partial").mkdir()
    proc = physim("run", CHAIN, "-o", tmp_path / "taken.h5", "-q", cwd=tmp_path, code=EXIT_IO)
    assert "Is a directory" in proc.stderr and not (tmp_path / "taken.h5").exists()


def test_missing_directory_exits_4(tmp_path):
    proc = physim("run", CHAIN, "-o", tmp_path / "no" / "such" / "out.h5", "-q", cwd=tmp_path, code=EXIT_IO)
    assert "No such file or directory" in proc.stderr


def test_scene_output_paths_stay_under_the_working_directory_or_output_dir(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text("duration: 0.1\noutput: {path: runs/a.h5}\nparticles:\n  - {position: [0, 0, 0]}\n")
    (tmp_path / "runs").mkdir()
    physim("run", scene, "-q", cwd=tmp_path, code=0)
    assert status_of(tmp_path / "runs" / "a.h5") == "complete"
    # --output-dir is created, with the folders of the scene's path.
    physim("run", scene, "-q", "--output-dir", tmp_path / "out", cwd=tmp_path, code=0)
    assert status_of(tmp_path / "out" / "runs" / "a.h5") == "complete"

    for bad in ["/tmp/escape.h5", "../up.h5", "runs/../../up.h5"]:
        proc = physim("run", scene, "-q", "--set", f"output.path={bad}", cwd=tmp_path, code=EXIT_SCENE)
        assert "output.path: must be a relative path without '..' segments" in proc.stderr
        assert "give -o on the command line" in proc.stderr
    # The command line may write anywhere.
    physim("run", scene, "-q", "-o", tmp_path / "elsewhere.h5", cwd=tmp_path / "out", code=0)
    assert status_of(tmp_path / "elsewhere.h5") == "complete"
