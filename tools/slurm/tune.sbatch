#!/bin/bash
# tools/tune.py's searches as a Slurm job array, one share of the searches per task, the journal
# the merge point, then a job that writes the results (docs/sweeps.md, "Tuning on a cluster";
# tests/slurm_test.sh runs the recipe on a single-node Slurm it starts):
#
#   jid=$(sbatch --parsable --array=0-$((n - 1)) tools/slurm/tune.sbatch --journal J TUNE_ARGS...)
#   sbatch --dependency=afterok:$jid --output=slurm-%x-finish-%j.out tools/slurm/tune.sbatch --finish --journal J TUNE_ARGS...
#
# TUNE_ARGS are tools/tune.py's (--controllers, --out, --conditions, --seeds, ...), the same for
# every job. Task K of N runs the searches i with i % N == K (`tune.py --task K/N`), appending
# each finished one to J.task-K and its evaluations to J.task-K.evaluations: a requeued or
# resubmitted task resumes, a search stopped part-way too. The finishing job reads J and every
# J.task-K, checks each entry against this build, and writes --out (and --record); a search no
# task finished is run there. The result is the one a single machine gets (the search is
# deterministic). Paths are taken against the submit directory (a shared file system); WMR names
# the binary (default build/wmr). A task runs as many searches at once as it has CPUs
# (sbatch --cpus-per-task=C).
#
# Limits: a search of the first protocol costs 100 to 600 s of one CPU, of the second (realistic
# conditions, two noise seeds) twice that, and mpc's about a hundred times more (configs/TUNING.md
# gives each); 8 hours holds any one search but mpc's: its task ends at the limit, the finishing
# job (afterok) does not start, and `TUNE_TASKS=N sbatch --array=K tools/slurm/tune.sbatch ...`
# resubmits that task alone, resuming from its evaluations, before the finishing job is submitted
# again. A task's process takes about 120 MB plus 110 MB per worker.
#SBATCH --job-name=wmr-tune
#SBATCH --output=slurm-%x-%A_%a.out
#SBATCH --time=08:00:00
#SBATCH --mem-per-cpu=256M
set -euo pipefail
wmr="${WMR:-build/wmr}"
if [ "${1:-}" = "--finish" ]; then
  shift
  exec /usr/bin/python3 tools/tune.py --wmr "$wmr" --jobs "${SLURM_CPUS_PER_TASK:-1}" "$@"
fi
: "${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N-1 (or --finish after it)}"
# TUNE_TASKS=N: a task of an N-task tuning resubmitted alone (sbatch --array=K), e.g. after its
# time limit; it resumes where it stopped
n="${TUNE_TASKS:-${SLURM_ARRAY_TASK_COUNT:?}}"
if [ -z "${TUNE_TASKS:-}" ] && { [ "${SLURM_ARRAY_TASK_MIN:-0}" != 0 ] || [ "${SLURM_ARRAY_TASK_MAX:-}" != $((n - 1)) ]; }; then
  echo "tune.sbatch: the array must be 0-$((n - 1)) (got ${SLURM_ARRAY_TASK_MIN:-?}-${SLURM_ARRAY_TASK_MAX:-?}); a task resubmitted alone needs TUNE_TASKS=N" >&2
  exit 2
fi
exec /usr/bin/python3 tools/tune.py --wmr "$wmr" --jobs "${SLURM_CPUS_PER_TASK:-1}" --task "$SLURM_ARRAY_TASK_ID/$n" "$@"
