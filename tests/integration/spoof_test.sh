#!/usr/bin/env bash
# Bad DDS input during a real mission (Scenario 1): swarm-world, swarm-agent 1..3 and
# swarm-spoof playing agent 4 faithfully but writing, from its legit participant at one
# step, samples for a wrong step, maps of the wrong size, NaN / inf maps, a bad turn and
# duplicates; plus a rogue participant announcing READY for an unknown id, for an id a
# live agent holds, with a wrong mission hash and for another world, and writing
# Share/Command/MapTelemetry claiming an unknown id and agent 2. Checks: every bad
# sample is refused, counted in summary.json "rejections" (exact counts for the
# injected ones), the first of each kind.reason logged in full (docs/DDS.md); the run equals
# swarm-sim byte for byte; nothing is left behind.
#
#   spoof_test.sh BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR
set -u
(($# == 5)) || { echo "usage: $0 BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
bin=$1 sim=$2 scenario=$3 domain=$4 work=$5
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

wid="spoof-test-$$-$(date +%s%N)"
# Paced (4 ms a step, ~5 s) so the rogue acts while the mission runs; pacing does not
# change the result.
"$bin/world/swarm-world" "$scenario" --domain "$domain" --world-id "$wid" --pace 0.004 --out "$work/dds" --quiet \
  >"$work/world.out" 2>&1 &
world=$!
pids+=("$world")
for i in 1 2 3; do
  "$bin/agent/swarm-agent" --id "$i" --domain "$domain" --world-id "$wid" --log-dir "$work/logs" >/dev/null 2>&1 &
  pids+=($!)
done
"$bin/tests/integration/swarm-spoof" --domain "$domain" --world-id "$wid" --agent 4 --inject-step 20 --rogue 2 \
  --timeout 100 >"$work/spoof.out" 2>&1 &
spoof=$!
pids+=("$spoof")
wait "$world"
rc=$?
wait "$spoof"
spoof_rc=$?
echo "swarm-world exit $rc, swarm-spoof exit $spoof_rc"
cat "$work/spoof.out"
((rc == 0)) || fail "swarm-world exited with $rc (see $work/dds/world.log)"
((spoof_rc == 0)) || fail "swarm-spoof exited with $spoof_rc"
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
left=$(pgrep -f -- "swarm-(agent|world|spoof) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind on domain $domain: $(ps -o pid=,args= -p $left | tr '\n' ';')"

"$sim" "$scenario" --out "$work/sim" --quiet || fail "swarm-sim failed"
for f in trajectories.csv metrics.csv events.csv links.csv radio.csv; do
  cmp "$work/dds/$f" "$work/sim/$f" || fail "$f differs from swarm-sim"
  echo "$f identical to swarm-sim"
done

python3 - "$work/dds/summary.json" "$work/dds/world.log" <<'EOF' || fail "rejections not as expected"
import json, re, sys, collections
rej = json.load(open(sys.argv[1]))["rejections"]
log = open(sys.argv[2]).read().splitlines()
print("rejections:", json.dumps(rej, sort_keys=True))
ok = True
# Injected once by the legit agent 4 at step 20: exact counts.
exact = {"share.wrong_step": 1, "share.bad_size": 1, "share.non_finite": 2, "share.duplicate": 1,
         # a map one float too long is over the mission's bound: refused before decoding
         "command.wrong_step": 1, "command.bad_turn": 1, "command.too_large": 1, "command.non_finite": 2,
         "command.duplicate": 1,
         "ready.unknown_id": 1, "ready.duplicate_id": 1, "ready.wrong_mission": 1}
for k, v in exact.items():
    if rej.get(k) != v:
        print(f"  {k}: expected {v}, got {rej.get(k)}"); ok = False
# From the rogue: at least one each (it writes 12 of each while the mission runs).
for k in ["share.unknown_id", "command.unknown_id", "share.foreign_participant",
          "command.foreign_participant", "ready.foreign_world"]:
    if rej.get(k, 0) < 1:
        print(f"  {k}: expected >= 1, got {rej.get(k)}"); ok = False
# Logged exactly once per kind, reason, claimed id and source participant.
pat = re.compile(r"rejected (\w+) claiming agent (-?\d+) from participant (\w+): (\w+)")
seen = collections.Counter(m.groups() for m in map(pat.search, log) if m)
for key, n in seen.items():
    if n != 1:
        print(f"  logged {n} times: {key}"); ok = False
by_reason = collections.Counter((kind, reason, agent) for kind, agent, _, reason in seen)
expect_logged = [(k.split(".")[0], k.split(".")[1], a) for k, a in
                 [("share.wrong_step", "4"), ("share.bad_size", "4"), ("share.non_finite", "4"),
                  ("share.duplicate", "4"), ("command.bad_turn", "4"), ("command.non_finite", "4"),
                  ("share.unknown_id", "99"), ("share.foreign_participant", "2"), ("ready.unknown_id", "99"),
                  ("ready.duplicate_id", "2"), ("ready.wrong_mission", "2"), ("ready.foreign_world", "2")]]
for key in expect_logged:
    if by_reason[key] != 1:
        print(f"  {key}: logged {by_reason[key]} times, expected once"); ok = False
# Every counted reason was logged (refusals before decoding name no sender).
undecoded = {m.groups() for m in map(re.compile(r"refused a (\w+) before decoding it: (\w+)").search, log) if m}
for k in rej:
    kind, reason = k.split(".", 1)
    if not any(kd == kind and r == reason for kd, r, _ in by_reason) and (kind, reason) not in undecoded:
        print(f"  {k} counted but never logged"); ok = False
sys.exit(0 if ok else 1)
EOF
echo "PASS"
