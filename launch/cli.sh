# launch/cli.sh: the options `swarm sim`, `swarm run` and launch/run_mission.sh share,
# parsed in one place. Sourced (not run) by launch/swarm and launch/run_mission.sh.
#
# Messages: "PROG: error: ..." for errors (exit 2, like argparse), "PROG: ..." otherwise,
# where PROG is $cli_prog (e.g. "swarm run", "run_mission").

cli_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli_scenarios=$cli_root/launch/scenarios
cli_prog=${cli_prog:-swarm}
# The discovery swarm run and run_mission.sh use unless --discovery or $SWARM_DISCOVERY
# says otherwise (docs/DEPLOYMENT.md "Discovery", measured in docs/PERFORMANCE.md
# "Discovery and start-up"): the executables' own default, so that observers and DDS
# tools of one's own see every topic.
cli_default_discovery=simple
# Above this many agents a run without --discovery / $SWARM_DISCOVERY uses peers: SIMPLE on
# one host then starts slowly (every participant discovers every other) and, past ~100
# participants of a domain, leaves some without a port (docs/DEPLOYMENT.md "Discovery").
cli_auto_peers_above=64

cli_die() {  # message...: exit 2 (bad input)
  echo "$cli_prog: error: $*" >&2
  exit 2
}
cli_say() {
  echo "$cli_prog: $*" >&2
}

# The scenario names: the *.yaml of launch/scenarios, without .yaml.
cli_scenario_names() {
  local f
  for f in "$cli_scenarios"/*.yaml; do
    [[ -e $f ]] && basename "$f" .yaml
  done
}

# resolve_scenario ARG: prints the scenario file. ARG is a file, or the name of one of
# launch/scenarios/*.yaml (scenario2 or scenario2.yaml). Unknown: lists the names, exit 2.
resolve_scenario() {
  local arg=$1
  if [[ -f $arg ]]; then
    echo "$arg"
    return 0
  fi
  if [[ $arg != */* ]]; then
    local name=${arg%.yaml}
    if [[ -f $cli_scenarios/$name.yaml ]]; then
      echo "$cli_scenarios/$name.yaml"
      return 0
    fi
  fi
  {
    echo "$cli_prog: error: no scenario file or scenario name '$arg'; the named scenarios (launch/scenarios/):"
    cli_scenario_names | sed 's/^/  /'
  } >&2
  exit 2
}

