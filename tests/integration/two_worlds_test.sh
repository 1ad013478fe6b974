#!/usr/bin/env bash
# Two missions on one DDS domain at the same time: world A (the scenario, seed 1) and
# world B (the same scenario, seed 2: another mission, so its 4 agents are agents of a
# different mission_hash for A), each with its own agents (--world-id). Each mission's
# step topics live in their own DDS partition (docs/DDS.md, "Isolation"), so neither
# world nor any agent sees the other mission's READYs or step samples at all: no
# rejection, no warning about another world, and each produces exactly what swarm-sim
# does for its seed. Nothing is left behind.
#
#   two_worlds_test.sh BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR
set -u
(($# == 5)) || { echo "usage: $0 BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
bin=$1 sim=$2 scenario=$3 domain=$4 work=$5
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

declare -A world_pid
for w in A B; do
  seed=1
  [[ $w == B ]] && seed=2
  wid="two-worlds-$w-$$-$(date +%s%N)"
  "$bin/world/swarm-world" "$scenario" --seed "$seed" --domain "$domain" --world-id "$wid" --pace 0.003 \
    --out "$work/$w" --quiet >"$work/world-$w.out" 2>&1 &
  world_pid[$w]=$!
  pids+=($!)
  for i in 1 2 3 4; do
    "$bin/agent/swarm-agent" --id "$i" --domain "$domain" --world-id "$wid" --log-dir "$work/logs-$w" \
      >/dev/null 2>&1 &
    pids+=($!)
  done
done
for w in A B; do
  wait "${world_pid[$w]}"
  rc=$?
  echo "world $w exit $rc"
  ((rc == 0)) || fail "world $w exited with $rc (see $work/$w/world.log)"
done
for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
left=$(pgrep -f -- "swarm-(agent|world) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind on domain $domain: $(ps -o pid=,args= -p $left | tr '\n' ';')"

for w in A B; do
  seed=1
  [[ $w == B ]] && seed=2
  "$sim" "$scenario" --seed "$seed" --out "$work/sim-$w" --quiet || fail "swarm-sim failed"
  for f in trajectories.csv metrics.csv events.csv links.csv radio.csv; do
    cmp "$work/$w/$f" "$work/sim-$w/$f" || fail "world $w: $f differs from swarm-sim"
  done
  echo "world $w: trajectories/metrics/events identical to swarm-sim seed $seed"
done

python3 - "$work" <<'EOF' || fail "cross-mission traffic seen"
import glob, json, sys
ok = True
for w in "AB":
    rej = json.load(open(f"{sys.argv[1]}/{w}/summary.json"))["rejections"]
    print(f"world {w} rejections:", json.dumps(rej, sort_keys=True))
    if rej:
        print(f"  world {w}: rejections, expected none"); ok = False
    for log in [f"{sys.argv[1]}/{w}/world.log"] + glob.glob(f"{sys.argv[1]}/logs-{w}/*.log"):
        for line in open(log):
            if "another world" in line or "foreign" in line or "rejected" in line or "ignoring" in line:
                print(f"  {log}: {line.rstrip()}"); ok = False
    for stats in glob.glob(f"{sys.argv[1]}/logs-{w}/*.stats.json"):
        r = json.load(open(stats))["rejections"]
        if r:
            print(f"  {stats}: rejections {r}"); ok = False
sys.exit(0 if ok else 1)
EOF
echo "PASS"
