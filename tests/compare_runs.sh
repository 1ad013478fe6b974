#!/usr/bin/env bash
# compare_runs.sh RUN_DIR SIM_DIR: exit 0 when trajectories.csv, metrics.csv,
# events.csv and links.csv of a run folder equal swarm-sim's byte for byte, and so does
# recording.mcap when swarm-sim wrote one (docs/RECORDING.md); prints one line per file
# and, for a file that differs, its first differing lines (stderr).
set -u
(($# == 2)) || { echo "usage: $0 RUN_DIR SIM_DIR" >&2; exit 2; }
status=0
for f in trajectories.csv metrics.csv events.csv links.csv; do
  if cmp -s "$1/$f" "$2/$f"; then
    echo "   $f identical ($(wc -l <"$2/$f") lines)"
  else
    echo "   $f DIFFERS; first differing lines:" >&2
    diff "$1/$f" "$2/$f" | head -n 10 >&2
    status=1
  fi
done
if [[ -f $2/recording.mcap ]]; then
  if cmp -s "$1/recording.mcap" "$2/recording.mcap"; then
    echo "   recording.mcap identical ($(stat -c %s "$2/recording.mcap") bytes)"
  else
    echo "   recording.mcap DIFFERS: $(cmp "$1/recording.mcap" "$2/recording.mcap" 2>&1 | head -n 1)" >&2
    status=1
  fi
fi
exit "$status"
