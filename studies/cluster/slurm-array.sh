#!/bin/bash
# Run a study as a Slurm job array, one shard per array task, then merge the shards.
#
#   sbatch --array=0-15 studies/cluster/slurm-array.sh STUDY.toml RESULTS_DIR
#   # when the array is done (or with --dependency=afterok:<array job id>):
#   fractrack study merge RESULTS_DIR/shard-* --out RESULTS_DIR/study
#
# Task K of an array of N tasks runs `fractrack study STUDY.toml --shard K/N`: the runs with
# run mod N = K, into RESULTS_DIR/shard-K. A task that is requeued or restarted resumes
# (--resume) where it stopped. The merge checks that the shards are of the same study and
# cover every run exactly once, and writes the same files as one unsharded run.
#
#SBATCH --job-name=fractrack-study
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=fractrack-study-%A_%a.log
#SBATCH --requeue
set -euo pipefail

if [ "$#" -ne 2 ]; then
    echo "usage: sbatch --array=0-<N-1> $0 STUDY.toml RESULTS_DIR" >&2
    exit 2
fi
study=$1
results=$2
: "${SLURM_ARRAY_TASK_ID:?run this script with sbatch --array=0-<N-1>}"
k=$((SLURM_ARRAY_TASK_ID - ${SLURM_ARRAY_TASK_MIN:-0}))
n=${SLURM_ARRAY_TASK_COUNT:?}

exec fractrack study "$study" --shard "$k/$n" --out "$results/shard-$k" --resume \
    --threads "${SLURM_CPUS_PER_TASK:-1}"
