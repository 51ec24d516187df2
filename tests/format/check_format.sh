#!/usr/bin/env bash
# Fails if any C++ file of the project differs from what clang-format-14 makes of it with the
# project's .clang-format. Exit status 77 (skipped) where clang-format-14 is not installed.
#   tests/format/check_format.sh [SOURCE_DIR]        check
#   tests/format/check_format.sh SOURCE_DIR --fix    rewrite the files in place
set -euo pipefail
root="${1:-$(dirname "${BASH_SOURCE[0]}")/../..}"
cd "$root"
formatter="$(command -v clang-format-14 || true)"
if [ -z "$formatter" ]; then
  echo "check_format: clang-format-14 not found; install Debian's clang-format-14 (tools/install-deps)" >&2
  exit 77
fi
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.hpp' '*.cpp')
else
  mapfile -t files < <(find core kernels tools tests bench -name '*.hpp' -o -name '*.cpp' | LC_ALL=C sort)
fi
if [ "${2:-}" = "--fix" ]; then
  "$formatter" -i "${files[@]}"
  exit 0
fi
if ! "$formatter" --dry-run --Werror "${files[@]}"; then
  echo "check_format: the files above differ from .clang-format; fix them with: tests/format/check_format.sh . --fix" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files as .clang-format has them"
