#!/usr/bin/env bash
# The one-command demo: installs what is missing (tools/setup-deps.sh), builds vkgesture,
# then runs the whole pipeline on the built-in synthetic speaker into demo/ (or the folder
# given). Usage: tools/demo.sh [OUT] [--quick] [other `vkgesture demo` options]
# A demo folder that already exists is refused by vkgesture; remove it to run again.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

out=demo
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then
  out=$1
  shift
fi

tools/setup-deps.sh

build=${VKG_BUILD_DIR:-build}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target vkgesture

# One process uses every core: lavapipe gets them all.
export LP_NUM_THREADS=${LP_NUM_THREADS:-$(nproc)}
"$build/tools/vkgesture" demo --out "$out" "$@"
