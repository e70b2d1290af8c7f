#!/usr/bin/env bash
# The hostile-input and sanitizer pass, kept out of tools/test.sh (and .ci/run)
# because it rebuilds everything: builds physim, its tests and the libFuzzer
# target tools/fuzz/scene_loader_fuzz.cpp with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer into build-sanitize/, runs the whole test suite
# (Catch2 and the end-to-end tests, against the sanitized binary), then fuzzes
# the scene loader for PHYSIM_FUZZ_SECONDS (default 60) from the example and
# bad scenes. Any sanitizer report, crash or timeout fails it.
#   PHYSIM_FUZZ_SECONDS=600 tools/sanitize.sh      # a longer fuzzing session
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$repo/build-sanitize"
fuzz_seconds="${PHYSIM_FUZZ_SECONDS:-60}"
"$repo/tools/setup.sh"

# -fno-sanitize-recover: UBSan findings are errors, not log lines.
# fuzzer-no-link: coverage for libFuzzer in the library the target calls.
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -fsanitize=fuzzer-no-link"
CC=clang CXX=clang++ cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DPHYSIM_FUZZ=ON -DPHYSIM_PYTHON="$repo/.venv/bin/python" >/dev/null
cmake --build "$build" -- -j"$(nproc)"

# The suite. detect_leaks: a leak is a failure too.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export PHYSIM_SANITIZED=1  # tests/e2e/test_resources.py: ASan's shadow memory is not physim's
ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -LE bench

# Fuzz the loader from the scenes we ship and the bad-scene corpus.
corpus="$(mktemp -d)"
trap 'rm -rf "$corpus"' EXIT
cp "$repo"/scenes/*.yaml "$repo"/tests/data/bad_scenes/*.yaml "$corpus"/
"$build/scene_loader_fuzz" -max_total_time="$fuzz_seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 "$corpus"
