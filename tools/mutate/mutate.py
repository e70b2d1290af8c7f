#!/usr/bin/env python3
"""Mutation testing of lib/physim/: does the suite fail when a line is wrong?

    tools/mutate/mutate.py                       # every mutant of tools/mutate/mutants.txt
    tools/mutate/mutate.py --only ID[,ID...]     # some of them
    tools/mutate/mutate.py --continue            # skip those already done in this scratch copy
    tools/mutate/mutate.py --list                # check the list and print it, run nothing

Each mutant (tools/mutate/mutants.txt, format in README.md) names a file of
lib/physim/, an exact snippet of it and its replacement. The snippet, not a
line number, finds the place, so a mutant survives unrelated edits of its
file; a snippet that is missing, or found more than once, makes the mutant
"not applicable" (reported, never counted as killed).

The harness works on a scratch copy of the repository (the working tree's
tracked and untracked, not ignored, files) with its own Release build
directory, configured once (Ninja, PHYSIM_BUILD_BENCH=OFF) and built
incrementally. It runs the whole suite once unmutated: it must pass, and its
wall time sets the timeouts. Then, for each mutant: apply it, build
(a compile error: "stillborn", left out of the rate), run the mutant's
targeted tests (`ctest -R REGEX`) and, if they all pass, the whole Release
suite (`ctest -LE bench`); any failure kills the mutant, and so does a
timeout (a hang). The original file is restored after every mutant, whatever
happened. Results go to SCRATCH/results.jsonl as they come (a run stopped
halfway continues with --continue) and the report, a markdown table, to
stdout and to --report.

Timeouts: every test gets ctest --timeout max(60 s, 5 x the slowest test of
the unmutated run); a whole ctest call max(300 s, 3 x the unmutated suite's
wall time); a build 1800 s (a header included everywhere recompiles the
library and the tests).

Python 3 standard library only; it runs outside CI, like tools/bench.
"""
import argparse
import dataclasses
import datetime
import hashlib
import json
import os
import pathlib
import re
import shutil
import signal
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_LIST = REPO / "tools" / "mutate" / "mutants.txt"
DEFAULT_SCRATCH = REPO / "build-mutate"  # ignored by .gitignore (/build*/)
LIB = pathlib.PurePosixPath("lib/physim")
OWN_DIRS = ("build", ".venv")  # first path components in the copy that sync_copy leaves alone
BUILD_TIMEOUT = 1800.0
FIELDS = {"file", "kind", "tests", "find", "replace", "note", "equivalent"}
REQUIRED = {"file", "kind", "tests", "find", "replace"}
KINDS = {"operator", "constant", "sign", "dropped-term", "removed-check", "off-by-one", "skipped-restore",
         "swapped-argument", "wrong-variable"}


@dataclasses.dataclass
class Mutant:
    id: str
    file: str  # relative to lib/physim/
    kind: str
    tests: str  # ctest -R regex of the targeted tests
    find: str
    replace: str
    note: str = ""
    equivalent: str = ""  # the argument, for a mutant kept although it cannot change any result
    line: int = 0  # of the list, for messages

    def fingerprint(self, original_text):
        """Changes when the mutant or its file changes: a stored result is reused only for the same pair."""
        h = hashlib.sha256()
        for part in (self.file, self.find, self.replace, self.tests, original_text):
            h.update(part.encode())
            h.update(b"\0")
        return h.hexdigest()[:16]


