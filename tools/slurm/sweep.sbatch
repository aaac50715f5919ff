#!/bin/bash
# A wmr sweep as a Slurm job array, one shard per task, then a merge job and, optionally, the box
# plots (docs/sweeps.md, "Robustness sweeps"; tests/slurm_test.sh runs the recipe of
# docs/sweeps.md on a single-node Slurm it starts):
#
#   jid=$(sbatch --parsable --array=0-$((n - 1)) tools/slurm/sweep.sbatch "$sweep" sweep)
#   mid=$(sbatch --parsable --dependency=afterok:$jid --output=slurm-%x-merge-%j.out tools/slurm/sweep.sbatch --merge sweep)
#   sbatch --dependency=afterok:$mid --output=slurm-%x-report-%j.out tools/slurm/sweep.sbatch --report sweep
#
# Task K of an array of N writes DIR/shard-K (`wmr sweep SWEEP --shard K/N`), the layout of the
# GNU parallel recipe too; `--merge DIR` merges DIR/shard-* into DIR/merged; `--report DIR`
# draws DIR/merged/boxplots.png and .pdf (tools/sweep_plots.py). Paths are taken against the
# submit directory (a shared file system); WMR names the binary (default build/wmr). A task runs
# `--jobs` as many runs as it has CPUs (`sbatch --cpus-per-task=C`); a requeued task resumes its
# shard. A task whose shard holds failed runs succeeds (they are results; wmr sweep exits 1 for
# them): an error that loses runs shows in the merge, which refuses a missing run.
#
# Limits, from the measured cost of a run (docs/sweeps.md, "Time and memory"): a 20 s MuJoCo run
# of the paper's sine takes about 0.2 s of one CPU and a sweep process about 25 MB plus 25 MB per
# parallel run. 30 minutes is 9000 such runs per CPU, or 3000 on a node three times slower;
# 128 MB per CPU holds a task with one run per CPU. Raise --time for larger shards (sbatch --time).
#SBATCH --job-name=wmr-sweep
#SBATCH --output=slurm-%x-%A_%a.out
#SBATCH --time=00:30:00
#SBATCH --mem-per-cpu=128M
set -euo pipefail
wmr="${WMR:-build/wmr}"
if [ "${1:-}" = "--merge" ] || [ "${1:-}" = "--report" ]; then
  [ $# -eq 2 ] || { echo "usage: sweep.sbatch --merge DIR | --report DIR" >&2; exit 2; }
  if [ "$1" = "--report" ]; then
    exec /usr/bin/python3 tools/sweep_plots.py "$2/merged" --wmr "$wmr"
  fi
  shopt -s nullglob
  shards=("$2"/shard-*)
  [ ${#shards[@]} -gt 0 ] || { echo "sweep.sbatch: no $2/shard-* to merge" >&2; exit 2; }
  exec "$wmr" merge "${shards[@]}" --out "$2/merged" --force
fi
[ $# -ge 2 ] || { echo "usage: sweep.sbatch SWEEP DIR [wmr sweep options]" >&2; exit 2; }
sweep="$1" dir="$2"
shift 2
: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N-1}"
n="${SLURM_ARRAY_TASK_COUNT:?}"
# --shard K/N needs the tasks numbered 0..N-1
if [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((n - 1)) ]; then
  echo "sweep.sbatch: the array must be 0-$((n - 1)) (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?})" >&2
  exit 2
fi
"$wmr" sweep "$sweep" --shard "$SLURM_ARRAY_TASK_ID/$n" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --out "$dir/shard-$SLURM_ARRAY_TASK_ID" "$@" || [ $? -eq 1 ]
