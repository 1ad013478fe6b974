#!/usr/bin/env bash
# Equivalence test (DESIGN.md sec. 5): the distributed system (swarm-world + N
# swarm-agent processes over DDS, started by launch/run_mission.sh) and the embedded
# engine (swarm-sim) with the same seed must write byte-identical trajectories.csv,
# metrics.csv and events.csv. Also checks that no agent process is left behind.
#
#   equivalence_test.sh RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR SEED [--set K=V]...
#
# SWARM_BIN_DIR (for run_mission.sh) comes from the environment (ctest sets it).
set -u
(($# >= 6)) || { echo "usage: $0 RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR SEED [--set K=V]..." >&2; exit 2; }
run_mission=$1 sim=$2 scenario=$3 domain=$4 work=$5 seed=$6
shift 6
extra=("$@")

rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*" >&2
  exit 1
}

echo "== distributed: $run_mission $scenario --domain $domain --seed $seed ${extra[*]}"
start=$(date +%s.%N)
"$run_mission" "$scenario" --domain "$domain" --seed "$seed" --out "$work/dds" --quiet "${extra[@]}"
dds_rc=$?
end=$(date +%s.%N)
echo "   exit code $dds_rc, $(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.2f", b-a}') s wall"

echo "== embedded: $sim $scenario --seed $seed ${extra[*]}"
"$sim" "$scenario" --seed "$seed" --out "$work/sim" --quiet "${extra[@]}"
sim_rc=$?
echo "   exit code $sim_rc"

# No process may outlive the launcher.
left=$(pgrep -f -- "swarm-(agent|world) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind on domain $domain: $(ps -o pid=,args= -p $left | tr '\n' ';')"

[[ $dds_rc == 0 || $dds_rc == 3 ]] || fail "run_mission.sh exited with $dds_rc (see $work/dds/world.log)"
[[ $dds_rc == "$sim_rc" ]] || fail "exit codes differ: distributed $dds_rc, embedded $sim_rc"

"$(dirname "${BASH_SOURCE[0]}")/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the distributed run differs from swarm-sim"
# The world leaves before the agents (docs/DDS.md "Teardown"): every agent saw it go.
/usr/bin/python3 - "$work/dds" <<'PY' || fail "an agent left before the world (docs/DDS.md \"Teardown\")"
import glob, json, sys
files = sorted(glob.glob(f"{sys.argv[1]}/agent-*.stats.json"))
late = [f for f in files if json.load(open(f)).get("world_left_after_done_s") is None]
print(f"   {len(files) - len(late)} of {len(files)} agents left after the world")
sys.exit(1 if late or not files else 0)
PY
grep -h '"steps_per_s"\|"wall_time_s"' "$work/dds/summary.json" | sed 's/^ */   distributed /'
echo "PASS"
