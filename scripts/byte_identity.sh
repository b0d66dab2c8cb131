#!/usr/bin/env bash
# A refactor must change no number. This builds the mps2d program of two
# commits side by side, runs every shipped scene (data/*.ini; data/bodies_test/ holds
# fragments that tests complete) briefly with each, and compares the run folders with
# scripts/compare_runs.py (series CSV and XDMF byte for byte; every HDF5
# dataset and result attribute).
#
#   scripts/byte_identity.sh OLD NEW [END_TIME] [WORK]
#
# OLD, NEW: commits (e.g. HEAD~1 HEAD). END_TIME: simulated seconds per scene
# (default 0.05; snapshots every 0.01 s). WORK: where the two builds and the
# runs go (default a new temporary folder, kept for a look at the runs).
# Exit 0 when every scene is identical.
# About 10 minutes on 2 cores, most of it the two builds.
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n '2,14p' "$0"; exit 2; }
repo=$(git -C "$(dirname "$0")/.." rev-parse --show-toplevel)
old=$(git -C "$repo" rev-parse --verify "$1^{commit}")
new=$(git -C "$repo" rev-parse --verify "$2^{commit}")
end_time=${3:-0.05}
work=${4:-$(mktemp -d)}
mkdir -p "$work"
echo "old $old, new $new, t_end $end_time s, in $work"

build() {  # build LABEL COMMIT: the mps2d program of COMMIT in $work/LABEL
  local src=$work/$1-src
  if [[ ! -d $src ]]; then
    git -C "$repo" worktree add --detach "$src" "$2" >/dev/null
  else
    git -C "$src" checkout --quiet --detach "$2"
  fi
  cmake -S "$src" -B "$work/$1-build" -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$work/$1-build" -j2 --target mps2d >/dev/null
}
build old "$old"
build new "$new"

status=0
for scene in "$repo"/data/*.ini; do
  name=$(basename "$scene" .ini)
  for label in old new; do
    rm -rf "$work/run-$label-$name"
    OMP_NUM_THREADS=1 "$work/$label-build/app/mps2d" run "$scene" -o "$work/run-$label-$name" --quiet --threads 1 \
      --set time.end_time="$end_time" --set output.snapshot_interval=0.01 >/dev/null 2>"$work/run-$label-$name.err" ||
      echo "$name ($label): exit $? ($(tail -n1 "$work/run-$label-$name.err"))"
  done
  /usr/bin/python3 "$repo/scripts/compare_runs.py" "$work/run-old-$name" "$work/run-new-$name" | tail -n 5 || status=1
done
git -C "$repo" worktree remove --force "$work/old-src"
git -C "$repo" worktree remove --force "$work/new-src"
exit $status
