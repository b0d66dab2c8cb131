#!/usr/bin/env bash
# The Python package python/ (mps2d) installed as the README says, into a
# fresh venv over Debian's python3:
#   python3 -m venv --system-site-packages VENV
#   VENV/bin/pip install --no-build-isolation -e python/
# (here with --no-index too, so that a missing dependency fails instead of
# going to an index). Then, from another folder, on a tiny run with a body,
# a wave gauge and a pressure probe whose names hold '_':
#  - load_series (h5 and csv) against the CSV read by the csv module and
#    the HDF5 read by h5py directly; numpy.genfromtxt(names=True) keeps
#    every column name; load_snapshot and snapshot_times against h5py;
#    load_run puts each column with its body, gauge or probe; a CSV of the
#    old dotted names reads under today's names;
#  - mps2d-plot and python3 -m mps2d.plot write the PNGs of every group;
#    on a folder with no run they exit 2 with a message and write nothing;
#  - scripts/read_run.py and scripts/plot_comparison.py (uninstalled, under
#    /usr/bin/python3) on the same run; plot_comparison.py on an empty folder
#    exits non-zero.
# Exit 77 (skipped) when Debian's python3, python3-venv, python3-numpy,
# python3-h5py or python3-matplotlib is missing.
# Usage: test_python_package.sh MPS2D_BINARY SOURCE_DIR
set -euo pipefail
bin=$1
src=$(cd "$2" && pwd)
py=/usr/bin/python3  # Debian's: a python3 earlier on PATH may not see Debian's packages

skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
[ -x "$py" ] || skip "no $py (Debian's python3)"
"$py" -c 'import venv, ensurepip' 2>/dev/null || skip "python3-venv is not installed (apt-get install python3-venv)"
for m in numpy h5py matplotlib setuptools; do
  "$py" -c "import $m" 2>/dev/null || skip "python3-$m is not installed (apt-get install python3-$m)"
done

work=$(mktemp -d "${TMPDIR:-/tmp}/mps2d_test_python.XXXXXX")
trap 'rm -rf "$work"' EXIT
export PIP_CACHE_DIR="$work/pip-cache" PIP_DISABLE_PIP_VERSION_CHECK=1 PYTHONDONTWRITEBYTECODE=1
unset PYTHONPATH PYTHONHOME VIRTUAL_ENV

# A tiny run: the oscillating tank at l0 = 0.02 m for 0.05 s, its body
# renamed my_barge, plus a gauge g_1 and a probe bed on the floor.
sed -e 's/^\[body\.barge\]/[body.my_barge]/' "$src/data/oscillating_tank.ini" > "$work/scene.ini"
grep -q '^\[body\.my_barge\]' "$work/scene.ini" || fail "data/oscillating_tank.ini has no [body.barge] to rename"
"$bin" run "$work/scene.ini" -q --threads 1 -o "$work/run" --set domain.l0=0.02 --set time.end_time=0.05 \
  --set output.snapshot_interval=0.025 --set gauge.g_1.x=0.1 --set probe.bed.x=0.1 --set probe.bed.y=0.0 \
  > "$work/run.log" 2>&1 || { cat "$work/run.log"; fail "mps2d run"; }

"$py" -m venv --system-site-packages "$work/venv" || fail "python3 -m venv --system-site-packages"
"$work/venv/bin/pip" install --no-index --no-build-isolation -e "$src/python" > "$work/pip.log" 2>&1 \
  || { cat "$work/pip.log"; fail "pip install --no-build-isolation -e python/"; }
[ -x "$work/venv/bin/mps2d-plot" ] || fail "no mps2d-plot console script in the venv"
# The editable install leaves nothing in the source tree.
left=$(cd "$src/python" && find . -name '*.egg-info' -o -name build)
[ -z "$left" ] || fail "pip install -e left in python/: $left"

mkdir "$work/elsewhere"
cd "$work/elsewhere"
"$work/venv/bin/python" - "$work/run" "$src" <<'EOF' || fail "the readers"
import csv, os, sys
import h5py, numpy as np
import mps2d

