#!/usr/bin/env bash
# Runs a small interface shear test and reads the .vti of its last snapshot's fields with VTK's
# own readers (check_vtk_files.py): the CSV's grid and columns, every one a point array.
# Exit status 77 (skipped) where PYTHON is missing or has no VTK.
#   tests/vtk/check_run_fields.sh PROGRAM PYTHON CHECKER SCENE DIRECTORY
set -euo pipefail
program="$1" python="$2" checker="$3" scene="$4" dir="$5"
if [ ! -x "$python" ]; then
  echo "check_run_fields: no Python at '$python'; install Debian's python3-vtk9 (tools/install-deps)" >&2
  exit 77
fi
rm -rf "$dir"
"$program" run "$scene" --out "$dir" --no-progress --no-figures > /dev/null
csv="$dir/snapshots/final-fields.csv"
# The arrays: every column but x and y, one component each; the grid: points in the first row.
arrays=$(head -n 1 "$csv" | cut -d, -f3- | sed 's/,/:1,/g; s/$/:1/')
nx=$(awk -F, 'NR == 2 { y = $2 } NR > 1 && $2 == y { n++ } END { print n }' "$csv")
points=$(($(wc -l < "$csv") - 1))
exec "$python" "$checker" --vti "${csv%.csv}.vti" --dims "$nx,$((points / nx))" --point-arrays "$arrays" --nan-in d2min
