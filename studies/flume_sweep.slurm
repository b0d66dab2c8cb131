#!/bin/bash
# The Table 1 sweep (studies/flume_sweep) as a Slurm array job: one array
# task per case, then a collect job that runs once every case has ended well.
# An example: set the partition, account and paths for your cluster.
#
# Submit from the repository's root, after building (cmake --build build):
#
#   OUT=$PWD/results/flume_sweep
#   runs=$(sbatch --parsable --array=0-$(($(build/studies/flume_sweep --list | wc -l) - 1)) \
#          --export=ALL,OUT=$OUT studies/flume_sweep.slurm)
#   sbatch --dependency=afterok:$runs --export=ALL,OUT=$OUT,COLLECT=1 studies/flume_sweep.slurm
#
# then, anywhere with matplotlib: /usr/bin/python3 studies/plot_flume_sweep.py $OUT
#
# Re-run only some cases (say 4 and 13 failed or changed):
#   sbatch --array=4,13 --export=ALL,OUT=$OUT studies/flume_sweep.slurm
# and collect again. Extra sweep options (the same for every case and the
# collect, e.g. a coarse sweep) go in SWEEP_OPTS:
#   --export=ALL,OUT=$OUT,SWEEP_OPTS="--l0 0.04 --duration 12"
# The paddle calibrated in the empty flume (README "The Table 1 sweep"): first
# the six no-body cases into a folder of their own, then every case with
#   --array=0,3,6,9,12,15 --export=ALL,OUT=$PWD/results/flume_uncalibrated
#   --export=ALL,OUT=$OUT,SWEEP_OPTS="--calibrate-from $PWD/results/flume_uncalibrated"
#
# Resources: one case at the seed's resolution (l0 = 0.02 m, about 30,000
# particles, 20 s simulated) is one process; OpenMP threads =
# --cpus-per-task. The same build and thread count give the same numbers.
#SBATCH --job-name=flume_sweep
#SBATCH --cpus-per-task=4
#SBATCH --mem=2G
#SBATCH --time=12:00:00
#SBATCH --output=flume_sweep_%A_%a.out

set -euo pipefail
: "${OUT:?set OUT to the output folder of the sweep (sbatch --export=ALL,OUT=...)}"
SWEEP=${SWEEP:-build/studies/flume_sweep}
if [ -n "${COLLECT:-}" ]; then
  exec "$SWEEP" --collect "$OUT"
fi
: "${SLURM_ARRAY_TASK_ID:?submit as an array job (sbatch --array=...), or with COLLECT=1}"
# shellcheck disable=SC2086  # SWEEP_OPTS is a list of options: split on purpose
exec "$SWEEP" --case "$SLURM_ARRAY_TASK_ID" --out "$OUT" --threads "${SLURM_CPUS_PER_TASK:-1}" ${SWEEP_OPTS:-}
