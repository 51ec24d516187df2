#!/usr/bin/env bash
# Writes the sample files (write_vtk_samples) and reads them with VTK's own readers
# (check_vtk_files.py). Exit status 77 (skipped) where PYTHON is missing or has no VTK.
#   tests/vtk/run_vtk_readers.sh WRITER PYTHON CHECKER DIRECTORY
set -euo pipefail
writer="$1" python="$2" checker="$3" dir="$4"
if [ ! -x "$python" ]; then
  echo "run_vtk_readers: no Python at '$python'; install Debian's python3-vtk9 (tools/install-deps)" >&2
  exit 77
fi
rm -rf "$dir"
"$writer" "$dir"
exec "$python" "$checker" \
  --vtp "$dir/particles.vtp" --points 5 --cells 8 --verts 5 --lines 3 \
  --point-arrays radius:1,velocity:3,phase:1 --cell-arrays fn:1,kind:1 \
  --vtp "$dir/lines.vtp" --points 5 --cells 3 --verts 0 --lines 3 --point-arrays "" --cell-arrays fn:1 \
  --vti "$dir/image.vti" --dims 4,3 --point-arrays value:1,gradient:3,index:1 --nan-in value \
  --vti "$dir/grid.vti" --dims 3,2 --nan-in exx \
  --point-arrays displacement:3,exx:1,eyy:1,exy:1,gamma_max:1,e_vol:1,e1:1,e2:1,theta1_deg:1,ratio:1,owner:1,inside:1 \
  --pvd "$dir/series.pvd" --datasets 2
