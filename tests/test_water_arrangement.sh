#!/usr/bin/env bash
# studies/water_arrangement.py on a tiny still-water run (l0 = 0.01 m,
# snapshots at t = 0, 0.05, 0.1 s). Reference: at t = 0 the water is the
# square start lattice, so in the interior box (x 0.05-0.65 m, y 0.03-0.2 m:
# 60 x 17 = 1020 particles) every Voronoi cell is l0^2 (area 1.0000), the
# number density is the square lattice's n0 = 9.0132 (linear kernel,
# re = 3.1 l0) both as measured and at the nominal density, each particle has
# 4 neighbours within 1.25 l0, the level is the column's 0.30000 m, and
# the layers 0-1 l0 and 1-2 l0 under it hold one particle per l0^2 each
# (the top row at 0.295 m, the second at 0.285 m). Eq 13 (beta = 0.97)
# marks the top two rows, 2 x 70 particles: the second row's kernel misses
# 12 % of n0 above it, the third row's 0.4 % (one neighbour at 3 l0), and
# none of them lies more than 2 l0 under the level; the water is at rest,
# so both rms speeds are 0.
# A malformed --box exits non-zero with a message naming it.
# Exit 77 (skipped) without Debian's python3 with numpy, h5py and scipy.
# Usage: test_water_arrangement.sh MPS2D_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$(cd "$2" && pwd)
py=/usr/bin/python3
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ -x "$py" ] || skip "no $py (Debian's python3)"
"$py" -c 'import numpy, h5py, scipy.spatial' 2>/dev/null || skip "python3-numpy, python3-h5py or python3-scipy is missing"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" run "$src/data/still_water.ini" --set time.end_time=0.1 --set output.snapshot_interval=0.05 \
  -o "$work/run" --quiet --threads 1 > /dev/null
script="$src/studies/water_arrangement.py"
out=$("$py" "$script" --l0 0.01 --box 0.05,0.65,0.03,0.2 --level 0.03,0.17 --level 0.53,0.67 "$work/run/still_water.h5")
echo "$out"
row=$(echo "$out" | awk '$1 == "0.000"')
[ -n "$row" ] || fail "no row for t = 0"
read -r t level area n nn nbr count layer1 layer2 surface deep rms_surf rms_other <<< "$row"
[ "$level" = "0.30000" ] || fail "level at t = 0 is $level, expected 0.30000"
[ "$area" = "1.0000" ] || fail "interior area at t = 0 is $area l0^2, expected 1.0000"
[ "$n" = "9.0132" ] || fail "number density at t = 0 is $n, expected 9.0132"
[ "$nn" = "9.0132" ] || fail "number density at the nominal density at t = 0 is $nn, expected 9.0132"
[ "$nbr" = "4.00" ] || fail "neighbours within 1.25 l0 at t = 0: $nbr, expected 4.00"
[ "$count" = "1020" ] || fail "interior cells at t = 0: $count, expected 1020"
[ "$layer1" = "1.00" ] || fail "particles per l0^2 0-1 l0 under the level at t = 0: $layer1, expected 1.00"
[ "$layer2" = "1.00" ] || fail "particles per l0^2 1-2 l0 under the level at t = 0: $layer2, expected 1.00"
[ "$surface" = "140" ] || fail "free-surface particles at t = 0: $surface, expected 140 (the top two rows)"
[ "$deep" = "0" ] || fail "free-surface particles more than 2 l0 under the level at t = 0: $deep, expected 0"
[ "$rms_surf" = "0.0000" ] && [ "$rms_other" = "0.0000" ] || fail "rms speeds at t = 0: $rms_surf, $rms_other, expected 0"
[ "$(echo "$out" | awk '$1 ~ /^[0-9]/' | wc -l)" = 3 ] || fail "expected rows for 3 snapshots"
if err=$("$py" "$script" --l0 0.01 --box 0.05,0.65,0.03 "$work/run/still_water.h5" 2>&1); then
  fail "a three-number --box was accepted"
fi
echo "$err" | grep -q -- "--box" || fail "the error does not name --box: $err"
echo "PASS"
