#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a bounded time, seeded with the
# project's own test data. Any crash, leak or sanitizer report fails the script.
#   usage: scripts/run-fuzzers.sh [seconds-per-target]   (default 30)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
build=build-fuzz
# SETIK_SAN_FLAGS (set by .ci/run): the RelWithDebInfo flags, e.g. "-O1 -g1 -DNDEBUG".
flags=()
[ -n "${SETIK_SAN_FLAGS:-}" ] && flags=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$SETIK_SAN_FLAGS")
CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${flags[@]}" \
  -DSETIK_BUILD_FUZZERS=ON -DSETIK_BUILD_TESTS=OFF -DSETIK_BUILD_BENCHMARKS=OFF -DSETIK_BUILD_TOOLS=OFF \
  -DSETIK_BUILD_ROS=OFF >/dev/null
cmake --build "$build" -j 2
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export LSAN_OPTIONS=suppressions=$PWD/fuzz/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
for fuzzer in "$build"/fuzz/fuzz_*; do
  [ -x "$fuzzer" ] || continue
  name=$(basename "$fuzzer")
  corpus="$build/corpus/$name"
  mkdir -p "$corpus" "$build/artifacts"
  seeds="fuzz/seeds/${name#fuzz_}"
  [ -d "$seeds" ] && cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
  echo "== $name for ${seconds}s"
  if ! "$fuzzer" "$corpus" -max_total_time="$seconds" -rss_limit_mb=4096 -max_len=65536 \
       -print_final_stats=1 -artifact_prefix="$build/artifacts/$name-" 2>"$build/$name.log"; then
    # the input that failed is kept as $build/artifacts/$name-crash-<sha1> (or leak-, timeout-, oom-)
    echo "FAILED: $name (see $build/$name.log)"; tail -40 "$build/$name.log"; status=1
  else
    grep -E "stat::number_of_executed_units|Done" "$build/$name.log" | tail -2
  fi
done
exit $status
