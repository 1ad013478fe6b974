#!/usr/bin/env bash
# run_mission.sh: start one distributed mission on this host: swarm-world plus one
# swarm-agent process per UAV, all on one DDS domain. `swarm run` calls this.
#
#   run_mission.sh SCENARIO [--agents N] [--domain D] [--realtime] [--out DIR]
#                           [--seed S] [--set KEY=VALUE]... [--quiet]
#
#   --agents N   team size (passed to the world as --set team.size=N); default: the
#                scenario's team.size. One agent process is started per id 1..N.
#   --domain D   DDS domain id 0..232 (default $SWARM_DOMAIN_ID, else 42)
#
# Binaries: $SWARM_BIN_DIR (default: build/ of this checkout), at DIR/swarm-world or
# DIR/world/swarm-world, and DIR/swarm-agent or DIR/agent/swarm-agent.
#
# The world runs in its own process group, the agents together in another one. SIGINT
# and SIGTERM are forwarded once to every child; the world still writes the run folder.
# When the world exits the agents get a few seconds to see DONE, then the agents' group
# is terminated, so no process is left behind. Exit code: the world's (0 complete,
# 1 failure, 2 bad input, 3 step limit, 130 interrupted). Agent logs: DIR/agent-<id>.log.
set -u

prog=run_mission
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin_dir=${SWARM_BIN_DIR:-$here/../build}

usage() {
  sed -n '2,20p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}
die() {
  echo "$prog: $*" >&2
  exit 2
}

find_bin() {  # name subdir
  local d
  for d in "$bin_dir" "$bin_dir/$2"; do
    if [[ -x $d/$1 ]]; then
      echo "$d/$1"
      return 0
    fi
  done
  echo "$prog: $1 not found in $bin_dir or $bin_dir/$2 (build the project or set SWARM_BIN_DIR)" >&2
  return 1
}

scenario=""
agents=""
domain=""
out=""
world_opts=()
while (($#)); do
  case $1 in
    -h | --help) usage; exit 0 ;;
    --agents) (($# >= 2)) || die "--agents needs a value"; agents=$2; shift 2 ;;
    --agents=*) agents=${1#*=}; shift ;;
    --domain) (($# >= 2)) || die "--domain needs a value"; domain=$2; shift 2 ;;
    --domain=*) domain=${1#*=}; shift ;;
    --out | -o) (($# >= 2)) || die "--out needs a value"; out=$2; shift 2 ;;
    --out=*) out=${1#*=}; shift ;;
    --seed) (($# >= 2)) || die "--seed needs a value"; world_opts+=(--seed "$2"); shift 2 ;;
    --seed=*) world_opts+=(--seed "${1#*=}"); shift ;;
    --set) (($# >= 2)) || die "--set needs KEY=VALUE"; world_opts+=(--set "$2"); shift 2 ;;
    --set=*) world_opts+=(--set "${1#*=}"); shift ;;
    --realtime) world_opts+=(--realtime); shift ;;
    --quiet | -q) world_opts+=(--quiet); shift ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) [[ -z $scenario ]] || die "more than one scenario given: $scenario, $1"; scenario=$1; shift ;;
  esac
done
[[ -n $scenario ]] || die "no scenario given (see --help)"
if [[ -n $agents ]]; then
  [[ $agents =~ ^[1-9][0-9]*$ ]] || die "--agents $agents: expected a positive integer"
  world_opts+=(--set "team.size=$agents")
fi
domain_opts=()
if [[ -n $domain ]]; then
  [[ $domain =~ ^[0-9]+$ ]] && ((domain <= 232)) || die "--domain $domain: domain ids are 0..232"
  domain_opts=(--domain "$domain")
fi

world_bin=$(find_bin swarm-world world) || exit 1
agent_bin=$(find_bin swarm-agent agent) || exit 1

# The resolved team size and run folder (this also validates the config and overrides).
out_opts=()
[[ -n $out ]] && out_opts=(--out "$out")
plan=$("$world_bin" "$scenario" "${world_opts[@]}" "${out_opts[@]}" --print-plan) || exit $?
team=$(awk '$1 == "team_size" {print $2}' <<<"$plan")
out=$(awk '$1 == "run_dir" {sub(/^run_dir /, ""); print}' <<<"$plan")
[[ $team =~ ^[0-9]+$ && -n $out ]] || { echo "$prog: unexpected answer from swarm-world --print-plan: $plan" >&2; exit 1; }
mkdir -p "$out" || exit 1

# The agents accept only this world's mission, and the world only their step messages,
# so another mission on the same domain (a parallel test run) cannot interfere.
world_id="run-$(hostname)-$$-$(date +%s%N)"

set -m  # every background job in its own process group
"$world_bin" "$scenario" "${world_opts[@]}" --out "$out" "${domain_opts[@]}" --world-id "$world_id" &
world_pid=$!

# All agents in one process group, watched by a subshell that reports every agent
# that exits with an error while the mission runs.
(
  set +m
  shutting=0
  trap 'shutting=1' TERM INT
  declare -A ids=()
  for ((i = 1; i <= team; i++)); do
    "$agent_bin" --id "$i" "${domain_opts[@]}" --world-id "$world_id" --log-dir "$out" >/dev/null 2>"$out/agent-$i.stderr" &
    ids[$!]=$i
  done
  while ((${#ids[@]})); do
    wait -n -p done_pid
    rc=$?
    [[ -n ${done_pid:-} && -n ${ids[$done_pid]:-} ]] || continue  # interrupted by a trapped signal
    i=${ids[$done_pid]}
    unset "ids[$done_pid]"
    if ((rc != 0)) && ! ((shutting && (rc == 130 || rc == 143))); then
      echo "$prog: agent $i (pid $done_pid) exited with code $rc; last log lines ($out/agent-$i.log):" >&2
      tail -n 5 "$out/agent-$i.log" "$out/agent-$i.stderr" 2>/dev/null | sed 's/^/    /' >&2
    fi
    [[ -s $out/agent-$i.stderr ]] || rm -f "$out/agent-$i.stderr"
  done
) &
agents_pgid=$!

forward() {  # signal
  trap '' INT TERM  # forward once
  echo "$prog: $1: stopping the world and the agents" >&2
  kill -s "$1" "$world_pid" 2>/dev/null
  kill -s "$1" -- "-$agents_pgid" 2>/dev/null
}
trap 'forward INT' INT
trap 'forward TERM' TERM

world_rc=0
while :; do
  wait "$world_pid"
  world_rc=$?
  kill -0 "$world_pid" 2>/dev/null || break  # still running: wait was interrupted by a signal
done
case $world_rc in
  0 | 3 | 130) ;;
  *) echo "$prog: swarm-world exited with code $world_rc (log: $out/world.log)" >&2 ;;
esac

# The agents exit by themselves on DONE; give them a moment, then end their group.
for ((t = 0; t < 50; t++)); do
  kill -0 -- "-$agents_pgid" 2>/dev/null || break
  sleep 0.1
done
if kill -0 -- "-$agents_pgid" 2>/dev/null; then
  kill -s TERM -- "-$agents_pgid" 2>/dev/null
  for ((t = 0; t < 30; t++)); do
    kill -0 -- "-$agents_pgid" 2>/dev/null || break
    sleep 0.1
  done
  kill -s KILL -- "-$agents_pgid" 2>/dev/null
fi
wait "$agents_pgid" 2>/dev/null
exit "$world_rc"
