#!/usr/bin/env bash
# usage: cli_features.sh VKGESTURE
# End to end through the command line: a 1.033 s stereo 44.1 kHz clip gives round(1.033*30)
# frames, the written .npy imports back at its own rate, a 10 ms clip (no frames) is an
# error, and a failed run writes nothing.
set -euo pipefail
vkgesture=$1
if ! command -v ffmpeg >/dev/null 2>&1; then
  echo "ffmpeg is not installed"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

ffmpeg -loglevel error -f lavfi -i "sine=frequency=220:sample_rate=44100:duration=1.033" \
  -af "pan=stereo|c0=c0|c1=0.5*c0" "$dir/clip.wav"

check() {  # check EXPECTED_REGEX COMMAND...
  local regex=$1
  shift
  local out
  out=$("$@")
  echo "$out"
  if ! grep -qE -- "$regex" <<<"$out"; then
    echo "expected output matching /$regex/"
    exit 1
  fi
}

check '^.*/f\.npy: 31 frames at 30 fps, 1\.033 s \(44100 Hz, 2 channels\), mean ' \
  "$vkgesture" features "$dir/clip.wav" --out "$dir/f.npy"
check ' 26 frames at 25 fps, .*normalised' \
  "$vkgesture" features "$dir/clip.wav" --out "$dir/f25.npy" --fps 25 --normalize
check ' 31 frames at 30 fps, 1\.033 s \(imported at 30 fps\)' \
  "$vkgesture" features "$dir/f.npy" --feature-fps 30 --out "$dir/again.npy"
cmp "$dir/f.npy" "$dir/again.npy"

ffmpeg -loglevel error -f lavfi -i "sine=frequency=220:sample_rate=16000:duration=0.01" \
  "$dir/short.wav"
if err=$("$vkgesture" features "$dir/short.wav" --out "$dir/short.npy" 2>&1) ||
  ! grep -q "0.010 s is shorter than half a frame at 30 fps" <<<"$err"; then
  echo "a 10 ms clip should fail with a clear error, got: $err"
  exit 1
fi

if "$vkgesture" features "$dir/missing.wav" --out "$dir/none.npy" 2>/dev/null; then
  echo "a missing input did not fail"
  exit 1
fi
if [ -e "$dir/none.npy" ] || ls -A "$dir" | grep -q '\.tmp'; then
  echo "a failed run left an output behind"
  exit 1
fi
echo ok
