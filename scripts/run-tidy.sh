#!/usr/bin/env bash
# clang-tidy (.clang-tidy: the bugprone checks) on every source of the pipeline library, using the
# compile_commands.json of a configured build. Exits non-zero on any finding.
#   scripts/run-tidy.sh [BUILD_DIR]     (default build; make tidy)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
if [[ ! -f $build_dir/compile_commands.json ]]; then
  echo "run-tidy: no $build_dir/compile_commands.json; configure first (cmake -S . -B $build_dir)" >&2
  exit 1
fi
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# Warning options of GCC that clang does not know would be errors of their own.
run-clang-tidy -quiet -p "$build_dir" -j "${JOBS:-2}" -header-filter='/pipeline/' \
  -extra-arg=-Wno-unknown-warning-option "$(pwd)/pipeline/.*\.cpp$" > "$log" 2>&1 || true
# run-clang-tidy 14 exits 0 even when clang-tidy reported errors: count the findings instead.
findings=$(sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -E '(warning|error): ' | sort -u || true)
if [[ -n $findings ]]; then
  echo "$findings"
  echo "run-tidy: $(echo "$findings" | wc -l) finding(s)" >&2
  exit 1
fi
echo "run-tidy: no findings"
