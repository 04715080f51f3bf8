#!/bin/bash
# A vibrodyn sweep as a Slurm job array: task i of N runs shard i/N of the grid into its own
# file; a last job merges the shards. Every task is resumable: a task that is preempted, killed or
# out of time is simply resubmitted with the same command and continues where it stopped.
#
#   sbatch --array=0-7 docs/slurm/sweep_array.sh          # 8 shards
#   # when all tasks are done (or: sbatch --dependency=afterok:<jobid> ... merge job):
#   vibrodyn merge results/sweep.csv results/sweep.shard*.csv
#
# Adjust MODEL, the grid (ARGS), the time limit and the thread count to the study. Each point is
# one steady state (about 1 s of CPU for the Fig. 5 feeder with feed); a task uses
# --cpus-per-task threads.
#
#SBATCH --job-name=vibrodyn-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=results/slurm-%A_%a.out
#SBATCH --requeue

set -euo pipefail

MODEL=${MODEL:-examples/feeder_frahm.toml}
ARGS=${ARGS:---omega 95:119:0.25 --K 1.0,1.25,1.5 --feed-mass 400,800}
OUT_DIR=${OUT_DIR:-results}
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as a job array: sbatch --array=0-N}}
TASK=${SLURM_ARRAY_TASK_ID:?run as a job array: sbatch --array=0-N}
# The shard index must count from 0: use --array=0-(N-1).
INDEX=$((TASK - ${SLURM_ARRAY_TASK_MIN:-0}))

mkdir -p "$OUT_DIR"
# shellcheck disable=SC2086 # ARGS is a list of words
vibrodyn sweep "$MODEL" $ARGS \
    --shard "$INDEX/$SHARDS" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" \
    --out "$OUT_DIR/sweep.shard$INDEX.csv"