run, src = sys.argv[1], sys.argv[2]
def check(ok, what):
    if not ok:
        sys.exit("FAIL: " + what)

check(os.path.realpath(mps2d.__file__).startswith(os.path.realpath(os.path.join(src, "python", "mps2d"))),
      f"mps2d imported from {mps2d.__file__}, not the editable source")
csv_path, h5_path = os.path.join(run, "tank_series.csv"), os.path.join(run, "tank.h5")

# The CSV by the csv module, independently of the package.
with open(csv_path, newline="") as fh:
    rows = list(csv.reader(fh))
header, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
want = ["my_barge_x", "my_barge_y", "my_barge_theta", "my_barge_omega", "my_barge_Mz", "gauge_g_1", "probe_bed"]
for c in want:
    check(c in header, f"column {c} not in the CSV header {header}")
check(not any("." in c for c in header), f"a dotted column name in {header}")
g = np.genfromtxt(csv_path, delimiter=",", names=True)
check(list(g.dtype.names) == header, f"genfromtxt names {g.dtype.names} != header {header}")
check(data.shape[0] == 51, f"{data.shape[0]} rows, expected 51 (t = 0, then 50 steps)")

s_csv = mps2d.load_series(run, source="csv")
check(list(s_csv) == header, f"load_series(csv) columns {list(s_csv)}")
for i, c in enumerate(header):
    check(np.array_equal(s_csv[c], data[:, i]), f"load_series(csv)[{c}] differs from the CSV")
s = mps2d.load_series(run)  # the h5
check(list(s) == header, f"load_series(h5) columns {list(s)} != CSV header")
with h5py.File(h5_path, "r") as f:
    for c in header:
        a = f["series"][c][()]
        check(np.array_equal(s[c], a), f"load_series(h5)[{c}] differs from /series/{c}")
        # The CSV holds 10 significant digits.
        check(np.allclose(a, s_csv[c], rtol=1e-9, atol=1e-300), f"h5 and CSV differ in {c}")
    names = sorted(f["snapshots"].keys())
    last = f["snapshots"][names[-1]]
    t_last, pos, kind = float(last.attrs["time"]), last["position"][()], last["kind"][()]
    times = [float(f["snapshots"][n].attrs["time"]) for n in names]
check(abs(s["time"][-1] - 0.05) < 1e-12 and abs(s["my_barge_x"][0] - 0.35) < 0.01,
      f"time ends at {s['time'][-1]}, barge starts at x = {s['my_barge_x'][0]}")
check(np.allclose(mps2d.snapshot_times(run), times) and len(times) == 3, f"snapshot_times {mps2d.snapshot_times(run)}")
snap = mps2d.load_snapshot(h5_path, -1)
check(snap["time"] == t_last and np.array_equal(snap["position"], pos) and np.array_equal(snap["kind"], kind),
      "load_snapshot(-1) differs from the last /snapshots group")
check(mps2d.load_snapshot(run, 0)["time"] == 0.0, "snapshot 0 is not at t = 0")

r = mps2d.load_run(run)
check(list(r["bodies"]) == ["my_barge"] and list(r["gauges"]) == ["g_1"] and list(r["probes"]) == ["bed"],
      f"load_run: bodies {list(r['bodies'])}, gauges {list(r['gauges'])}, probes {list(r['probes'])}")
check(list(r["bodies"]["my_barge"])[:3] == ["x", "y", "theta"] and not r["other"],
      f"load_run body columns {list(r['bodies']['my_barge'])}, other {list(r['other'])}")
check(np.array_equal(r["bodies"]["my_barge"]["theta"], s["my_barge_theta"]), "load_run's body theta")
check(np.array_equal(r["gauges"]["g_1"], s["gauge_g_1"]), "load_run's gauge column")
check(np.array_equal(r["probes"]["bed"], s["probe_bed"]), "load_run's probe column")
rc = mps2d.load_run(csv_path, source="csv")  # the CSV alone: names from the columns
check(list(rc["bodies"]) == ["my_barge"] and list(rc["gauges"]) == ["g_1"], "load_run from the CSV")

