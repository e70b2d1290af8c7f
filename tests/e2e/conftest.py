"""Shared fixtures for the end-to-end tests: the binary under test and the repository."""
import os
import pathlib
import shutil
import subprocess

import pytest

# Under the sanitizers (PHYSIM_SANITIZED=1, set by tools/sanitize.sh) physim runs
# 10 to 20 times slower: the 250 s hanging chain of test_checkpoint.py takes 9.3 s
# of CPU there against 0.6 s in Release. Every timeout a test gives a subprocess
# (subprocess.run, Popen.wait, Popen.communicate) is therefore multiplied by
# TIMEOUT_SCALE there, 20 by default (PHYSIM_TIMEOUT_SCALE overrides it): still a
# bound that ends a hung run, only as far from the expected time as in Release.
SANITIZED = bool(os.environ.get("PHYSIM_SANITIZED"))
TIMEOUT_SCALE = float(os.environ.get("PHYSIM_TIMEOUT_SCALE", "20" if SANITIZED else "1"))


@pytest.fixture(autouse=True, scope="session")
def scaled_subprocess_timeouts():
    """Multiplies subprocess timeouts by TIMEOUT_SCALE (1 outside the sanitizers)."""
    if TIMEOUT_SCALE == 1.0:
        yield
        return
    patch = pytest.MonkeyPatch()
    real_wait, real_communicate = subprocess.Popen.wait, subprocess.Popen.communicate

    def wait(self, timeout=None):
        return real_wait(self, timeout=None if timeout is None else timeout * TIMEOUT_SCALE)

    def communicate(self, input=None, timeout=None):  # subprocess.run's timeout goes through here
        return real_communicate(self, input, timeout=None if timeout is None else timeout * TIMEOUT_SCALE)

    patch.setattr(subprocess.Popen, "wait", wait)
    patch.setattr(subprocess.Popen, "communicate", communicate)
    yield
    patch.undo()


@pytest.fixture(scope="session")
def source_dir():
    """The repository root (PHYSIM_SOURCE_DIR, else two levels above this file)."""
    return pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture(scope="session")
def physim_bin():
    """The physim binary (PHYSIM_BIN, else `physim` on PATH); skips only when neither is set up."""
    path = os.environ.get("PHYSIM_BIN")
    if path:
        assert pathlib.Path(path).is_file(), f"PHYSIM_BIN={path} does not exist"
        return path
    found = shutil.which("physim")
    if found is None:
        pytest.skip("no physim binary: set PHYSIM_BIN")
    return found
