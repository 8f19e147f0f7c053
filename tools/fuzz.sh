#!/usr/bin/env bash
# Runs each libFuzzer target (tests/fuzz/) for SECONDS (default 60) in its own build folder
# (build-fuzz/: clang, ASan + UBSan, -DVKG_FUZZ=ON). Usage: tools/fuzz.sh [seconds] [target...]
# Each run starts from tests/corpus/<target>/ and grows build-fuzz/corpus/<target>/; a crash,
# hang, leak or sanitizer report stops with its input in build-fuzz/findings/<target>/. Fix the
# bug, then copy that input into tests/corpus/<target>/ so that ctest replays it for good.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
seconds=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then targets=(npy npz model motion audio safetensors checkpoint openpose speaker); fi

build=${VKG_FUZZ_BUILD_DIR:-build-fuzz}
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DVKG_FUZZ=ON "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}"

status=0
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t findings=$build/findings/$t
  mkdir -p "$corpus" "$findings"
  log=$build/fuzz_$t.log
  # A whole (small) checkpoint seed is 106 KB, a speaker seed 89 KB; the others fit in 64 KB.
  max_len=65536
  if [ "$t" = checkpoint ] || [ "$t" = speaker ]; then max_len=131072; fi
  # -rss_limit_mb: a reader that allocates what a hostile size field asks for is a finding.
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    "$build/tests/fuzz/fuzz_$t" "$corpus" "tests/corpus/$t" -max_total_time="$seconds" \
    -timeout=10 -rss_limit_mb=2048 -max_len=$max_len -artifact_prefix="$findings/" \
    -print_final_stats=1 >"$log" 2>&1; then
    runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo "?")
    echo "fuzz_$t: no finding in ${seconds} s, $runs executions"
  else
    status=1
    echo "fuzz_$t: FINDING, see $log and $findings/"
    tail -n 30 "$log"
  fi
done
exit $status
