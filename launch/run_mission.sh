#!/usr/bin/env bash
# run_mission.sh: start one distributed mission on this host: swarm-world plus one
# swarm-agent process per UAV, all on one DDS domain. `swarm run` calls this.
#
#   run_mission.sh SCENARIO [options]
#
#   SCENARIO        a scenario file, or the name of one in launch/scenarios/ (scenario2)
#   --agents N      team size (passed to the world as --set team.size=N); default: the
#                   scenario's team.size. One agent process is started per id 1..N.
#                   A scenario with team.placement 'table' (fixed start poses) needs
#                   N = the table's length: add --set team.placement=random otherwise.
#   --domain D      DDS domain id 0..232 (default $SWARM_DOMAIN_ID, else 42)
#   --secure DIR    DDS Security with the credentials of `swarm keys DIR --agents N`:
#                   the world uses DIR/world, agent i DIR/agent-<i> (docs/DEPLOYMENT.md)
#   --discovery M   simple (SIMPLE, multicast), peers (the world is every other
#                   participant's only initial peer, loopback, no multicast) or server
#                   (the world is the discovery server, loopback); default
#                   $SWARM_DISCOVERY, else simple, or peers above 64 agents
#                   (docs/DEPLOYMENT.md "Discovery")
#   --wait-observers N  the world waits (up to 60 s) for N swarm/ground_truth readers
#                   before step 0 (observers started alongside miss no step)
#   --out, -o DIR   run folder (default runs/<name>-seed<seed>-<time>)
#   --seed S        override the scenario's seed
#   --set KEY=VALUE override a config key, e.g. --set sensor.p_detect=0.7 (repeatable)
#   --realtime      pace steps at time.dt_s of wall clock (runtime.realtime=true)
#   --pace S        start a step every S seconds of wall clock (0: as fast as possible)
#   --quiet, -q     no progress line, no summary table, no messages but errors, from
#                   this script and every process it starts
#   --force         write into a non-empty --out folder (refused otherwise)
#   --help, -h      this help
#
# Environment: SWARM_WORLD_ID names the world (default: a fresh id per run; swarm run
# --view sets it so that its swarm-view follows this mission and no other).
# Binaries: $SWARM_BIN_DIR (default: build/ of this checkout), at DIR/swarm-world or
# DIR/world/swarm-world, and DIR/swarm-agent or DIR/agent/swarm-agent.
#
# The world runs in its own process group, the agents together in another one. SIGINT
# and SIGTERM are forwarded once to every child; the world still writes the run folder.
# When the world exits the agents get a few seconds to see DONE, then the agents' group
# is terminated, so no process is left behind. Exit code: the world's (0 complete,
# 1 failure, 2 bad input, 3 step limit, 130 interrupted, 128 + N killed by signal N: then
# summary.json says status "crashed", see launch/tools/finish_crashed.py). Agent logs:
# DIR/agent-<id>.log.
set -u

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin_dir=${SWARM_BIN_DIR:-$here/../build}
cli_prog=${SWARM_PROG:-run_mission}  # "swarm run" when called by launch/swarm
# shellcheck source=launch/cli.sh
source "$here/cli.sh"
prog=$cli_prog

usage() {
  sed -n '2,/^set -u$/p' "${BASH_SOURCE[0]}" | sed '$d' | sed 's/^# \{0,1\}//'
}

find_bin() {  # name subdir
  local d
  for d in "$bin_dir" "$bin_dir/$2"; do
    if [[ -x $d/$1 ]]; then
      echo "$d/$1"
      return 0
    fi
  done
  echo "$prog: error: $1 not found in $bin_dir or $bin_dir/$2 (build the project or set SWARM_BIN_DIR)" >&2
  return 1
}

