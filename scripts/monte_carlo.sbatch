#!/bin/bash
# One shard of a quadctl Monte Carlo campaign per Slurm array task (docs/monte-carlo.md §7).
#
#   sbatch --array=1-8 scripts/monte_carlo.sbatch OUT_DIR --runs 100000 --seed 1 [options...]
#   # when every task has finished (or: sbatch --dependency=afterok:<job id> ...):
#   monte_carlo merge OUT_DIR/shard-*-of-8.jsonl --summary OUT_DIR/summary.json
#
# Array task K of N (K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1,
# N = SLURM_ARRAY_TASK_COUNT; the array must be contiguous with step 1, e.g. --array=1-8 or
# --array=0-7, and may be throttled with %M) runs
#   $MONTE_CARLO [options...] --shard K/N --threads $SLURM_CPUS_PER_TASK
#                --jsonl OUT_DIR/shard-K-of-N.jsonl --summary OUT_DIR/shard-K-of-N.summary.json
# Every option after OUT_DIR goes to monte_carlo unchanged (--runs, --seed, --config,
# --controllers, the distributions...); it must be the same for every task.
# MONTE_CARLO names the binary (default: monte_carlo on PATH); sbatch passes the submitting
# shell's environment on, so `MONTE_CARLO=build/examples/monte_carlo sbatch ...` works.
# Ask for more cores per shard with sbatch --cpus-per-task=T.
#SBATCH --job-name=quadctl-mc
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail

if [[ $# -lt 1 ]]; then
  echo "monte_carlo.sbatch: usage: sbatch --array=1-N monte_carlo.sbatch OUT_DIR [monte_carlo options...]" >&2
  exit 2
fi
if [[ -z "${SLURM_ARRAY_TASK_ID:-}" || -z "${SLURM_ARRAY_TASK_COUNT:-}" ]]; then
  echo "monte_carlo.sbatch: not an array task: submit with sbatch --array=1-N" >&2
  exit 2
fi
min=${SLURM_ARRAY_TASK_MIN:-1}
max=${SLURM_ARRAY_TASK_MAX:-$SLURM_ARRAY_TASK_COUNT}
count=$SLURM_ARRAY_TASK_COUNT
if [[ "${SLURM_ARRAY_TASK_STEP:-1}" != 1 || $((max - min + 1)) -ne $count ]]; then
  echo "monte_carlo.sbatch: the array must be contiguous with step 1 (--array=1-N), got $min-$max, $count tasks" >&2
  exit 2
fi

out=$1
shift
k=$((SLURM_ARRAY_TASK_ID - min + 1))
mkdir -p "$out"
exec "${MONTE_CARLO:-monte_carlo}" "$@" \
  --shard "$k/$count" \
  --threads "${SLURM_CPUS_PER_TASK:-1}" \
  --jsonl "$out/shard-$k-of-$count.jsonl" \
  --summary "$out/shard-$k-of-$count.summary.json"