def parse_list(path):
    """The mutants of `path`: blocks opened by [id], then `key: value` lines
    (the value is everything after the first ': ', kept exactly but for
    trailing blanks; `replace:` may be empty, dropping the snippet). Lines
    starting with # and blank lines are ignored."""
    mutants, current, errors = [], None, []
    for number, raw in enumerate(pathlib.Path(path).read_text().splitlines(), 1):
        line = raw.rstrip()
        if not line or line.startswith("#"):
            continue
        header = re.fullmatch(r"\[([A-Za-z0-9_.+-]+)\]", line)
        if header:
            current = {"id": header.group(1), "line": number}
            mutants.append(current)
            continue
        match = re.fullmatch(r"([a-z]+):(?: (.*))?", line)
        if current is None or not match:
            errors.append(f"{path}:{number}: expected [id] or 'key: value', got {line!r}")
            continue
        key, value = match.group(1), match.group(2) or ""
        if key not in FIELDS:
            errors.append(f"{path}:{number}: unknown key {key!r} (known: {', '.join(sorted(FIELDS))})")
        elif key in current:
            errors.append(f"{path}:{number}: {key} given twice for [{current['id']}]")
        else:
            current[key] = value
    result, seen = [], set()
    for m in mutants:
        missing = REQUIRED - m.keys()
        if missing:
            errors.append(f"{path}:{m['line']}: [{m['id']}] lacks {', '.join(sorted(missing))}")
            continue
        if m["id"] in seen:
            errors.append(f"{path}:{m['line']}: [{m['id']}] is defined twice")
        if m["kind"] not in KINDS:
            errors.append(f"{path}:{m['line']}: [{m['id']}] kind {m['kind']!r} is not one of {', '.join(sorted(KINDS))}")
        if not m["find"] or m["find"] == m["replace"]:
            errors.append(f"{path}:{m['line']}: [{m['id']}] needs a snippet and a different replacement")
        try:
            re.compile(m["tests"])
        except re.error as e:
            errors.append(f"{path}:{m['line']}: [{m['id']}] tests is not a regex: {e}")
        seen.add(m["id"])
        result.append(Mutant(**{k: v for k, v in m.items()}))
    if errors:
        raise SystemExit("mutate: the list has errors:\n  " + "\n  ".join(errors))
    return result


# --- the scratch copy ----------------------------------------------------------


def repo_files(repo):
    """Paths (relative) of the working tree's tracked and untracked, not ignored, files."""
    out = subprocess.run(["git", "-C", str(repo), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         check=True, capture_output=True).stdout
    return sorted({p for p in out.decode().split("\0") if p and (repo / p).is_file()})


def sync_copy(repo, src):
    """Makes src a copy of the working tree, rewriting only files whose bytes
    differ (so the build stays incremental) and removing files that are gone."""
    src.mkdir(parents=True, exist_ok=True)
    wanted = repo_files(repo)
    written = 0
    for rel in wanted:
        a, b = repo / rel, src / rel
        data = a.read_bytes()
        if b.is_file() and b.read_bytes() == data:
            continue
        b.parent.mkdir(parents=True, exist_ok=True)
        b.write_bytes(data)
        shutil.copymode(a, b)
        written += 1
    keep = set(wanted)
    for path in sorted(src.rglob("*"), reverse=True):
        rel = path.relative_to(src).as_posix()
        if rel.split("/")[0].startswith(OWN_DIRS) or "__pycache__" in rel:
            continue  # the build directory, the venv, bytecode: not copies
        if path.is_file() and rel not in keep:
            path.unlink()
            written += 1
    return written, wanted


# --- running things ------------------------------------------------------------


def run(cmd, cwd, timeout, log):
    """Runs cmd in its own process group; returns (exit code or None on timeout,
    output, seconds). On timeout the whole group is killed (ctest's children too)."""
    start = time.monotonic()
    with open(log, "w") as out:
        out.write("$ " + " ".join(map(str, cmd)) + "\n")
        out.flush()
        proc = subprocess.Popen([str(c) for c in cmd], cwd=cwd, stdout=out, stderr=subprocess.STDOUT,
                                start_new_session=True)
        try:
            code = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            code = None
        except BaseException:  # Ctrl-C: end what this started, then let the caller restore the file
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            raise
    return code, pathlib.Path(log).read_text(errors="replace"), time.monotonic() - start


FAILED_LINE = re.compile(r"^\s*\d+ - (.*) \(([^()]*)\)\s*$")
PASSED_LINE = re.compile(r"Test\s+#\d+: (.*?) \.+\s+Passed\s+([0-9.]+) sec")


def failed_tests(output):
    """(name, reason) of every test ctest lists under 'The following tests FAILED'."""
    lines = output.splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.startswith("The following tests FAILED"))
    except StopIteration:
        return []
    out = []
    for line in lines[start + 1:]:
        m = FAILED_LINE.match(line)
        if not m:
            break
        out.append((m.group(1), m.group(2)))
    return out


