#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz in build-fuzz (clang, ASan + UBSan, -DGTFORGE_FUZZ=ON)
# and runs each for a bounded time. Fails when any target finds a crash, a hang, a leak, an
# out-of-memory or an error-contract violation (see tests/fuzz/fuzz_entries.h).
#
#   scripts/fuzz.sh [SECONDS [TARGET...]]     SECONDS per target (default 60); all targets by default
#
# Each run starts from tests/fuzz/corpus/<target>/ (seeds) and tests/fuzz/regressions/<target>/
# (every input that ever crashed) plus what earlier runs found (build-fuzz/fuzz-corpus/<target>/).
# A failing input is saved as build-fuzz/fuzz-crashes/<target>/crash-* (or timeout-*, oom-*,
# leak-*); the log is build-fuzz/fuzz-logs/<target>.log. Reproduce with
#   build-fuzz/tests/fuzz/fuzz_<target> build-fuzz/fuzz-crashes/<target>/crash-...
# then fix the parser and keep the input: cp it to tests/fuzz/regressions/<target>/.
# Environment: JOBS (build parallelism, default 2), FUZZ_SEED (libFuzzer's seed, default 1, so a CI
# run repeats the same mutations), FUZZ_TIMEOUT (seconds per input, default 10),
# FUZZ_RSS_MB (memory limit, default 2048: a parser allocating more than that from a count in
# a small file is a bug).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
shift || true
ALL_TARGETS=(scene_spec ply mesh_obj mesh_gltf sens bop_json scannet det_inputs board_spec npy)
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=("${ALL_TARGETS[@]}")
BUILD=build-fuzz
CC_BIN="${CC_FUZZ:-clang}"
CXX_BIN="${CXX_FUZZ:-clang++}"
command -v "$CXX_BIN" >/dev/null || { echo "fuzz.sh: $CXX_BIN not found (Debian: apt-get install clang libclang-rt-14-dev; see scripts/install-deps.sh)" >&2; exit 1; }

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$BUILD" -DGTFORGE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER="$CC_BIN" -DCMAKE_CXX_COMPILER="$CXX_BIN" "${launcher[@]}" >/dev/null
build_targets=()
for t in "${TARGETS[@]}"; do build_targets+=(--target "fuzz_$t"); done
cmake --build "$BUILD" -j"${JOBS:-2}" "${build_targets[@]}"

export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1:allocator_may_return_null=0:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp:print_suppressions=0:${LSAN_OPTIONS:-}"
failed=()
for t in "${TARGETS[@]}"; do
  bin="$BUILD/tests/fuzz/fuzz_$t"
  work="$BUILD/fuzz-corpus/$t" crashes="$BUILD/fuzz-crashes/$t" log="$BUILD/fuzz-logs/$t.log"
  mkdir -p "$work" "$crashes" "$(dirname "$log")" "tests/fuzz/regressions/$t"
  echo "== fuzz_$t: ${SECONDS_PER_TARGET}s"
  if "$bin" -max_total_time="$SECONDS_PER_TARGET" -seed="${FUZZ_SEED:-1}" -timeout="${FUZZ_TIMEOUT:-10}" \
       -rss_limit_mb="${FUZZ_RSS_MB:-2048}" -print_final_stats=1 -artifact_prefix="$crashes/" \
       "$work" "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t" >"$log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^Done ' "$log" | tr '\n' ' ' || true
    echo
  else
    failed+=("$t")
    echo "fuzz_$t FAILED: log $log" >&2
    grep -E 'ERROR: |runtime error: |gtforge fuzz: |Test unit written to|SUMMARY' "$log" | head -n 8 >&2 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: ${#failed[@]} target(s) failed: ${failed[*]}; inputs under $BUILD/fuzz-crashes/" >&2
  exit 1
fi
echo "fuzz.sh: ${#TARGETS[@]} target(s), ${SECONDS_PER_TARGET}s each, no failures"
