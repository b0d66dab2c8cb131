#!/bin/bash
# ctest paraview_readers / paraview_render: the run's XDMF as
# ParaView users open it, with ParaView's own Python (pvpython, Debian's
# `paraview` package; headless, render_frames.py renders on a private Xvfb
# display, Debian's `xvfb`).
# Both make a tiny run first: the oscillating tank with its barge at
# l0 = 0.02 m, dt = 2 ms, snapshots every 0.013 s to t = 1/30 s (0, 0.013,
# 0.026 and 0.03333333333333333 s: the last time needs 16 digits, so a
# writer that rounds times would fail the exact comparison).
#   readers: tests/paraview_check_xdmf.py opens STEM.xdmf with the legacy
#            XDMF Reader, Xdmf3ReaderS, Xdmf3ReaderT and OpenDataFile's pick
#            and compares times, points, cells and arrays with STEM.h5.
#   render:  scripts/render_frames.py renders the snapshots; checks one PNG
#            per snapshot of the asked size, each with the fluid's pressure
#            colours and the body's colour in it, and that bad input (a
#            missing file, a bad option) exits 2 writing nothing.
# Usage: test_paraview.sh readers|render MPS2D SOURCE_DIR WORKDIR.
# Exit 77 (ctest SKIP) when pvpython (or for render, both an X display and
# Xvfb) is missing.
set -u
mode=$1
mps2d=$2
src=$3
work=$4
fail() { echo "FAIL: $*"; exit 1; }
if ! command -v pvpython >/dev/null 2>&1; then
  echo "SKIP: pvpython is not installed (Debian: apt-get install paraview python3-paraview xvfb xauth, as .ci/setup.sh does)"
  exit 77
fi
# Debian's ParaView renders through X; with no display render_frames.py starts
# its own Xvfb.
if [ "$mode" = render ] && [ -z "${DISPLAY:-}" ] && ! command -v Xvfb >/dev/null 2>&1; then
  echo "SKIP: no X display and no Xvfb (apt-get install xvfb xauth) for pvpython to render with"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work" || fail "cannot make $work"
run="$work/run"
"$mps2d" run "$src/data/oscillating_tank.ini" -o "$run" --threads 1 --quiet \
  --set domain.l0=0.02 --set time.dt=2e-3 --set time.end_time=0.03333333333333333 \
  --set output.snapshot_interval=0.013 >"$work/run.log" 2>&1 || { cat "$work/run.log"; fail "mps2d run failed"; }
xdmf="$run/tank.xdmf"
[ -f "$xdmf" ] || fail "no $xdmf"

case "$mode" in
  readers)
    pvpython "$src/tests/paraview_check_xdmf.py" "$xdmf" || fail "ParaView does not read $xdmf as STEM.h5 says"
    ;;
  render)
    frames="$work/frames"
    pvpython "$src/scripts/render_frames.py" "$xdmf" "$frames" --size 320 240 || fail "render_frames.py failed"
    # Bad input: exit 2, a message, no frames.
    for bad in "$run/nothing.xdmf $work/bad1|no such file: '$run/nothing.xdmf'" \
               "$xdmf $work/bad2 --every 0|--every 0: must be at least 1" \
               "$xdmf $work/bad3 --size 8 240|--size 8 240: both must be at least 16 pixels"; do
      args=${bad%%|*}
      msg=${bad#*|}
      # shellcheck disable=SC2086
      pvpython "$src/scripts/render_frames.py" $args >"$work/bad.log" 2>&1
      rc=$?
      [ "$rc" -eq 2 ] || { cat "$work/bad.log"; fail "render_frames.py $args: exit $rc, expected 2"; }
      grep -qF -- "render_frames.py: $msg" "$work/bad.log" || { cat "$work/bad.log"; fail "render_frames.py $args: not the message '$msg'"; }
    done
    [ ! -e "$work/bad1" ] && [ ! -e "$work/bad2" ] && [ ! -e "$work/bad3" ] || fail "bad input wrote a folder"
    # One frame per snapshot, 320 x 240, showing pressure colours and the body.
    pvpython - "$frames" 4 320 240 <<'EOF' || fail "the frames are not what render_frames.py should draw"
import glob, os, sys
from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy
import numpy as np
folder, count, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
names = sorted(glob.glob(os.path.join(folder, "*.png")))
want = [os.path.join(folder, "tank_%06d.png" % k) for k in range(count)]
if names != want:
    sys.exit("frames %s, expected %s" % ([os.path.basename(n) for n in names], [os.path.basename(n) for n in want]))
for n in names:
    r = vtkPNGReader()
    r.SetFileName(n)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    if dims[:2] != (w, h):
        sys.exit("%s is %d x %d, expected %d x %d" % (n, dims[0], dims[1], w, h))
    px = vtk_to_numpy(img.GetPointData().GetScalars())[:, :3].astype(int)
    colours = len({tuple(p) for p in px})
    # The body is red (BODY_COLOURS[0]); viridis' pressure colours are green-blue.
    red = int(np.sum((px[:, 0] > 150) & (px[:, 1] < 80) & (px[:, 2] < 80)))
    green = int(np.sum((px[:, 1] > 120) & (px[:, 0] < 120)))
    if colours < 50 or red < 20 or green < 20:
        sys.exit("%s: %d colours, %d red (body) and %d green (pressure) pixels" % (n, colours, red, green))
    print("%s: %d x %d, %d colours, %d body pixels, %d pressure-green pixels" % (os.path.basename(n), w, h, colours, red, green))
EOF
    ;;
  *)
    fail "unknown mode '$mode' (readers or render)"
    ;;
esac
echo "PASS"
