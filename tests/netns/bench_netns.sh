#!/usr/bin/env bash
# Steps/s of a distributed mission on one host (shared memory) beside the same mission
# across network namespaces (UDP over veth + bridge), measured in the same run.
#
#   bench_netns.sh [BIN_DIR] [SCENARIO] [REPEATS]     (root; defaults: build/, Scenario 1, 3)
#
# Three set-ups, each REPEATS times, interleaved, median of summary.json steps_per_s:
#   shm        world + 4 agents in one namespace, swarm_qos.xml (builtin transports:
#              shared memory for data, UDP multicast on the namespace's veth for discovery)
#   udp-1ns    the same namespace, profiles/udp.xml (UDPv4 only, through the kernel)
#   udp-5ns    world and each agent in its own namespace, profiles/udp.xml, via the bridge
# Traffic stays in the namespaces the script creates (netns_lib.sh). Prints a table and
# a Markdown row for docs/PERFORMANCE.md.
set -u
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=${1:-$root/build}
scenario=${2:-$root/launch/scenarios/scenario1.yaml}
repeats=${3:-3}
domain=120
# shellcheck source=netns_lib.sh
source "$here/netns_lib.sh"
nl_require
for b in "$bin/world/swarm-world" "$bin/agent/swarm-agent"; do [[ -x $b ]] || { echo "$b not built" >&2; exit 1; }; done

work=$(mktemp -d /tmp/bench_netns.XXXXXX)
nl_setup 10.213.20 h w 1 2 3 4 || { echo "cannot set up the namespaces" >&2; exit 1; }
udp_xml=$work/udp.xml
nl_allow_list_xml "$root/common/dds/profiles/udp.xml" "$udp_xml" \
  "$(nl_addr h)" "$(nl_addr w)" "$(nl_addr 1)" "$(nl_addr 2)" "$(nl_addr 3)" "$(nl_addr 4)"

run() {  # setup out: prints steps/s
  local setup=$1 out=$2 qos wn i pids=() an
  case $setup in
    shm) qos=$root/common/dds/swarm_qos.xml ;;
    *) qos=$udp_xml ;;
  esac
  wn=w
  [[ $setup == udp-5ns ]] || wn=h
  nl_spawn "$wn" "$out.world.out" env SWARM_QOS_FILE="$qos" "$bin/world/swarm-world" "$scenario" --seed 1 \
    --domain "$domain" --out "$out" --quiet --wait-timeout 30
  local world=$NL_PID
  for i in 1 2 3 4; do
    an=$i
    [[ $setup == udp-5ns ]] || an=h
    nl_spawn "$an" "$out.agent-$i.out" env SWARM_QOS_FILE="$qos" "$bin/agent/swarm-agent" --id "$i" \
      --domain "$domain" --wait-timeout 40
    pids+=("$NL_PID")
  done
  wait "$world"
  local rc=$?
  nl_reap 5 "${pids[@]}"
  if [[ $rc != 0 && $rc != 3 ]]; then
    echo "nan"
    return
  fi
  grep -o '"steps_per_s": *[0-9.]*' "$out/summary.json" | awk '{print $2}'
}

setups=(shm udp-1ns udp-5ns)
declare -A results=()
for ((r = 1; r <= repeats; r++)); do
  for s in "${setups[@]}"; do
    v=$(run "$s" "$work/$s-$r")
    results[$s]+="$v "
    printf '%-8s run %d: %s steps/s\n' "$s" "$r" "$v"
  done
done
median() { tr ' ' '\n' | grep -v '^$' | sort -g | awk '{a[NR]=$1} END{if (NR==0) print "nan"; else if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
echo
printf '%-10s %s\n' setup "median steps/s (of $repeats)"
declare -A med=()
for s in "${setups[@]}"; do
  med[$s]=$(median <<<"${results[$s]}")
  printf '%-10s %.0f\n' "$s" "${med[$s]}"
done
rev=$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)
printf '\n| %s | %s | %.0f | %.0f | %.0f | %s |\n' "$(date -u +%Y-%m-%d)" "$(basename "$scenario" .yaml), seed 1" \
  "${med[shm]}" "${med[udp-1ns]}" "${med[udp-5ns]}" "$rev"
rm -rf "$work"
