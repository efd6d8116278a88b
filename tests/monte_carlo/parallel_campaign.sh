#!/bin/bash
# A Monte Carlo campaign through GNU parallel (docs/monte-carlo.md §7): the 3 shards run as 3
# parallel jobs, are merged, and the merged summary must equal the unsharded run's byte for
# byte. Exit 77 (ctest: skipped) when GNU parallel is not installed (Debian: parallel).
#
#   parallel_campaign.sh MONTE_CARLO WORK_DIR
set -u
if [[ $# -ne 2 ]]; then
  echo "usage: parallel_campaign.sh MONTE_CARLO WORK_DIR" >&2
  exit 2
fi
mc=$1
work=$2
if ! command -v parallel >/dev/null 2>&1; then
  echo "SKIPPED: GNU parallel is not installed (Debian: apt-get install parallel)"
  exit 77
fi
if ! parallel --version 2>/dev/null | grep -q "GNU parallel"; then
  echo "SKIPPED: 'parallel' is not GNU parallel (moreutils has another one)"
  exit 77
fi
rm -rf "$work"
mkdir -p "$work/out" || exit 1
campaign=(--runs 24 --seed 5 --controllers saa-pd,geometric --duration 2
  --mass-error normal:0,0.15 --wind uniform:0,1 --latency uniform:0,6 --rotor-lag uniform:0,0.05)

"$mc" "${campaign[@]}" --jsonl "$work/unsharded.jsonl" --summary "$work/unsharded.summary.json" ||
  { echo "FAILED: the unsharded run"; exit 1; }
# The command of docs/monte-carlo.md §7 (HOME: parallel keeps its state there).
HOME="$work" parallel --will-cite -j 2 --halt now,fail=1 \
  "$mc" "${campaign[@]}" --threads 1 --shard {}/3 \
  --jsonl "$work/out/shard-{}-of-3.jsonl" --summary "$work/out/shard-{}-of-3.summary.json" \
  ::: 1 2 3 || { echo "FAILED: parallel"; exit 1; }
"$mc" merge "$work"/out/shard-*-of-3.jsonl --summary "$work/merged.summary.json" ||
  { echo "FAILED: merge"; exit 1; }
if ! cmp "$work/unsharded.summary.json" "$work/merged.summary.json"; then
  echo "FAILED: the merged summary differs from the unsharded one"
  exit 1
fi
echo "PASSED: the merged summary of 3 shards run by GNU parallel equals the unsharded one"
