#!/usr/bin/env bash
# usage: expect_failure.sh REGEX CODE COMMAND [ARGS...]
# Passes when COMMAND exits non-zero (with exit status CODE unless CODE is "any") and prints
# exactly one stderr line "error: ..." matching REGEX (extended grep syntax).
set -u
regex=$1
code=$2
shift 2
err=$(mktemp)
trap 'rm -f "$err"' EXIT
"$@" >/dev/null 2>"$err"
rc=$?
if [ "$rc" -eq 0 ]; then
  echo "expected a non-zero exit from: $*"
  exit 1
fi
if [ "$code" != any ] && [ "$rc" -ne "$code" ]; then
  echo "expected exit $code, got $rc from: $*"; cat "$err"
  exit 1
fi
if [ "$rc" -ge 128 ]; then
  echo "crashed (exit $rc): $*"; cat "$err"
  exit 1
fi
lines=$(grep -c '' "$err")
if [ "$lines" -ne 1 ] || ! grep -qE "^error: " "$err" || ! grep -qE -- "$regex" "$err"; then
  echo "expected one stderr line 'error: ...' matching /$regex/, got:"
  cat "$err"
  exit 1
fi
echo "ok (exit $rc): $(cat "$err")"
