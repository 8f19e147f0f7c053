#!/usr/bin/env bash
# usage: expect_failure.sh REGEX COMMAND [ARGS...]
# Passes when COMMAND exits non-zero and prints exactly one stderr line "error: ..."
# matching REGEX (extended grep syntax).
set -u
regex=$1
shift
err=$(mktemp)
trap 'rm -f "$err"' EXIT
"$@" >/dev/null 2>"$err"
rc=$?
if [ "$rc" -eq 0 ]; then
  echo "expected a non-zero exit from: $*"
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