class Harness:
    def __init__(self, args):
        self.args = args
        self.scratch = pathlib.Path(args.scratch).resolve()
        # The copy's build directory is src/build, as build/ is in the repository:
        # the compiler sees the same relative paths, so ccache (CCACHE_BASEDIR)
        # serves the library's objects from the repository's own build.
        self.src = self.scratch / "src"
        self.build = self.src / "build"
        self.logs = self.scratch / "logs"
        self.results_path = self.scratch / "results.jsonl"
        self.python = args.python or str(REPO / ".venv" / "bin" / "python")

    def say(self, text):
        print(f"mutate [{datetime.datetime.now():%H:%M:%S}]: {text}", file=sys.stderr, flush=True)

    def prepare(self):
        self.logs.mkdir(parents=True, exist_ok=True)
        written, self.files = sync_copy(REPO, self.src)
        self.say(f"scratch copy {self.src} ({written} files updated)")
        if not (self.build / "CMakeCache.txt").exists():
            code, out, _ = run(["cmake", "-S", self.src, "-B", self.build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                                "-DPHYSIM_BUILD_BENCH=OFF", f"-DPHYSIM_PYTHON={self.python}"], self.scratch, 600,
                               self.logs / "configure.log")
            if code != 0:
                raise SystemExit(f"mutate: cmake configure failed:\n{out[-3000:]}")
        code, out, seconds = self.build_tree("baseline")
        if code != 0:
            raise SystemExit(f"mutate: the unmutated tree does not build:\n{out[-3000:]}")
        self.say(f"unmutated build: {seconds:.0f} s")

    def build_tree(self, label):
        cmd = ["cmake", "--build", self.build]
        if self.args.build_jobs:
            cmd += ["--", f"-j{self.args.build_jobs}"]
        return run(cmd, self.scratch, BUILD_TIMEOUT, self.logs / f"{label}.build.log")

    def ctest(self, label, extra, timeout, test_timeout):
        cmd = ["ctest", "--test-dir", self.build, "-LE", "bench", "-j", str(self.args.jobs), "--no-tests=error",
               "--timeout", f"{test_timeout:.0f}", *extra]
        return run(cmd, self.scratch, timeout, self.logs / f"{label}.ctest.log")

    def baseline(self):
        """Runs the unmutated suite (it must pass) and derives the timeouts from it."""
        stored = self.scratch / "baseline.json"
        tree = self.tree_hash()
        if self.args.resume and stored.exists():
            data = json.loads(stored.read_text())
            if data.get("tree") == tree or self.args.trust_baseline:
                self.say(f"unmutated suite from {stored}: {data['seconds']:.0f} s"
                         + ("" if data.get("tree") == tree else " (another tree: --trust-baseline)"))
                return data
        code, out, seconds = self.ctest("baseline", [], 7200, 1800)
        if code != 0:
            failed = ", ".join(n for n, _ in failed_tests(out)) or out[-2000:]
            raise SystemExit(f"mutate: the unmutated suite fails ({failed}); fix that first")
        slowest = max((float(s) for _, s in PASSED_LINE.findall(out)), default=60.0)
        data = {"tree": tree, "seconds": seconds, "slowest_test": slowest}
        stored.write_text(json.dumps(data))
        self.say(f"unmutated suite: {seconds:.0f} s, slowest test {slowest:.0f} s")
        return data

    def tree_hash(self):
        h = hashlib.sha256()
        for rel in self.files:  # the files sync_copy copied
            h.update(rel.encode())
            h.update(hashlib.sha256((self.src / rel).read_bytes()).digest())
        return h.hexdigest()[:16]

    def done(self):
        """Stored results by mutant id (the last one of each)."""
        out = {}
        if self.results_path.exists():
            for line in self.results_path.read_text().splitlines():
                if line.strip():
                    r = json.loads(line)
                    out[r["id"]] = r
        return out

    def record(self, result):
        with open(self.results_path, "a") as f:
            f.write(json.dumps(result) + "\n")

    def run_mutant(self, m, suite, previous):
        path = self.src / LIB / m.file
        result = {"id": m.id, "file": m.file, "kind": m.kind, "equivalent": m.equivalent, "killers": [],
                  "seconds": 0.0}
        if not path.is_file():
            return {**result, "status": "not applicable", "detail": f"lib/physim/{m.file} does not exist"}
        original = path.read_text()
        result["fingerprint"] = m.fingerprint(original)
        # A stored result is reused for the same mutant of the same file, except a
        # survivor not argued equivalent: tests added since may kill it, so it runs again.
        stored = previous.get(m.id, {})
        if (self.args.resume and stored.get("fingerprint") == result["fingerprint"] and
                (stored["status"] != "survived" or m.equivalent)):
            return {**stored, "equivalent": m.equivalent, "reused": True}
        count = original.count(m.find)
        if count != 1:
            detail = "snippet not found" if count == 0 else f"snippet found {count} times"
            return {**result, "status": "not applicable", "detail": detail}
        start = time.monotonic()
        try:
            path.write_text(original.replace(m.find, m.replace, 1))
            outcome = self.try_mutant(m, suite, result)
        finally:
            path.write_text(original)
        return {**outcome, "seconds": round(time.monotonic() - start, 1)}

    def try_mutant(self, m, suite, result):
        """Builds and tests the mutated tree (the caller restores the file)."""
        code, out, _ = self.build_tree(m.id)
        if code != 0:
            errors = [l for l in out.splitlines() if "error" in l][:3]
            return {**result, "status": "stillborn", "detail": " | ".join(errors) or "build failed"}
        whole_timeout = max(300.0, 3.0 * suite["seconds"])
        test_timeout = max(60.0, 5.0 * suite["slowest_test"])
        stages = [("targeted", ["-R", m.tests])]
        if not self.args.targeted_only:
            stages.append(("suite", []))
        for stage, extra in stages:
            code, out, seconds = self.ctest(f"{m.id}.{stage}", extra, whole_timeout, test_timeout)
            if code is None:
                return {**result, "status": "killed", "stage": stage, "killers": ["(hang: ctest timed out)"]}
            if code != 0:
                failed = failed_tests(out)
                if not failed:
                    if "No tests were found" in out:
                        return {**result, "status": "error", "detail": f"no test matches -R {m.tests!r}"}
                    failed = [("(ctest failed without a list)", "")]
                killers = [n + (f" ({why})" if why and why != "Failed" else "") for n, why in failed]
                return {**result, "status": "killed", "stage": stage, "killers": killers}
        return {**result, "status": "survived", "stage": stages[-1][0]}


