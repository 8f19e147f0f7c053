#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test on the chosen Vulkan device
# (lavapipe on a machine without a GPU). Usage: tools/test.sh [ctest args...]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

tools/setup-deps.sh

build=${VKG_BUILD_DIR:-build}
jobs=$(nproc)
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$jobs"

# ctest runs one suite per core; each lavapipe instance then gets one thread, so
# parallel suites do not oversubscribe the cores.
export LP_NUM_THREADS=${LP_NUM_THREADS:-1}
# With the layer installed, every suite runs under core and synchronization validation
# (VKG_VALIDATION=sync); any error or hazard fails the suite that caused it.
if [ -f /usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json ]; then
  export VKG_VALIDATION=${VKG_VALIDATION:-sync}
fi
cd "$build"
ctest --output-on-failure -j "$jobs" --timeout 600 "$@"
