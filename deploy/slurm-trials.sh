#!/bin/bash
# A batch of trials as a Slurm job array: task K of N runs the K-th slice of the seeds and writes
# shard-K.jsonl; a job that depends on the whole array merges them into the batch's statistics
# (the same, bit for bit, as one machine running the batch).
#
#   sbatch --array=1-16 deploy/slurm-trials.sh --preset paper --seeds 100000
#   # when it is done (or submitted with the merge job below):
#   shoal merge out/shard-*.jsonl
#
# Every argument goes to `shoal trials`. SHOAL is the binary (default: shoal on the PATH; with
# Apptainer: SHOAL="apptainer exec shoal.sif /shoal"). OUT is the folder the shards go to.
#SBATCH --job-name=shoal-trials
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=out/slurm-%A_%a.log
set -euo pipefail
SHOAL=${SHOAL:-shoal}
OUT=${OUT:-out}
mkdir -p "$OUT"
K=${SLURM_ARRAY_TASK_ID:?run this with sbatch --array=1-N}
N=${SLURM_ARRAY_TASK_COUNT:?run this with sbatch --array=1-N}
# Write to a temporary name, so a shard cut short by a failure is never merged as whole.
$SHOAL trials "$@" --shard "$K/$N" --format jsonl > "$OUT/shard-$K.jsonl.part"
mv "$OUT/shard-$K.jsonl.part" "$OUT/shard-$K.jsonl"
# The last task to finish submits nothing: merge with a dependent job, e.g.
#   sbatch --dependency=afterok:$ARRAY_JOB_ID --wrap "shoal merge $OUT/shard-*.jsonl > $OUT/stats.txt"
