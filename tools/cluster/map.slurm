#!/bin/bash
# A stability map as a Slurm job array: task i of n computes every n-th point of the map
# (`floquet-lab study sweep --shard i/n`) into shards/i.jsonl; `study merge` then joins them.
#
#   sbatch --array=0-999 tools/cluster/map.slurm      # 1000 tasks for a 1000 × 1000 map
#   floquet-lab study merge shards/*.jsonl --json > map.json
#
# Environment: FLOQUET (the CLI, default floquet-lab on PATH), MAP (the sweep's arguments,
# default a 1000 × 1000 map of the 5-blade rotor over μ and θ0), SHARDS (default: the
# array's task count), OUT (default shards).
#SBATCH --job-name=floquet-map
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=floquet-map-%A_%a.log
set -euo pipefail
FLOQUET=${FLOQUET:-floquet-lab}
MAP=${MAP:---preset paper-5-blade --tol 1e-6 --param mu --from 0 --to 0.5 --points 1000 --param2 th0 --from2 0 --to2 0.4 --points2 1000}
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run it as a job array (sbatch --array=0-N), or set SHARDS}}
TASK=${SLURM_ARRAY_TASK_ID:?run it as a job array (sbatch --array=0-N)}
OUT=${OUT:-shards}
mkdir -p "$OUT"
# Written under a temporary name first: a task killed halfway leaves no shard that looks whole.
# shellcheck disable=SC2086 # MAP is a list of arguments
"$FLOQUET" study sweep $MAP --shard "$TASK/$SHARDS" > "$OUT/$TASK.jsonl.part"
mv "$OUT/$TASK.jsonl.part" "$OUT/$TASK.jsonl"
