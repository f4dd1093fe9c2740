#!/usr/bin/env bash
# The C++ tree follows .clang-format: clang-format --dry-run reports no
# change on any source (tests/CMakeLists.txt: CTest style.clang_format).
# Fix a file with: clang-format -i FILE.
set -euo pipefail
root=${1:?usage: check_format.sh SOURCE_DIR}
format=$(command -v clang-format-14 || command -v clang-format || true)
[ -n "$format" ] || { echo "clang-format is not installed (scripts/install-deps.sh installs it)"; exit 77; }
cd "$root"
mapfile -t files < <(find libcommon tools tests testdata/generator -name '*.cpp' -o -name '*.hpp' | sort)
[ ${#files[@]} -gt 100 ] || { echo "found only ${#files[@]} sources under $root"; exit 1; }
report=$(mktemp)
trap 'rm -f "$report"' EXIT
if ! "$format" --dry-run --Werror "${files[@]}" 2>"$report"; then
  grep -o '^[^: ]*\.[ch]pp' "$report" | sort -u | sed 's/^/not formatted: /'
  exit 1
fi
echo "${#files[@]} sources follow .clang-format"
