#!/usr/bin/env bash
# The sanitizer and fuzzing pass, kept out of tools/test.sh (and .ci/run)
# because it builds physim twice more (README "Hostile input" has the timings):
#  1. g++ with AddressSanitizer and UndefinedBehaviorSanitizer into
#     build-sanitize/: the whole test suite (Catch2 and the end-to-end tests
#     against the sanitized binary). The same compiler as the normal build, so
#     the bit-for-bit tests compare what they compare there.
#  2. clang (libFuzzer) with the same sanitizers into build-fuzz/, only the
#     target tools/fuzz/scene_loader_fuzz.cpp and the library, then fuzzes the
#     scene loader for PHYSIM_FUZZ_SECONDS (default 60) from the example and bad
#     scenes.
# Any sanitizer report, test failure, crash or fuzzing timeout fails it.
#   PHYSIM_FUZZ_SECONDS=600 tools/sanitize.sh      # a longer fuzzing session
#   tools/sanitize.sh --fuzz-only                  # skip step 1
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fuzz_seconds="${PHYSIM_FUZZ_SECONDS:-60}"
"$repo/tools/setup.sh"

sanitizers="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1"
export LSAN_OPTIONS="suppressions=$repo/tools/lsan.supp"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"

if [ "${1:-}" != "--fuzz-only" ]; then
  build="$repo/build-sanitize"
  CC=gcc CXX=g++ cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$sanitizers" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
    -DPHYSIM_PYTHON="$repo/.venv/bin/python" >/dev/null
  cmake --build "$build" -- -j"$(nproc)"
  PHYSIM_SANITIZED=1 ctest --test-dir "$build" --output-on-failure -j"$(nproc)" -LE bench
fi

# fuzzer-no-link: coverage for libFuzzer in the library the target calls.
build="$repo/build-fuzz"
CC=clang CXX=clang++ cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$sanitizers -fsanitize=fuzzer-no-link" -DCMAKE_EXE_LINKER_FLAGS="$sanitizers" \
  -DPHYSIM_FUZZ=ON -DPHYSIM_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target scene_loader_fuzz -- -j"$(nproc)"
corpus="$(mktemp -d)"
trap 'rm -rf "$corpus"' EXIT
cp "$repo"/scenes/*.yaml "$repo"/tests/data/bad_scenes/*.yaml "$corpus"/
cd "$corpus"  # crash-* artifacts land beside the corpus, then are printed below
if ! "$build/scene_loader_fuzz" -max_total_time="$fuzz_seconds" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
     -print_final_stats=1 "$corpus"; then
  for artifact in crash-* timeout-* oom-* leak-*; do
    [ -e "$artifact" ] && { cp "$artifact" "$repo/"; echo "sanitize: input saved as $repo/$artifact" >&2; }
  done
  exit 1
fi
