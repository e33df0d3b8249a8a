#!/usr/bin/env bash
# Fails, listing them, when tracked C++ files differ from clang-format's output (.clang-format: Google
# style, 110 columns). Checks only; `clang-format -i FILE` applies the style to one file.
#   scripts/format-check.sh              every tracked .cpp/.hpp/.h file (make format-check)
#   scripts/format-check.sh FILE...      the files given
set -euo pipefail
cd "$(dirname "$0")/.."
formatter=${CLANG_FORMAT:-clang-format}
if ! command -v "$formatter" > /dev/null; then
  echo "format-check: $formatter not found (scripts/install-deps.sh installs Debian's clang-format)" >&2
  exit 2
fi
if [[ $# -gt 0 ]]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h'); fi
differing=()
for file in "${files[@]}"; do
  "$formatter" --style=file "$file" | cmp -s - "$file" || differing+=("$file")
done
if [[ ${#differing[@]} -eq 0 ]]; then
  echo "format-check: ${#files[@]} files match $("$formatter" --version | head -1)"
  exit 0
fi
printf '%s\n' "${differing[@]}"
echo "format-check: ${#differing[@]} of ${#files[@]} files differ from clang-format's output (listed above)" >&2
exit 1