# The host limits a mission needs (docs/DEPLOYMENT.md "Limits"), checked before any
# process starts, so that a mission that cannot run names the limit instead of timing out
# in its handshake. The per-process figures are measured (docs/PERFORMANCE.md
# "Discovery and start-up": 8 threads, 21-23 open files, 1-4.4 MB of /dev/shm per
# process at 50x50 up to N = 128) with a margin.
check_limits() {  # TEAM DOMAIN DISCOVERY
  local n=$1 d=$2 procs=$(($1 + 2))  # the world, the agents, one observer
  # Participant p of a domain on a host listens at 7400 + 250 d + 10 + 2p and + 11.
  local top=$((7400 + 250 * d + 11 + 2 * (procs - 1)))
  if ((top > 65535)); then
    echo "$prog: error: $procs participants on domain $d need UDP ports up to $top (7400 + 250 x domain + 11 + 2 x participant), past 65535: use --domain $(((65535 - 7400 - 11 - 2 * (procs - 1)) / 250)) or lower (docs/DEPLOYMENT.md \"Limits\")" >&2
    return 1
  fi
  if ((procs > 120)) && ! ((quiet)); then
    echo "$prog: note: $procs participants on domain $d use ports up to $top, inside domain $((d + 1))'s range: run no mission on domain $((d + 1)) on this host meanwhile (docs/DEPLOYMENT.md \"Limits\")" >&2
  fi
  local need_fd=$((64 + procs)) soft hard
  soft=$(ulimit -Sn) hard=$(ulimit -Hn)
  if [[ $soft != unlimited ]] && ((soft < need_fd)); then
    if [[ $hard == unlimited ]] || ((hard >= need_fd)); then
      ulimit -Sn "$need_fd"
    else
      echo "$prog: error: ulimit -n is $soft (hard limit $hard): a process of a $n-agent mission may open $need_fd files; raise the hard limit (nofile in /etc/security/limits.conf, LimitNOFILE= of a systemd unit, ulimit -n as root; docs/DEPLOYMENT.md \"Limits\")" >&2
      return 1
    fi
  fi
  # Threads count against ulimit -u per user (not enforced for root).
  local need_thr=$((procs * 16))
  soft=$(ulimit -Su) hard=$(ulimit -Hu)
  if ((EUID != 0)) && [[ $soft != unlimited ]] && ((soft < need_thr)); then
    if [[ $hard == unlimited ]] || ((hard >= need_thr)); then
      ulimit -Su "$need_thr"
    else
      echo "$prog: error: ulimit -u is $soft (hard limit $hard): $procs processes of 8-16 threads need $need_thr; raise nproc (/etc/security/limits.conf; docs/DEPLOYMENT.md \"Limits\")" >&2
      return 1
    fi
  fi
  local avail_kb need_kb=$((procs * 6144))
  avail_kb=$(df -Pk /dev/shm 2>/dev/null | awk 'NR == 2 {print $4}')
  if [[ $avail_kb =~ ^[0-9]+$ ]] && ((avail_kb < need_kb)); then
    echo "$prog: error: /dev/shm has $((avail_kb / 1024)) MB free; $procs processes need about $((need_kb / 1024)) MB of Fast DDS shared-memory segments: remove the segments of dead processes (fastdds shm clean) or enlarge it (mount -o remount,size=1G /dev/shm; docs/DEPLOYMENT.md \"Limits\")" >&2
    return 1
  fi
  return 0
}

parse_run_options "$@"
((opt_view == 0)) || cli_die "--view is an option of swarm run (launch/swarm starts swarm-view beside this script)"
if ((opt_help)); then
  usage
  exit 0
fi
scenario=$opt_scenario
out=$opt_out
engine_options
world_opts=("${cli_engine_opts[@]}")
domain_opts=()
[[ -n $opt_domain ]] && domain_opts=(--domain "$opt_domain")
# --secure goes with the domain: every process checks its own credentials before DDS starts.
[[ -n $opt_secure ]] && domain_opts+=(--secure "$opt_secure")
observer_opts=()
[[ -n $opt_wait_observers ]] && observer_opts=(--wait-observers "$opt_wait_observers")
quiet=$opt_quiet
# Every process started from here (and a swarm-view beside) uses it.
explicit_discovery=${opt_discovery:-${SWARM_DISCOVERY:-}}
export SWARM_DISCOVERY
SWARM_DISCOVERY=$(run_discovery)

world_bin=$(find_bin swarm-world world) || exit 1
agent_bin=$(find_bin swarm-agent agent) || exit 1

# The resolved team size and run folder (this also validates the config and overrides).
out_opts=()
[[ -n $out ]] && out_opts=(--out "$out")
plan=$("$world_bin" "$scenario" "${world_opts[@]}" "${out_opts[@]}" "${domain_opts[@]}" --print-plan) || exit $?
team=$(awk '$1 == "team_size" {print $2}' <<<"$plan")
out=$(awk '$1 == "run_dir" {sub(/^run_dir /, ""); print}' <<<"$plan")
[[ $team =~ ^[0-9]+$ && -n $out ]] || { echo "$prog: error: unexpected answer from swarm-world --print-plan: $plan" >&2; exit 1; }
# (run_discovery without the value exported above: that one stood for "not chosen")
if [[ -z $explicit_discovery && $(SWARM_DISCOVERY="" run_discovery "$team") != "$SWARM_DISCOVERY" ]]; then
  SWARM_DISCOVERY=$(SWARM_DISCOVERY="" run_discovery "$team")
  ((quiet)) || echo "$prog: $team agents: --discovery $SWARM_DISCOVERY (SIMPLE starts slowly above $cli_auto_peers_above on one host; an observer then sees only the world's topics; --discovery simple keeps SIMPLE)" >&2
fi
check_limits "$team" "${opt_domain:-${SWARM_DOMAIN_ID:-42}}" "$SWARM_DISCOVERY" || exit 1
if [[ -n $opt_secure ]]; then
  for ((i = 1; i <= team; i++)); do
    [[ -d $opt_secure/agent-$i ]] || {
      echo "$prog: error: --secure $opt_secure has no credentials for agent-$i (the team has $team): run swarm keys $opt_secure --agents $team" >&2
      exit 2
    }
  done
