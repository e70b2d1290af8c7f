#!/usr/bin/env bash
# The sanitizer and fuzzing pass; tools/test.sh (and so CI) runs it after the
# Release suite. tests/README.md "Sanitizers and fuzzing" has what it does and its timings.
#  1. g++ with AddressSanitizer and UndefinedBehaviorSanitizer (-O1, line tables
#     only: the cheapest build that still names file:line in a report) into
#     build-sanitize/: only what the tests need (no benchmarks), then the
#     whole test suite against it with PHYSIM_SANITIZED=1 (Catch2 and the
#     end-to-end tests; the few that scale their work down or skip under the
#     sanitizers say why, listed in tests/README.md). The same compiler as the
#     normal build, so the bit-for-bit tests compare what they compare there.
#  2. clang (libFuzzer) with the same sanitizers into build-fuzz/, only the
#     target tools/fuzz/scene_loader_fuzz.cpp and the part of the library it
#     links (physim_loader_lib, lib/CMakeLists.txt), then fuzzes the
#     scene loader for PHYSIM_FUZZ_SECONDS (default 60) from the example and
#     bad scenes, with the fixed seed PHYSIM_FUZZ_SEED (default 1, printed) and
#     a dictionary of the schema's keys (tools/fuzz/make_dict.py).
#     It builds and fuzzes while step 1's tests run (one job), since the test
#     run leaves a core idle much of the time.
# Any sanitizer report, test failure, crash or fuzzing timeout fails it; a
# crashing input is copied to the repository root as crash-* (timeout-*, oom-*).
#   tools/sanitize.sh                                  # both, as CI runs them
#   PHYSIM_FUZZ_SECONDS=3600 tools/sanitize.sh --fuzz-only  # a longer fuzzing session
#   tools/sanitize.sh --tests-only                     # skip step 2
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-all}"
case "$mode" in
  all | --fuzz-only | --tests-only) ;;
  *) echo "usage: tools/sanitize.sh [--fuzz-only | --tests-only]" >&2; exit 2 ;;
esac
fuzz_seconds="${PHYSIM_FUZZ_SECONDS:-60}"
fuzz_seed="${PHYSIM_FUZZ_SEED:-1}"
jobs="$(nproc)"
"$repo/tools/setup.sh"

sanitizers="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1 -g1: cheaper to compile than -O2 -g, and the compile is most of this
# pass's time (tests/README.md "Sanitizers and fuzzing"); line tables are enough for file:line in
# a report. The arithmetic is the same IEEE arithmetic (-ffp-contract=off, no
# -ffast-math); only the speed differs.
flags="-O1 -g1 $sanitizers"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
# print_suppressions=0: the "Suppressions used" table would land in stderr,
# which tests of quiet commands expect empty.
export LSAN_OPTIONS="suppressions=$repo/tools/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

source "$repo/tools/cpu_times.sh"  # cpu_since: CPU seconds of each step
stamp() { echo "$(date -u +%H:%M:%S), load average $(cut -d" " -f1-3 /proc/loadavg)"; }
since() { echo $(($(date +%s) - $1)); }

# Step 2, as a function so that it can run in the background of step 1.
fuzz() {
  local build="$repo/build-fuzz" t0
  t0=$(date +%s)
  cpu_since
  # fuzzer-no-link: coverage for libFuzzer in the library the target calls.
  CC=clang CXX=clang++ cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None \
    -DCMAKE_CXX_FLAGS="$flags -fsanitize=fuzzer-no-link" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
    -DPHYSIM_FUZZ=ON -DPHYSIM_BUILD_TESTS=OFF -DPHYSIM_BUILD_BENCH=OFF >/dev/null
  cmake --build "$build" --target scene_loader_fuzz -- -j"$1" >"$build/build.log" 2>&1 ||
    { cat "$build/build.log" >&2; return 1; }
  cpu_since
  echo "sanitize: fuzz target built in $(since "$t0") s, $cpu_phase s of CPU ($(stamp)); fuzzing ${fuzz_seconds} s, -seed=$fuzz_seed" >&2
  local corpus
  corpus="$(mktemp -d)"
  cp "$repo"/scenes/*.yaml "$repo"/tests/data/bad_scenes/*.yaml "$corpus"/
  python3 "$repo/tools/fuzz/make_dict.py" >"$build/scene.dict"  # the schema's keys and YAML syntax
  t0=$(date +%s)
  # crash-* artifacts land in the corpus folder (the working directory), then are copied out.
  # -timeout=30 [s per input]: the slowest seed (scenes/cloth_128.yaml, 16 384
  # particles) takes 0.2 s of CPU; a niced session at load average 10 once took
  # 12 s over it, so 10 s would flake on a busy machine while 30 s still ends a hang.
  if ! (cd "$corpus" && "$build/scene_loader_fuzz" -seed="$fuzz_seed" -max_total_time="$fuzz_seconds" \
          -dict="$build/scene.dict" -max_len=8192 -timeout=30 -rss_limit_mb=2048 -print_final_stats=1 "$corpus" \
          >"$build/fuzz.log" 2>&1); then
    tail -n 60 "$build/fuzz.log" >&2
    for artifact in "$corpus"/crash-* "$corpus"/timeout-* "$corpus"/oom-* "$corpus"/leak-*; do
      [ -e "$artifact" ] && { cp "$artifact" "$repo/"; echo "sanitize: input saved as $repo/${artifact##*/}" >&2; }
    done
    rm -rf "$corpus"
    return 1
  fi
  grep -E "^stat::number_of_executed_units|^stat::new_units_added|^stat::peak_rss_mb" "$build/fuzz.log" >&2 || true
  cpu_since
  echo "sanitize: fuzzing found nothing in $(since "$t0") s, $cpu_phase s of CPU ($(stamp))" >&2
  rm -rf "$corpus"
}

if [ "$mode" = --fuzz-only ]; then
  fuzz "$jobs"
  exit
fi

t0=$(date +%s)
cpu_since
build="$repo/build-sanitize"
CC=gcc CXX=g++ cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
  -DPHYSIM_PYTHON="$repo/.venv/bin/python" -DPHYSIM_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -- -j"$jobs"
cpu_since
echo "sanitize: sanitized build in $(since "$t0") s, $cpu_phase s of CPU ($(stamp))" >&2

fuzz_pid=""
if [ "$mode" = all ]; then
  fuzz 1 &
  fuzz_pid=$!
fi
t0=$(date +%s)
status=0
# In a subshell, so that its CPU time is the suite's alone: this shell reaps the
# background fuzzing whenever that ends, which would count it here.
(
  cpu_since  # the subshell's children start from zero
  suite=0
  PHYSIM_SANITIZED=1 ctest --test-dir "$build" --output-on-failure -j"$jobs" -LE bench || suite=$?
  cpu_since
  echo "sanitize: sanitized test suite in $(since "$t0") s, $cpu_phase s of CPU ($(stamp)), exit $suite" >&2
  exit "$suite"
) || status=$?
if [ -n "$fuzz_pid" ]; then
  wait "$fuzz_pid" || status=1
fi
exit "$status"