# --- the report ------------------------------------------------------------------


def rate(killed, survived):
    return 100.0 * killed / (killed + survived) if killed + survived else float("nan")


def report(mutants, results, suite):
    by_id = {r["id"]: r for r in results}
    rows = [by_id[m.id] for m in mutants if m.id in by_id]
    count = {s: sum(r["status"] == s for r in rows) for s in ("killed", "survived", "stillborn", "not applicable",
                                                              "error")}
    argued = {m.id: m.equivalent for m in mutants}  # the list's arguments, not those stored with a result
    equivalent = sum(r["status"] == "survived" and bool(argued[r["id"]]) for r in rows)
    lines = [
        f"Mutants: {len(rows)} run of {len(mutants)} listed; killed {count['killed']}, survived {count['survived']}"
        f" ({equivalent} argued equivalent), stillborn {count['stillborn']}, not applicable"
        f" {count['not applicable']}, errors {count['error']}.",
        "",
        (f"**Kill rate: {rate(count['killed'], count['survived']):.1f} %**" if count["killed"] + count["survived"]
         else "**Kill rate: none**")
        + " (killed / (killed + survived); stillborn and not applicable left out)"
        + (f"; {rate(count['killed'], count['survived'] - equivalent):.1f} % without the argued equivalent mutants."
           if equivalent else "."),
        "",
    ]
    if suite:
        lines += [f"Unmutated Release suite: {suite['seconds']:.0f} s wall; slowest test {suite['slowest_test']:.0f} s.", ""]
    lines += ["| mutant | file | kind | result | killed by |", "|---|---|---|---|---|"]
    for r in rows:
        status = r["status"]
        if status == "killed":
            status += " (targeted)" if r.get("stage") == "targeted" else " (suite)"
        elif status == "survived" and argued[r["id"]]:
            status += " (equivalent)"
        killers = r.get("killers") or []
        shown = "; ".join(killers[:3]) + (f"; +{len(killers) - 3} more" if len(killers) > 3 else "")
        if not shown and r.get("detail"):
            shown = r["detail"]
        shown = shown.replace("|", "\\|")
        lines.append(f"| `{r['id']}` | {r['file']} | {r['kind']} | {status} | {shown} |")
    survivors = [r for r in rows if r["status"] == "survived"]
    if survivors:
        lines += ["", "Survivors:"]
        for r in survivors:
            why = argued[r["id"]] or "no test fails: a hole in the suite"
            lines.append(f"- `{r['id']}`: {why}")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--mutants", default=str(DEFAULT_LIST), help="the list (default tools/mutate/mutants.txt)")
    parser.add_argument("--only", help="comma-separated ids (or id prefixes ending in '*')")
    parser.add_argument("--scratch", default=str(DEFAULT_SCRATCH), help="scratch directory (default build-mutate/)")
    parser.add_argument("--jobs", type=int, default=2, help="ctest -j (default 2)")
    parser.add_argument("--build-jobs", type=int, default=0, help="ninja -j (default: ninja's)")
    parser.add_argument("--python", help="PHYSIM_PYTHON for the scratch build (default .venv/bin/python)")
    parser.add_argument("--continue", dest="resume", action="store_true",
                        help="reuse the stored unmutated timing (same tree) and the results of unchanged"
                             " mutants, survivors excepted")
    parser.add_argument("--trust-baseline", action="store_true",
                        help="with --continue: reuse the stored unmutated timing even if files changed (when the"
                             " changed tree's suite was seen to pass elsewhere, e.g. in build/)")
    parser.add_argument("--targeted-only", action="store_true", help="skip the whole-suite stage (a quick look)")
    parser.add_argument("--report", help="also write the markdown report to this file")
    parser.add_argument("--list", action="store_true", help="check and print the list, run nothing")
    args = parser.parse_args()

    mutants = parse_list(args.mutants)
    if args.only:
        wanted = [w.strip() for w in args.only.split(",") if w.strip()]
        chosen = [m for m in mutants if any(m.id == w or (w.endswith("*") and m.id.startswith(w[:-1])) for w in wanted)]
        unknown = [w for w in wanted if not any(m.id == w or (w.endswith("*") and m.id.startswith(w[:-1]))
                                                for m in mutants)]
        if unknown:
            raise SystemExit(f"mutate: no mutant {', '.join(unknown)}")
        mutants = chosen
    if args.list:
        folders = sorted({m.file.split("/")[0] for m in mutants})
        for m in mutants:
            print(f"{m.id:40} {m.file:40} {m.kind}")
        print(f"{len(mutants)} mutants in {len(folders)} folders: {', '.join(folders)}")
        return 0

    harness = Harness(args)
    harness.prepare()
    suite = harness.baseline()
    previous = harness.done()
    results = []
    for k, m in enumerate(mutants, 1):
        r = harness.run_mutant(m, suite, previous)
        if not r.get("reused"):
            harness.record(r)
        results.append(r)
        who = "; ".join(r.get("killers", [])[:2]) or r.get("detail", "")
        harness.say(f"{k}/{len(mutants)} {m.id}: {r['status']}{' (stored)' if r.get('reused') else ''}"
                    f" {who} [{r.get('seconds', 0):.0f} s]")
    # The scratch tree is unmutated again: rebuild it, so a later run starts from a clean build.
    harness.build_tree("restored")
    text = report(mutants, results, suite)
    print(text)
    if args.report:
        pathlib.Path(args.report).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
