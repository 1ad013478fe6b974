#!/usr/bin/env bash
# run_fuzz.sh TARGET CORPUS WORKDIR SECONDS [LIBFUZZER ARGS...]: fuzzes TARGET for SECONDS
# starting from the committed CORPUS (read only) plus WORKDIR/new (new inputs land there);
# a crash, leak, timeout (an input running over 30 s: generous, as shared CI machines stall)
# or out-of-memory leaves its input in WORKDIR and fails the test.
set -euo pipefail
target=$1 corpus=$2 work=$3 seconds=$4
shift 4
mkdir -p "$work/new"
exec "$target" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=512 \
  -max_len=8192 -artifact_prefix="$work/" -print_final_stats=1 "$@" "$work/new" "$corpus"