fi
mkdir -p "$out" || exit 1
# --print-plan refused a non-empty folder (unless --force); from here on this script and
# the agents write into it before the world starts, so the world itself gets --force.

# The agents accept only this world's mission, and the world only their step messages,
# so another mission on the same domain (a parallel test run) cannot interfere.
# A world id is 1..64 of [A-Za-z0-9._-] (it names the mission's DDS partition).
world_id="${SWARM_WORLD_ID:-}"
[[ -n $world_id ]] || world_id="run-$(hostname | tr -c 'A-Za-z0-9._\n-' _ | cut -c1-24)-$$-$(date +%s%N)"

set -m  # every background job in its own process group
# -q: the world's log lines (also in DIR/world.log) go to DIR/world.stderr, shown on failure
world_err=/dev/stderr
((quiet)) && world_err=$out/world.stderr
# The world's handshake wait grows with the team (discovery of N agents on one host,
# docs/PERFORMANCE.md "Discovery and start-up"): 60 s up to 60 agents, then 1 s per agent;
# $SWARM_WAIT_TIMEOUT sets it.
world_wait=${SWARM_WAIT_TIMEOUT:-$((team > 60 ? team : 60))}
"$world_bin" "$scenario" "${world_opts[@]}" --force --out "$out" "${domain_opts[@]}" "${observer_opts[@]}" --world-id "$world_id" \
  --wait-timeout "$world_wait" \
  2>"$world_err" &
world_pid=$!

# All agents in one process group, watched by a subshell that reports every agent
# that exits with an error while the mission runs.
(
  set +m
  shutting=0
  trap 'shutting=1' TERM INT
  declare -A ids=() restarts=()
  # Under DDS Security an agent whose authentication with the world never completes
  # (Fast DDS 2.9, docs/DEPLOYMENT.md "DDS Security") sees no mission: it gives up after
  # a shorter --wait-timeout and is started again (a new participant authenticates
  # afresh), at most 3 times, while the world still waits.
  agent_wait=()
  [[ -n $opt_secure ]] && agent_wait=(--wait-timeout 20)
  start_agent() {  # id
    "$agent_bin" --id "$1" "${domain_opts[@]}" --world-id "$world_id" --log-dir "$out" "${agent_wait[@]}" \
      >/dev/null 2>>"$out/agent-$1.stderr" &
    ids[$!]=$1
  }
  for ((i = 1; i <= team; i++)); do
    # Simultaneous secure starts make that failure likelier: stagger them.
    [[ -n $opt_secure ]] && sleep 0.15
    start_agent "$i"
  done
  while ((${#ids[@]})); do
    wait -n -p done_pid
    rc=$?
    [[ -n ${done_pid:-} && -n ${ids[$done_pid]:-} ]] || continue  # interrupted by a trapped signal
    i=${ids[$done_pid]}
    unset "ids[$done_pid]"
    if [[ -n $opt_secure ]] && ((rc == 1 && !shutting && ${restarts[$i]:-0} < 3)) && kill -0 "$world_pid" 2>/dev/null &&
      [[ $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1])).get("steps", -1))' \
        "$out/agent-$i.stats.json" 2>/dev/null) == 0 ]]; then
      restarts[$i]=$((${restarts[$i]:-0} + 1))
      ((quiet)) || echo "$prog: agent $i saw no mission (DDS Security authentication not completed): restart ${restarts[$i]} of 3" >&2
      start_agent "$i"
      continue
    fi
    if ((rc != 0)) && ! ((shutting && (rc == 130 || rc == 143))); then
      echo "$prog: error: agent $i (pid $done_pid) exited with code $rc; last log lines ($out/agent-$i.log):" >&2
      tail -n 5 "$out/agent-$i.log" "$out/agent-$i.stderr" 2>/dev/null | sed 's/^/    /' >&2
    fi
    [[ -s $out/agent-$i.stderr ]] || rm -f "$out/agent-$i.stderr"
  done
) &
agents_pgid=$!

forward() {  # signal
  trap '' INT TERM  # forward once
  ((quiet)) || echo "$prog: $1: stopping the world and the agents" >&2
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
  *)
    if ((world_rc > 128)); then
      echo "$prog: error: swarm-world was killed by signal $((world_rc - 128)) (log: $out/world.log)" >&2
    else
      echo "$prog: error: swarm-world exited with code $world_rc (log: $out/world.log)" >&2
    fi
    ((quiet)) && tail -n 5 "$out/world.stderr" 2>/dev/null | sed 's/^/    /' >&2
    ;;
esac
# A world that died left summary.json at status "running": close the folder (rows up to
# its last checkpoint, status "crashed" with the exit status or signal).
if [[ -f $out/summary.json ]] && ! /usr/bin/python3 "$here/tools/finish_crashed.py" "$out" "$world_rc"; then
  echo "$prog: error: could not close the run folder $out" >&2
fi
# the same lines are in world.log: keep the copy only when the world failed
((quiet)) && [[ $world_rc == 0 || $world_rc == 3 || $world_rc == 130 ]] && rm -f "$out/world.stderr"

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
