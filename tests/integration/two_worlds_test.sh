#!/usr/bin/env bash
# Two missions on one DDS domain at the same time: world A (the scenario, seed 1) and
# world B (the same scenario, seed 2: another mission, so its 4 agents are agents of a
# different mission_hash for A), each with its own agents (--world-id). Each world sees
# the other's READYs and step samples on the shared topics: it must refuse them (READY
# "ready.foreign_world", samples "*.foreign_world" / "*.foreign_participant"), log each
# reason and source once and count it, and still produce exactly what swarm-sim does for
# its seed. Nothing is left behind.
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
  for f in trajectories.csv metrics.csv events.csv; do
    cmp "$work/$w/$f" "$work/sim-$w/$f" || fail "world $w: $f differs from swarm-sim"
  done
  echo "world $w: trajectories/metrics/events identical to swarm-sim seed $seed"
done

python3 - "$work" <<'EOF' || fail "rejections not as expected"
import json, re, sys, collections
ok = True
pat = re.compile(r"rejected (\w+) claiming agent (-?\d+) from participant (\w+): (\w+)")
for w in "AB":
    rej = json.load(open(f"{sys.argv[1]}/{w}/summary.json"))["rejections"]
    print(f"world {w} rejections:", json.dumps(rej, sort_keys=True))
    # The other world's 4 agents announce READY on the shared status topic (TRANSIENT_LOCAL:
    # also those announced before this world started).
    if rej.get("ready.foreign_world", 0) < 1:
        print(f"  world {w}: no ready.foreign_world"); ok = False
    seen = collections.Counter(m.groups() for m in map(pat.search, open(f"{sys.argv[1]}/{w}/world.log")) if m)
    for key, n in seen.items():
        if n != 1:
            print(f"  world {w}: logged {n} times: {key}"); ok = False
    for k in rej:
        if k.split(".")[1] in ("foreign_world", "foreign_participant") and not any(
                kind == k.split(".")[0] and reason == k.split(".")[1] for kind, _, _, reason in seen):
            print(f"  world {w}: {k} counted but not logged"); ok = False
    bad = [k for k in rej if k.split(".")[1] not in ("foreign_world", "foreign_participant")]
    if bad:
        print(f"  world {w}: unexpected rejections {bad}"); ok = False
# While both ran, each world received the other's step samples on the shared topics.
total = sum(v for w in "AB" for k, v in json.load(open(f"{sys.argv[1]}/{w}/summary.json"))["rejections"].items()
            if k.split(".")[0] in ("share", "command"))
print("foreign step samples refused (both worlds):", total)
if total < 1:
    print("  the missions did not overlap: no foreign step sample seen"); ok = False
sys.exit(0 if ok else 1)
EOF
echo "PASS"
