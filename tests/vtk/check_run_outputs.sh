#!/usr/bin/env bash
# Runs a small interface shear test and reads what it wrote for ParaView with VTK's own readers
# (check_vtk_files.py): the last snapshot's fields (.vti: the CSV's grid, every column an
# array), its particles, contacts and walls (.vtp: counts from the snapshot, contacts and
# surface CSVs) and run.pvd (four parts a frame). Exit status 77 (skipped) where PYTHON is
# missing or has no VTK.
#   tests/vtk/check_run_outputs.sh PROGRAM PYTHON CHECKER SCENE DIRECTORY
set -euo pipefail
program="$1" python="$2" checker="$3" scene="$4" dir="$5"
if [ ! -x "$python" ]; then
  echo "check_run_outputs: no Python at '$python'; install Debian's python3-vtk9 (tools/install-deps)" >&2
  exit 77
fi
rm -rf "$dir"
"$program" run "$scene" --out "$dir" --no-progress --no-figures > /dev/null
rows() { echo $(($(wc -l < "$1") - 1)); }
fields="$dir/snapshots/final-fields.csv"
# The arrays: every column but x and y, one component each; the grid: points in the first row.
arrays=$(head -n 1 "$fields" | cut -d, -f3- | sed 's/,/:1,/g; s/$/:1/')
nx=$(awk -F, 'NR == 2 { y = $2 } NR > 1 && $2 == y { n++ } END { print n }' "$fields")
particles=$(rows "$dir/snapshots/final.csv")
contacts=$(rows "$dir/snapshots/final-contacts.csv")
wall_contacts=$(awk -F, 'NR > 1 && $2 < 0 { n++ } END { print n + 0 }' "$dir/snapshots/final-contacts.csv")
# The lower wall: its two run-out ends and the rough profile between them; then top, left, right.
wall_points=$(($(rows "$dir/surface.csv") + 2 + 6))
frames=$(ls "$dir"/paraview/*-particles.vtp | wc -l)
exec "$python" "$checker" \
  --vti "${fields%.csv}.vti" --dims "$nx,$(($(rows "$fields") / nx))" --point-arrays "$arrays" --nan-in d2min \
  --vtp "$dir/paraview/final-particles.vtp" --points "$particles" --cells "$particles" --verts "$particles" --lines 0 \
  --point-arrays id:1,radius:1,velocity:3,omega:1,rotation:1,displacement:3,force:3,torque:1,mass:1 --cell-arrays "" \
  --vtp "$dir/paraview/final-contacts.vtp" --points $((particles + wall_contacts)) --cells "$contacts" --verts 0 \
  --lines "$contacts" --point-arrays "" --cell-arrays fn:1,ft:1,overlap:1,sliding:1,wall:1 \
  --vtp "$dir/paraview/final-walls.vtp" --points "$wall_points" --cells 4 --verts 0 --lines 4 --point-arrays "" \
  --cell-arrays wall:1 \
  --pvd "$dir/paraview/run.pvd" --datasets $((4 * frames))
