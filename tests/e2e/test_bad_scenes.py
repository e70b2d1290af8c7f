"""End-to-end: every scene in tests/data/bad_scenes is refused by the real binary
with exit code 3 and its first diagnostic where the file's header says, and
nothing is written. Headers: "# expect: LINE:COL FRAGMENT" (the first diagnostic)."""
import os
import pathlib
import re
import subprocess

import pytest

EXIT_OK, EXIT_USAGE, EXIT_SCENE = 0, 2, 3
SRC = pathlib.Path(os.environ.get("PHYSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BAD = sorted((SRC / "tests" / "data" / "bad_scenes").glob("*.yaml"))
EXPECT = re.compile(r"# expect: (\d+):(\d+) (.+)")


def expectation(path):
    """(line, column, fragment) from the file's "# expect:" header."""
    for row in path.read_text().splitlines():
        if not row.startswith("#"):
            break
        m = EXPECT.fullmatch(row)
        if m:
            return int(m[1]), int(m[2]), m[3]
    raise AssertionError(f"{path}: no '# expect: LINE:COL FRAGMENT' header")


def physim(binary, *args, cwd):
    return subprocess.run([binary, *map(str, args)], cwd=cwd, capture_output=True, text=True,
                          timeout=60)


def written_files(directory):
    """Trajectory files (finished or partial) anywhere under `directory`."""
    return sorted(p.name for p in pathlib.Path(directory).rglob("*") if p.name.endswith((".h5", ".h5.partial")))


def test_the_corpus_is_large_enough():
    assert len(BAD) >= 30


@pytest.mark.parametrize("scene", BAD, ids=[p.stem for p in BAD])
def test_validate_rejects_bad_scene_at_the_expected_place(physim_bin, scene, tmp_path):
    line, column, fragment = expectation(scene)
    proc = physim(physim_bin, "validate", scene, cwd=tmp_path)
    assert proc.returncode == EXIT_SCENE, proc.stderr
    first = next((row for row in proc.stderr.splitlines() if row.startswith(f"{scene}:")), None)
    assert first is not None, proc.stderr
    assert first.startswith(f"{scene}:{line}:{column}: error: "), proc.stderr
    assert fragment in first, proc.stderr
    assert proc.stdout == ""
    assert written_files(tmp_path) == []


@pytest.mark.parametrize("name", ["mass_negative", "spring_unknown_name", "syntax_unclosed_bracket",
                                  "rigid_body_mass_and_density"])
def test_run_refuses_bad_scene_and_writes_nothing(physim_bin, name, tmp_path):
    scene = SRC / "tests" / "data" / "bad_scenes" / f"{name}.yaml"
    line, column, _ = expectation(scene)
    for args in (["run", scene], ["run", scene, "-o", tmp_path / "out.h5"]):
        proc = physim(physim_bin, *args, cwd=tmp_path)
        assert proc.returncode == EXIT_SCENE, proc.stderr
        assert f"{scene}:{line}:{column}: error: " in proc.stderr
        assert written_files(tmp_path) == []


def test_validate_reports_every_error_of_a_file(physim_bin, tmp_path):
    scene = SRC / "tests" / "data" / "bad_scenes" / "multiple_errors.yaml"
    proc = physim(physim_bin, "validate", scene, cwd=tmp_path)
    assert proc.returncode == EXIT_SCENE
    located = [row for row in proc.stderr.splitlines() if row.startswith(f"{scene}:")]
    assert len(located) == 7, proc.stderr
    positions = [tuple(map(int, row[len(str(scene)) + 1:].split(":")[:2])) for row in located]
    assert positions == sorted(positions)


def test_validate_checks_every_scene_given(physim_bin, source_dir, tmp_path):
    good = source_dir / "scenes" / "free_fall.yaml"
    bad = SRC / "tests" / "data" / "bad_scenes" / "mass_zero.yaml"
    proc = physim(physim_bin, "validate", good, bad, cwd=tmp_path)
    assert proc.returncode == EXIT_SCENE
    assert f"{bad}:6:42: error: particles[0].mass: must be > 0 (got 0)" in proc.stderr
    assert f"{good}:" not in proc.stderr.replace(f"{good}: ok", "")
    assert physim(physim_bin, "validate", good, cwd=tmp_path).returncode == EXIT_OK


def test_a_bad_override_value_is_reported_against_the_override(physim_bin, source_dir, tmp_path):
    good = source_dir / "scenes" / "free_fall.yaml"
    proc = physim(physim_bin, "validate", good, "--set", "particles[ball].mass=-1", cwd=tmp_path)
    assert proc.returncode == EXIT_SCENE, proc.stderr
    assert "--set particles[ball].mass=-1: error: particles[0].mass: must be > 0 (got -1)" in proc.stderr
    proc = physim(physim_bin, "run", good, "--set", "solver.dt=0", cwd=tmp_path)
    assert proc.returncode == EXIT_SCENE, proc.stderr
    assert written_files(tmp_path) == []


def test_an_override_naming_nothing_is_a_usage_error(physim_bin, source_dir, tmp_path):
    good = source_dir / "scenes" / "free_fall.yaml"
    proc = physim(physim_bin, "validate", good, "--set", "solver.dtt=1", cwd=tmp_path)
    assert proc.returncode == EXIT_USAGE, proc.stderr
    assert "--set solver.dtt=1: unknown key 'dtt' in 'solver' (did you mean 'dt'?)" in proc.stderr
    proc = physim(physim_bin, "run", good, "--set", "particles[7].mass=1", cwd=tmp_path)
    assert proc.returncode == EXIT_USAGE, proc.stderr
    assert written_files(tmp_path) == []
