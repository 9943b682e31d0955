#!/usr/bin/env bash
# A power map as a Slurm job array: each array task runs one shard of a case list
# (docs/cli.md §11). Write the cases, submit, merge:
#
#   gyro-sim cases power-map --periods 3:15:0.25 --amplitudes-deg 2:20:0.5 > cases.jsonl
#   mkdir -p logs results     # Slurm opens --output's file before the script runs
#   sbatch --array=0-31 docs/cluster/power-map.sbatch
#   gyro-sim merge results/*.jsonl --as power-map --json > power-map.json
#
# run-cases takes --shard from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and
# SLURM_ARRAY_TASK_COUNT; --resume lets a requeued or resubmitted task go on where it
# stopped (finished cases are kept, a torn last line is cut off and its case run again).
#SBATCH --job-name=gyro-power-map
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --requeue
#SBATCH --output=logs/%x-%A_%a.out

set -euo pipefail
mkdir -p results logs
# One rayon thread per core Slurm gave the task.
export RAYON_NUM_THREADS="${SLURM_CPUS_PER_TASK:-1}"
exec gyro-sim run-cases "${CASES:-cases.jsonl}" \
    --out "results/results-${SLURM_ARRAY_TASK_ID}.jsonl" --resume
