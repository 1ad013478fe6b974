#!/usr/bin/env bash
# The independent reader test of issue 11 (docs/RECORDING.md): swarm-sim records a run,
# the official @mcap/core (build/npm, installed by `swarm test`) reads recording.mcap and
# checks channels, schemas, message counts (= recorded steps x UAVs per map channel) and
# that the maps of one step equal the engine's own (swarm-sim --dump-maps). Then the
# checker must refuse the same file with a byte flipped in a chunk, and truncated.
#
#   independent_reader_test.sh SWARM_SIM SCENARIO WORKDIR CHECKER NPM_DIR [--set K=V]...
set -u
(($# >= 5)) || { echo "usage: $0 SWARM_SIM SCENARIO WORKDIR CHECKER NPM_DIR [--set K=V]..." >&2; exit 2; }
sim=$1 scenario=$2 work=$3 checker=$4 npm_dir=$5
shift 5
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
[[ -d $npm_dir/node_modules/@mcap/core ]] ||
  fail "no @mcap/core in $npm_dir: launch/swarm test installs it (or: npm install --prefix $npm_dir @mcap/core@2.2.2 @mcap/support@1.1.0 @foxglove/crc@0.0.3 protobufjs@8.8.1 @foxglove/schemas@2.1.0)"
export SWARM_NPM_DIR=$npm_dir
rm -rf "$work"
mkdir -p "$work"
step=${DUMP_STEP:-40}
"$sim" "$scenario" --out "$work/run" --quiet --dump-maps "$step:$work/maps.bin" "$@"
rc=$?
[[ $rc == 0 || $rc == 3 ]] || fail "swarm-sim exited with $rc"
[[ -f $work/run/recording.mcap ]] || fail "no recording.mcap in the run folder"
# What the run says it recorded: config.yaml (layers, every_steps, grid, team), metrics.csv (steps).
python3 - "$work/run" "$work/expect.json" <<'PY' || fail "cannot write expect.json"
import csv, json, sys, yaml
run, out = sys.argv[1], sys.argv[2]
cfg = yaml.safe_load(open(f"{run}/config.yaml"))
rec = cfg["recording"]
steps = [int(r["step"]) for r in csv.DictReader(open(f"{run}/metrics.csv"))]
json.dump({"team_size": cfg["team"]["size"], "cells_x": cfg["grid"]["cells_x"], "cells_y": cfg["grid"]["cells_y"],
           "layers": rec["maps"], "steps": [k for k in steps if k % rec["every_steps"] == 0]}, open(out, "w"))
PY
node "$checker" "$work/run/recording.mcap" --expect "$work/expect.json" --dump "$work/maps.bin" --step "$step" \
  >"$work/check.json" || { cat "$work/check.json" >&2; fail "the official reader refused the recording"; }
python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print("   %d messages, %d chunks, %d checks passed" % (d["messages"], d["chunks"], len(d["checks"])))' "$work/check.json"

# A corrupted file must make the check fail: a byte flipped inside the second chunk...
python3 - "$work/run/recording.mcap" "$work/flipped.mcap" "$work/check.json" <<'PY'
import json, sys
data = bytearray(open(sys.argv[1], "rb").read())
start, length = json.load(open(sys.argv[3]))["chunk_spans"][min(1, len(json.load(open(sys.argv[3]))["chunk_spans"]) - 1)]
data[start + length // 2] ^= 0x55
open(sys.argv[2], "wb").write(data)
PY
if node "$checker" "$work/flipped.mcap" --expect "$work/expect.json" >"$work/flipped.json"; then
  fail "the checker accepted a file with a flipped chunk byte"
fi
echo "   flipped chunk byte refused: $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["error"])' "$work/flipped.json")"
# ... and the file cut in half.
head -c $(($(stat -c %s "$work/run/recording.mcap") / 2)) "$work/run/recording.mcap" >"$work/truncated.mcap"
if node "$checker" "$work/truncated.mcap" --expect "$work/expect.json" >"$work/truncated.json"; then
  fail "the checker accepted a truncated file"
fi
echo "   truncated file refused: $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["error"])' "$work/truncated.json")"
echo "PASS"
