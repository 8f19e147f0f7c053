#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test on the chosen Vulkan device
# (lavapipe on a machine without a GPU). Usage: tools/test.sh [--sanitize] [ctest args...]
# The ordinary run also checks style (tools/lint.sh, between the build and ctest): a lint
# failure fails the run, after the tests have run. VKG_LINT=0 skips it.
# --sanitize builds with ASan + UBSan in build-sanitize/ and runs the suite there; any report
# fails the test it came from (leaks inside the Vulkan driver stack are suppressed by library,
# tools/lsan.supp).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

sanitize=()
if [ "${1:-}" = --sanitize ]; then
  shift
  sanitize=(-DVKG_SANITIZE=ON)
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tools/lsan.supp:print_suppressions=0}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
fi

tools/setup-deps.sh

build=${VKG_BUILD_DIR:-build${sanitize:+-sanitize}}
jobs=$(nproc)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${sanitize[@]}"
cmake --build "$build" -j "$jobs"

# Style does not depend on the build flags, so only the ordinary run checks it.
lint_rc=0
if [ ${#sanitize[@]} -eq 0 ] && [ "${VKG_LINT:-1}" != 0 ]; then
  VKG_BUILD_DIR=$build tools/lint.sh || lint_rc=$?
fi

# ctest runs one suite per core; each lavapipe instance then gets one thread, so
# parallel suites do not oversubscribe the cores.
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
# With the layer installed, every suite runs under core and synchronization validation
# (VKG_VALIDATION=sync); any error or hazard fails the suite that caused it. A sanitizer run
# checks our code, not our Vulkan use, and runs without the layer; the ordinary run covers
# validation.
if [ ${#sanitize[@]} -gt 0 ]; then
  export VKG_VALIDATION=0
elif [ -f /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json ]; then
  export VKG_VALIDATION=${VKG_VALIDATION:-sync}
fi
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 600 "$@"
if [ $lint_rc -ne 0 ]; then
  echo "test.sh: the tests passed, but tools/lint.sh failed (see its output above)" >&2
  exit $lint_rc
fi