# parse_run_options ARGS...: sets
#   opt_scenario (resolved file), opt_agents, opt_domain, opt_secure, opt_discovery, opt_wait_observers, opt_out, opt_seed, opt_pace,
#   opt_realtime (0/1), opt_quiet (0/1), opt_force (0/1), opt_help (0/1), opt_sets (array of KEY=VALUE),
#   opt_view (0/1), opt_view_port (--view, --view-port: swarm run / swarm sim, docs/VIEW.md)
# Bad input: "PROG: error: ..." and exit 2.
parse_run_options() {
  opt_scenario="" opt_agents="" opt_domain="" opt_secure="" opt_discovery="" opt_wait_observers="" opt_out="" opt_seed="" opt_pace=""
  opt_realtime=0 opt_quiet=0 opt_force=0 opt_help=0 opt_view=0 opt_view_port=""
  opt_sets=()
  local scenario_arg=""
  while (($#)); do
    case $1 in
      -h | --help) opt_help=1; shift ;;
      --agents) (($# >= 2)) || cli_die "--agents needs a value"; opt_agents=$2; shift 2 ;;
      --agents=*) opt_agents=${1#*=}; shift ;;
      --domain) (($# >= 2)) || cli_die "--domain needs a value"; opt_domain=$2; shift 2 ;;
      --domain=*) opt_domain=${1#*=}; shift ;;
      --secure) (($# >= 2)) || cli_die "--secure needs a folder (made by swarm keys)"; opt_secure=$2; shift 2 ;;
      --secure=*) opt_secure=${1#*=}; shift ;;
      --discovery) (($# >= 2)) || cli_die "--discovery needs simple, peers or server"; opt_discovery=$2; shift 2 ;;
      --discovery=*) opt_discovery=${1#*=}; shift ;;
      --wait-observers) (($# >= 2)) || cli_die "--wait-observers needs a value"; opt_wait_observers=$2; shift 2 ;;
      --wait-observers=*) opt_wait_observers=${1#*=}; shift ;;
      --out | -o) (($# >= 2)) || cli_die "$1 needs a value"; opt_out=$2; shift 2 ;;
      --out=*) opt_out=${1#*=}; shift ;;
      -o?*) opt_out=${1#-o}; shift ;;
      --seed) (($# >= 2)) || cli_die "--seed needs a value"; opt_seed=$2; shift 2 ;;
      --seed=*) opt_seed=${1#*=}; shift ;;
      --set) (($# >= 2)) || cli_die "--set needs KEY=VALUE"; opt_sets+=("$2"); shift 2 ;;
      --set=*) opt_sets+=("${1#*=}"); shift ;;
      --pace) (($# >= 2)) || cli_die "--pace needs a value"; opt_pace=$2; shift 2 ;;
      --pace=*) opt_pace=${1#*=}; shift ;;
      --realtime) opt_realtime=1; shift ;;
      --no-recording) opt_sets+=("recording.enabled=false"); shift ;;
      --quiet | -q) opt_quiet=1; shift ;;
      --force) opt_force=1; shift ;;
      --view) opt_view=1; shift ;;
      --view-port) (($# >= 2)) || cli_die "--view-port needs a value"; opt_view_port=$2; opt_view=1; shift 2 ;;
      --view-port=*) opt_view_port=${1#*=}; opt_view=1; shift ;;
      -*) cli_die "unknown option '$1' (see $cli_prog --help)" ;;
      *)
        [[ -z $scenario_arg ]] || cli_die "more than one scenario given: '$scenario_arg', '$1'"
        scenario_arg=$1
        shift
        ;;
    esac
  done
  ((opt_help)) && return 0
  [[ -n $scenario_arg ]] || cli_die "no scenario given (a file or a name: $(cli_scenario_names | tr '\n' ' ')) (see $cli_prog --help)"
  opt_scenario=$(resolve_scenario "$scenario_arg") || exit 2
  local s
  for s in "${opt_sets[@]}"; do
    [[ $s == ?*=* ]] || cli_die "--set '$s': expected KEY=VALUE"
  done
  if [[ -n $opt_seed ]]; then
    [[ $opt_seed =~ ^[0-9]+$ ]] || cli_die "--seed '$opt_seed': expected a non-negative integer"
  fi
  if [[ -n $opt_pace ]]; then
    [[ $opt_pace =~ ^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$ ]] || cli_die "--pace '$opt_pace': expected seconds >= 0"
  fi
  if [[ -n $opt_domain ]]; then
    [[ $opt_domain =~ ^[0-9]+$ ]] && ((10#$opt_domain <= 232)) || cli_die "--domain '$opt_domain': DDS domain ids are 0..232"
  fi
  if [[ -n $opt_secure ]]; then
    [[ -d $opt_secure ]] || cli_die "--secure '$opt_secure': not a folder (make one with: swarm keys DIR --agents N)"
  fi
  if [[ -n $opt_discovery ]]; then
    [[ $opt_discovery == simple || $opt_discovery == peers || $opt_discovery == server ]] ||
      cli_die "--discovery '$opt_discovery': expected simple, peers or server (docs/DEPLOYMENT.md \"Discovery\")"
  fi
  if [[ -n $opt_view_port ]]; then
    [[ $opt_view_port =~ ^[0-9]+$ ]] && ((10#$opt_view_port <= 65535)) || cli_die "--view-port '$opt_view_port': expected a TCP port 0..65535"
  fi
  if [[ -n $opt_wait_observers ]]; then
    [[ $opt_wait_observers =~ ^[0-9]+$ ]] || cli_die "--wait-observers '$opt_wait_observers': expected a number of observers >= 0"
  fi
  if [[ -n $opt_agents ]]; then
    [[ $opt_agents =~ ^[1-9][0-9]*$ ]] || cli_die "--agents '$opt_agents': expected a positive integer"
    check_agents_placement
  fi
  return 0
}

# The discovery of a distributed run: --discovery, else $SWARM_DISCOVERY, else simple, or
# peers for a team above cli_auto_peers_above (run_discovery TEAM; without TEAM: simple).
run_discovery() {
  local chosen=${opt_discovery:-${SWARM_DISCOVERY:-}}
  if [[ -n $chosen ]]; then
    echo "$chosen"
  elif [[ -n ${1:-} ]] && (($1 > cli_auto_peers_above)); then
    echo peers
  else
    echo "$cli_default_discovery"
  fi
}

# --agents N against a fixed table of start poses (team.placement: table, the default):
# the table has its own length, so N != that length cannot work. Say what to do instead.
check_agents_placement() {
  local placement="" s answer table_len
  for s in "${opt_sets[@]}"; do
    [[ $s == team.placement=* ]] && placement=${s#team.placement=}
  done
  answer=$(/usr/bin/python3 - "$opt_scenario" <<'PY'
import sys
import yaml
try:
    with open(sys.argv[1], encoding="utf-8") as f:
        doc = yaml.safe_load(f) or {}
except (OSError, yaml.YAMLError) as e:
    print("? 0")  # swarm-sim reports the broken file itself
    sys.exit(0)
team = doc.get("team") or {}
print(team.get("placement") or "table", len(team.get("uavs") or []))
PY
) || return 0
  table_len=${answer#* }
  [[ -n $placement ]] || placement=${answer%% *}
  if [[ $placement == table ]] && ((opt_agents != table_len)); then
    cli_die "--agents $opt_agents: $opt_scenario places the team from a table of $table_len start poses" \
      "(team.placement: table), so it cannot have $opt_agents UAVs. Instead: add" \
      "--set team.placement=random (random start poses), or edit the team.uavs table" \
      "and team.size in a copy of the scenario."
  fi
  return 0
}

# The options of swarm-sim / swarm-world the parsed options stand for (not the scenario,
# not --out, not --domain): into the array cli_engine_opts.
engine_options() {
  cli_engine_opts=()
  [[ -n $opt_seed ]] && cli_engine_opts+=(--seed "$opt_seed")
  local s
  for s in "${opt_sets[@]}"; do
    cli_engine_opts+=(--set "$s")
  done
  [[ -n $opt_agents ]] && cli_engine_opts+=(--set "team.size=$opt_agents")
  ((opt_realtime)) && cli_engine_opts+=(--realtime)
  [[ -n $opt_pace ]] && cli_engine_opts+=(--pace "$opt_pace")
  ((opt_quiet)) && cli_engine_opts+=(--quiet)
  ((opt_force)) && cli_engine_opts+=(--force)
  return 0
}
