#!/usr/bin/env bash
# Measures the training step and the inference window under every CPU tile profile on this
# machine's device, one `vkgesture bench` run per profile, and prints one line each: how the
# profiles in runtime/tile_profile.cpp were chosen (docs/benchmarks.md#tile-profiles). Run it
# alone on the machine. Usage: tools/measure-tile-profiles.sh [build dir] [min time]
# GALLIUM_OVERRIDE_CPU_CAPS=avx measures what lavapipe does on an AVX2 machine.
set -euo pipefail
build=${1:-build}
min_time=${2:-2}
vkgesture=$build/tools/vkgesture
devices=$("$vkgesture" devices)
profiles=$(sed -n 's/^tile profiles ([^)]*): //p' <<<"$devices")
[ -n "$profiles" ] || { echo "measure-tile-profiles: no profile list from $vkgesture" >&2; exit 1; }
echo "host CPU: $(sed -n 's/^ *host CPU //p' <<<"$devices")"
# The figure before "windows/s" on the table row that matches $1.
rate() { awk -v row="$1" '$0 ~ row { for (i = 2; i <= NF; ++i) if ($i == "windows/s") { print $(i - 1); exit } }'; }
printf '%-18s %22s %22s\n' profile "training windows/s" "inference windows/s"
for profile in $profiles; do
  [ "$profile" = gpu ] && continue
  table=$(VKG_TILE_PROFILE=$profile "$vkgesture" bench --filter 'model/(reconstruction|inference)' \
            --min-time "$min_time" 2>/dev/null)
  training=$(rate '^training, reconstruction step' <<<"$table")
  inference=$(rate '^inference window' <<<"$table")
  printf '%-18s %22s %22s\n' "$profile" "${training:-?}" "${inference:-?}"
done
