#!/usr/bin/env bash
# Faults (DESIGN.md sec. 3), Scenario 1: agent 2 is killed with SIGKILL mid-mission; the
# world marks it LOST after runtime.lost_after missed steps and the mission goes on;
# agent 2 restarted with the same id announces READY and REJOINs, flies commanded steps
# again, and its map re-converges: the deviation (35) in metrics.csv falls back under
# max(0.01, deviation before the kill + 0.005) and the average uncertainty falls back
# to its value at the rejoin within REJOIN_BOUND steps (default 150; measured: 1 and
# ~40 steps). The mission still completes (exit 0), and no
# process of the test is left behind.
#
#   rejoin_test.sh BIN_DIR SCENARIO DOMAIN WORKDIR
set -u
(($# == 4)) || { echo "usage: $0 BIN_DIR SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
bin=$1 scenario=$2 domain=$3 work=$4
bound=${REJOIN_BOUND:-150}
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

wid="rejoin-test-$$-$(date +%s%N)"
# Paced at 10 ms a step (Scenario 1 takes ~12 s), so there is time to kill and restart.
"$bin/world/swarm-world" "$scenario" --domain "$domain" --world-id "$wid" --pace 0.01 --out "$work/run" --quiet \
  --set runtime.step_timeout_s=0.3 --set runtime.lost_after=3 >"$work/world.out" 2>&1 &
world=$!
pids+=("$world")
for i in 1 2 3 4; do
  "$bin/agent/swarm-agent" --id "$i" --domain "$domain" --world-id "$wid" --log-dir "$work/logs" >/dev/null 2>&1 &
  pids+=($!)
  [[ $i == 2 ]] && victim=$!
done
wait_for 30 "$work/run/world.log" "all 4 agents READY" || fail "handshake did not complete"
sleep 2
kill -KILL "$victim"
# world.log, not events.csv: the CSVs are buffered until the run ends.
wait_for 20 "$work/run/world.log" "agent 2 lost" || fail "agent 2 was not reported LOST"
# Restarted over UDP only: after a SIGKILL, Fast DDS 2.9 can leave the dead process's
# shared-memory port a zombie that the new process (same participant id, same port)
# reopens while the world keeps writing to the old segment, so the new agent would never
# get the mission (Fast-DDS#2811, #5053, fixed upstream by #4728; seen here ~1 run in 5).
# A UDP-only participant offers no shared-memory locator, so the world uses UDP to it.
udp_qos=$(dirname "${SWARM_QOS_FILE:-$bin/swarm_qos.xml}")/profiles/udp.xml
[[ -f $udp_qos ]] || udp_qos=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/common/dds/profiles/udp.xml
SWARM_QOS_FILE=$udp_qos "$bin/agent/swarm-agent" --id 2 --domain "$domain" --world-id "$wid" --log-dir "$work/logs2" \
  >/dev/null 2>&1 &
pids+=($!)
wait_for 20 "$work/run/world.log" "agent 2 rejoin" || fail "agent 2 did not REJOIN"
wait "$world"
rc=$?
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
left=$(pgrep -f -- "swarm-(agent|world) .*--world-id $wid( |\$)" || true)
[[ -z $left ]] || fail "processes left behind: $(ps -o pid=,args= -p $left | tr '\n' ';')"
((rc == 0)) || fail "swarm-world exited with $rc, expected 0 (mission complete)"
grep -q '"status": "complete"' "$work/run/summary.json" || fail "summary.json does not say complete"
grep -E ',(lost|rejoin),' "$work/run/events.csv"
lost_step=$(awk -F, '$3 == "lost" && $4 == 2 {print $1; exit}' "$work/run/events.csv")
rejoin_step=$(awk -F, '$3 == "rejoin" && $4 == 2 {print $1; exit}' "$work/run/events.csv")
[[ -n $lost_step ]] || fail "no lost event of agent 2 in events.csv"
[[ -n $rejoin_step ]] || fail "no rejoin event of agent 2 in events.csv"
# The rejoined agent flew again: trajectory rows of agent 2 after the rejoin step.
after=$(awk -F, -v s="$rejoin_step" 'NR > 1 && $1 > s && $3 == 2 && $10 != "a"' "$work/run/trajectories.csv" | wc -l)
((after > 0)) || fail "no commanded step of agent 2 after the rejoin at step $rejoin_step"
# Re-convergence. Deviation before the kill = 3 steps before LOST (before the first
# missed step). With R_c = 4000 m the team is fully connected and fusion makes the maps
# equal again at once (deviation 0 the step after the rejoin); the fresh prior of the
# rejoined agent raises the fused uncertainty instead, so also: avg_uncertainty falls
# back to its value before the rejoin within the same bound.
python3 - "$work/run/metrics.csv" "$lost_step" "$rejoin_step" "$bound" <<'EOF' || fail "no re-convergence"
import csv, sys
rows = {int(r["step"]): r for r in csv.DictReader(open(sys.argv[1]))}
lost, rejoin, bound = int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
dev = lambda k: float(rows[k]["deviation"])
unc = lambda k: float(rows[k]["avg_uncertainty"])
after = [k for k in sorted(rows) if k > rejoin]
limit = max(0.01, dev(max(0, lost - 3)) + 0.005)
back = next((k for k in after if dev(k) < limit), None)
u0 = unc(rejoin)
u_back = next((k for k in after if unc(k) <= u0), None)
print(f"deviation before the kill {dev(max(0, lost - 3)):.4g}, right after the rejoin {dev(after[0]):.4g}, "
      f"max over the next {bound} steps {max(dev(k) for k in after[:bound]):.4g}; limit {limit:.4g} reached "
      f"{back - rejoin if back else 'never'} steps after the rejoin (bound {bound})")
print(f"avg_uncertainty at the rejoin {u0:.4f}, after it {unc(after[0]):.4f} (fresh prior), back to {u0:.4f} "
      f"{u_back - rejoin if u_back else 'never'} steps after the rejoin (bound {bound})")
ok = back is not None and back - rejoin <= bound and u_back is not None and u_back - rejoin <= bound
sys.exit(0 if ok else 1)
EOF
echo "PASS (lost at step $lost_step, rejoined at step $rejoin_step, $after commanded steps after it)"