# A CSV of the old dotted names (barge.x, gauge.g4) reads under today's.
old = os.path.join(os.getcwd(), "old")
os.makedirs(old)
with open(os.path.join(old, "old_series.csv"), "w") as fh:
    fh.write("time,barge.x,gauge.g4\n0.1,0.35,0.01\n0.2,0.36,")  # and a partial last line
o = mps2d.load_series(old)
check(list(o) == ["time", "barge_x", "gauge_g4"] and list(o["barge_x"]) == [0.35], f"old CSV read as {o}")

try:
    mps2d.load_series(os.getcwd() + "/nothing_here")
    check(False, "load_series on a missing folder did not raise")
except mps2d.RunNotFound as e:
    check("no such file or folder" in str(e), str(e))
print("readers: %d columns, %d rows, %d snapshots checked" % (len(header), data.shape[0], len(times)))
EOF

# The figures, by the console script and by python -m.
expect="tank_body_my_barge.png tank_gauges.png tank_probes.png tank_energy.png tank_solver.png tank_snapshot.png"
"$work/venv/bin/mps2d-plot" "$work/run" --out "$work/png1" > "$work/plot1.txt" || fail "mps2d-plot"
"$work/venv/bin/python" -m mps2d.plot "$work/run" --out "$work/png2" > "$work/plot2.txt" || fail "python -m mps2d.plot"
for d in png1 png2; do
  for f in $expect; do
    [ -s "$work/$d/$f" ] || fail "$d/$f not written"
    [ "$(head -c 8 "$work/$d/$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || fail "$d/$f is not a PNG"
  done
  [ "$(ls "$work/$d" | wc -l)" -eq 6 ] || fail "$d holds $(ls "$work/$d")"
done
[ "$(wc -l < "$work/plot1.txt")" -eq 6 ] || fail "mps2d-plot printed $(cat "$work/plot1.txt")"

# No run: exit 2, a message, nothing written.
mkdir "$work/empty"
set +e
"$work/venv/bin/mps2d-plot" "$work/empty" --out "$work/png3" > "$work/empty.out" 2> "$work/empty.err"
code=$?
set -e
[ $code -eq 2 ] || fail "mps2d-plot on an empty folder exited $code"
grep -q "no mps2d run here" "$work/empty.err" || fail "mps2d-plot on an empty folder said: $(cat "$work/empty.err")"
[ ! -e "$work/png3" ] || fail "mps2d-plot on an empty folder made its --out folder"

# The scripts, uninstalled, under Debian's python3.
"$py" "$src/scripts/read_run.py" "$work/run" > "$work/read_run.txt" || fail "read_run.py"
grep -q "^bodies: *my_barge$" "$work/read_run.txt" || fail "read_run.py: $(cat "$work/read_run.txt")"
grep -q "^  probe_bed " "$work/read_run.txt" || fail "read_run.py lists no probe_bed"
cp -r "$work/run" "$work/run_cmp"
"$py" "$src/scripts/plot_comparison.py" "$work/run_cmp" > "$work/cmp.txt" 2>&1 ||
  fail "plot_comparison.py on a run: $(cat "$work/cmp.txt")"
grep -q "is one run, not a comparison" "$work/cmp.txt" ||
  fail "plot_comparison.py did not say so: $(cat "$work/cmp.txt")"
[ -s "$work/run_cmp/tank_body_my_barge.png" ] || fail "plot_comparison.py on a run wrote no figure"
set +e
"$py" "$src/scripts/plot_comparison.py" "$work/empty" > "$work/cmp_empty.txt" 2>&1
code=$?
set -e
[ $code -ne 0 ] || fail "plot_comparison.py on an empty folder exited 0"
grep -q "no comparison here" "$work/cmp_empty.txt" ||
  fail "plot_comparison.py on an empty folder: $(cat "$work/cmp_empty.txt")"
[ -z "$(ls "$work/empty")" ] || fail "plot_comparison.py wrote into the empty folder"

echo "PASS: package installed in a venv, readers checked, $(echo $expect | wc -w) figures by each entry point,"\
  "scripts OK"
