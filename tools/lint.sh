#!/usr/bin/env bash
# Checks style where work is checked (tools/test.sh runs it after the build):
#  1. clang-format (.clang-format): every project C++ file (git ls-files '*.h' '*.cpp', plus
#     new files git does not ignore) must already be formatted; prints the ones that are not.
#  2. the layering: a module includes only from the modules below it (docs/architecture.md);
#  3. clang-tidy (.clang-tidy): the .cpp files changed since a base revision, committed or not;
#     a changed header brings in the .cpp beside it. Any warning fails. Reads the build
#     folder's compile_commands.json; without one it says so and skips this part.
# Usage: tools/lint.sh [--fix]
#   --fix          rewrite, in place, the files clang-format would change (clang-tidy still runs)
#   LINT_BASE=REV  the revision to diff against. Default: the merge-base of HEAD with origin/main
#                  (else main) when HEAD is ahead of it, else HEAD~1.
#   LINT_TIDY=0    skip clang-tidy
#   VKG_BUILD_DIR  the build folder (default build, as tools/test.sh)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd -P)
cd "$root"

fix=0
if [ "${1:-}" = --fix ]; then
  fix=1
  shift
fi
if [ $# -gt 0 ]; then
  echo "usage: tools/lint.sh [--fix]" >&2
  exit 2
fi

build=${VKG_BUILD_DIR:-build}
# Checks the code already trips (clang-tidy 14 over the tree; the clang-analyzer ones
# are false positives there): they print, but fail nothing until the code is clean of them, then
# drop them from this list. Every other warning fails.
tidy_warn_only=(
  performance-inefficient-string-concatenation
  performance-inefficient-vector-operation
  clang-analyzer-deadcode.DeadStores
  clang-analyzer-core.CallAndMessage
  performance-no-automatic-move
  bugprone-misplaced-widening-cast
  # Google Benchmark's registry owns what RegisterBenchmark returns; the analyzer cannot see it.
  clang-analyzer-cplusplus.NewDeleteLeaks
)
# Files clang-tidy 14 cannot parse (C++20 that GCC takes and clang 14 does not: lambdas capturing
# structured bindings, clang 16+; explicit instantiations that instantiate the members whose
# constraints fail). They are still formatted, just not tidied.
tidy_unparsable=(
  conformance/conv_cases.cpp
  nn/layers.cpp
)
jobs=$(nproc)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=()

# Project C++ files: tracked, and new ones not yet added; never build folders or vendored code.
git ls-files -z --cached --others --exclude-standard -- '*.h' '*.cpp' \
    ':(exclude)build*/**' ':(exclude)**/third_party/**' ':(exclude)**/third-party/**' \
    ':(exclude)**/external/**' ':(exclude)**/vendor/**' |
  while IFS= read -r -d '' f; do [ -f "$f" ] && printf '%s\0' "$f"; done | sort -zu > "$tmp/sources"

# --- clang-format ----------------------------------------------------------------------------
clang-format --style=file --dump-config > /dev/null  # a broken .clang-format fails here, loudly
# Each difference reads "FILE:LINE:COL: error: code should be clang-formatted [...]".
xargs -0 -r -P "$jobs" -n 64 clang-format --dry-run -Werror < "$tmp/sources" 2>&1 |
  sed -n 's/^\(.*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' |
  sort -u > "$tmp/unformatted" || true
nsources=$(tr -cd '\0' < "$tmp/sources" | wc -c)
if [ -s "$tmp/unformatted" ]; then
  if [ $fix -eq 1 ]; then
    xargs -r -d '\n' clang-format -i < "$tmp/unformatted"
    echo "lint: clang-format rewrote $(wc -l < "$tmp/unformatted") file(s):"
    sed 's/^/  /' "$tmp/unformatted"
  else
    echo "lint: $(wc -l < "$tmp/unformatted") of $nsources file(s) differ from clang-format:"
    sed 's/^/  /' "$tmp/unformatted"
    echo "lint: fix with: clang-format -i FILE (or tools/lint.sh --fix for all of them)"
    failures+=("clang-format: $(wc -l < "$tmp/unformatted") file(s)")
  fi
else
  echo "lint: clang-format: $nsources file(s) formatted"
fi

# --- layering --------------------------------------------------------------------------------
# What each module may include from, besides itself and shaders/ (docs/architecture.md draws it).
declare -A uses=(
  [io]=""
  [parallel]=""
  [runtime]="io"
  [audio]="io"
  [body]="io"
  [nn]="runtime parallel io"
  [fitting]="body io"
  [interchange]="body io"
  [render]="runtime fitting body io"
  [speaker]="body audio io"
  [synthetic]="body audio io"
  [metrics]="speaker body audio io"
  [gesture]="nn metrics speaker body audio runtime parallel io"
  [conformance]="nn render body runtime parallel io"
  [pipeline]="gesture metrics synthetic speaker fitting render nn body audio runtime parallel io"
)
: > "$tmp/layering"
for module in "${!uses[@]}"; do
  [ -d "$module" ] || continue
  allowed=" $module shaders ${uses[$module]} "
  grep -rnoE '^#include "[a-z_]+/' "$module" --include='*.h' --include='*.cpp' |
    while IFS= read -r hit; do
      used=${hit##*\"}
      used=${used%/}
      [[ $allowed == *" $used "* ]] || echo "  ${hit%%:#include*}: $module/ includes from $used/"
    done >> "$tmp/layering"
done
if [ -s "$tmp/layering" ]; then
  echo "lint: $(wc -l < "$tmp/layering") include(s) against the layering (docs/architecture.md):"
  sort "$tmp/layering"
  failures+=("layering: $(wc -l < "$tmp/layering") include(s)")
else
  echo "lint: layering: ${#uses[@]} modules include only from below"
fi

# --- clang-tidy ------------------------------------------------------------------------------
tidy() {
  if [ "${LINT_TIDY:-1}" = 0 ]; then
    echo "lint: clang-tidy skipped (LINT_TIDY=0)"
    return
  fi
  local db=$build/compile_commands.json
  if [ ! -f "$db" ]; then
    echo "lint: clang-tidy skipped: no $db (configure first: cmake -S . -B $build -G Ninja)"
    return
  fi
  # The build compiles most sources in unity batches, and the tests on a precompiled header
  # that only GCC reads (cmake/BuildSpeed.cmake): clang-tidy gets each batched source with its
  # batch's flags, and every file without the precompiled header.
  mkdir -p "$tmp/db"
  python3 - "$db" "$tmp/db/compile_commands.json" <<'EOF'
import json, re, sys
entries = []
for e in json.load(open(sys.argv[1])):
    command = re.sub(r' -include \S*cmake_pch\.hxx', '', e['command'])
    if '/Unity/unity_' in e['file']:
        for source in re.findall(r'^#include "([^"]+)"', open(e['file']).read(), re.M):
            entries.append(dict(e, file=source, command=command.replace(e['file'], source)))
    else:
        entries.append(dict(e, command=command))
json.dump(entries, open(sys.argv[2], 'w'), indent=1)
EOF
  db=$tmp/db/compile_commands.json

  local base=${LINT_BASE:-}
  if [ -n "$base" ]; then
    base=$(git rev-parse --verify -q "$base^{commit}") || {
      echo "lint: LINT_BASE=$LINT_BASE is not a revision" >&2
      failures+=("clang-tidy: bad LINT_BASE")
      return
    }
  else
    local head ref mb
    head=$(git rev-parse -q --verify HEAD) || head=""
    for ref in origin/main main; do
      mb=$(git merge-base HEAD "$ref" 2> /dev/null) || continue
      if [ "$mb" != "$head" ]; then
        base=$mb
        break
      fi
    done
    [ -n "$base" ] || base=$(git rev-parse -q --verify 'HEAD~1' 2> /dev/null) || base=$head
  fi

  # Changed since base, in the working tree (so uncommitted edits count), plus new files.
  {
    if [ -n "$base" ]; then git diff -z --name-only --diff-filter=d "$base" -- '*.h' '*.cpp'; fi
    git ls-files -z --others --exclude-standard -- '*.h' '*.cpp'
  } | tr '\0' '\n' > "$tmp/changed"
  # Keep the project's own files (the clang-format list), a header standing for the .cpp beside it.
  tr '\0' '\n' < "$tmp/sources" > "$tmp/sources.nl"
  local f cpp
  while IFS= read -r f; do
    grep -qxF -- "$f" "$tmp/sources.nl" || continue
    case $f in
      *.h)
        cpp=${f%.h}.cpp
        if [ -f "$cpp" ]; then echo "$cpp"; fi  # a header alone has nothing to tidy
        ;;
      *) echo "$f" ;;
    esac
  done < "$tmp/changed" | sort -u > "$tmp/candidates"
  # Only what the build compiles has flags (tests/fuzz/ needs VKG_FUZZ=ON, say).
  : > "$tmp/tidy"
  : > "$tmp/unbuilt"
  while IFS= read -r f; do
    if printf '%s\n' "${tidy_unparsable[@]}" | grep -qxF -- "$f"; then
      echo "lint: clang-tidy: $f skipped (clang-tidy 14 cannot parse it)"
    elif grep -qF "\"file\": \"$root/$f\"" "$db"; then
      echo "$f" >> "$tmp/tidy"
    else
      echo "$f" >> "$tmp/unbuilt"
    fi
  done < "$tmp/candidates"
  local werr="*" c n
  for c in "${tidy_warn_only[@]}"; do werr+=",-$c"; done
  n=$(wc -l < "$tmp/tidy")
  echo "lint: clang-tidy: $n changed .cpp file(s) since ${base:0:12}${LINT_BASE:+ (LINT_BASE=$LINT_BASE)}"
  if [ -s "$tmp/unbuilt" ]; then
    echo "lint: clang-tidy: not in $build/compile_commands.json, skipped: $(paste -sd ' ' "$tmp/unbuilt")"
  fi
  [ "$n" -gt 0 ] || return 0

  # One clang-tidy per file, $jobs at a time; each writes its own log so outputs do not mix.
  mkdir -p "$tmp/logs"
  xargs -r -d '\n' -P "$jobs" -n 1 sh -c \
    'log="$2/$(printf %s "$4" | tr / _).log"
     clang-tidy -p "$1" --quiet --extra-arg=-Wno-unknown-warning-option \
       --warnings-as-errors="$3" "$4" > "$log" 2>&1 || echo "$4"' \
    sh "$tmp/db" "$tmp/logs" "$werr" < "$tmp/tidy" | sort > "$tmp/tidy_failed"
  # Warn-only findings, once each (a header's shows up in every .cpp that includes it).
  cat "$tmp/logs"/*.log | grep -E ': warning: .*\[' | sed "s|$root/||" | sort -u > "$tmp/warnings" || true
  if [ -s "$tmp/warnings" ] && ! [ -s "$tmp/tidy_failed" ]; then
    echo "lint: clang-tidy: $(wc -l < "$tmp/warnings") warning(s) of warn-only checks (not failing):"
    sed 's/^/  /' "$tmp/warnings"
  fi
  if [ -s "$tmp/tidy_failed" ]; then
    while IFS= read -r f; do
      grep -v -E '^[0-9]+ (warnings?|errors?) (generated|treated as errors)\.$' \
        "$tmp/logs/$(printf %s "$f" | tr / _).log" | sed "s|$root/||g" || true
    done < "$tmp/tidy_failed"
    echo "lint: clang-tidy failed on $(wc -l < "$tmp/tidy_failed") of $n file(s): $(paste -sd ' ' "$tmp/tidy_failed")"
    failures+=("clang-tidy: $(wc -l < "$tmp/tidy_failed") file(s)")
  else
    echo "lint: clang-tidy: $n file(s), no failures"
  fi
}
tidy

if [ ${#failures[@]} -gt 0 ]; then
  echo "lint: FAILED: $(printf '%s; ' "${failures[@]}" | sed 's/; $//')"
  exit 1
fi
echo "lint: ok"
