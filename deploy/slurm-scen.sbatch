#!/bin/bash
# A Slurm job array running `fusionnav scen` (or `compare`) as N deterministic shards, one per
# array task, then merging them in a dependent job:
#
#   sbatch deploy/slurm-scen.sbatch                       # submits the array (tasks 1..8)
#   sbatch --dependency=afterok:<jobid> --wrap \
#       'fusionnav merge shards/scen-*.json > scen-report.txt'
#
# Slurm numbers the tasks with SLURM_ARRAY_TASK_ID (1..8 here) and tells each the count in
# SLURM_ARRAY_TASK_COUNT; shard K/N is the K-th slice of the queries in file order, so the
# merged report is the one a single run prints (byte for byte with --no-timings).
#SBATCH --job-name=fusionnav-scen
#SBATCH --array=1-8
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
#SBATCH --output=logs/scen-%a.log
set -euo pipefail
SCEN=${SCEN:-crates/fusionnav/tests/data/movingai/brc202d.map.scen}
N=${SLURM_ARRAY_TASK_COUNT:-8}
K=${SLURM_ARRAY_TASK_ID:?run me as a job array (sbatch --array=1-N)}
mkdir -p shards
fusionnav scen "$SCEN" --planner improved --shard "$K/$N" > "shards/scen-$K.json.part"
mv "shards/scen-$K.json.part" "shards/scen-$K.json"
