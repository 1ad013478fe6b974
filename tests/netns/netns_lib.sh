# netns_lib.sh: Linux network namespaces for the cross-host tests (sourced, bash).
#
# Topology made by nl_setup: one "bridge" namespace holding a Linux bridge br0, and one
# namespace per node (world, agents, discovery server), each with a veth pair: eth0
# inside the node's namespace, its peer v<node> enslaved to br0. Addresses come from a
# private /24 chosen by the caller; nothing is connected to the host's namespaces, so
# all traffic (unicast and multicast) stays on br0. nl_cleanup (installed as an EXIT,
# INT and TERM trap) kills every process still running in these namespaces and
# deletes them, which also deletes the veths and the bridge.
#
#   source netns_lib.sh
#   nl_require                          # exit 77 (ctest SKIP) with a reason if impossible
#   nl_setup 10.213.5 w 1 2 3 4         # prefix (first three octets) and node names
#   nl_exec w CMD...                    # run CMD in node w's namespace
#   nl_addr w                           # 10.213.5.<n> of node w
#   nl_link_down 2                      # cut node 2's cable (bridge side)

NL_SKIP=77
NL_TAG="sw$$"              # namespace names carry the test's PID
NL_BRIDGE_NS="${NL_TAG}-br"
declare -a NL_NODES=()
declare -A NL_ADDR=()
NL_PREFIX=""
NL_MADE=0

nl_skip() {
  echo "SKIP: $*"
  exit "$NL_SKIP"
}

# Skip (exit 77) unless this process can create namespaces and veth pairs.
nl_require() {
  [[ $(uname -s) == Linux ]] || nl_skip "needs Linux network namespaces"
  command -v ip >/dev/null 2>&1 || nl_skip "the ip command (iproute2) is not installed"
  [[ $(id -u) == 0 ]] || nl_skip "needs root to create network namespaces (ip netns add); run ctest as root"
  local probe="${NL_TAG}-probe"
  if ! ip netns add "$probe" 2>/dev/null; then
    nl_skip "ip netns add is not permitted here (container without CAP_SYS_ADMIN?)"
  fi
  if ! ip -n "$probe" link add p0 type veth peer name p1 2>/dev/null; then
    ip netns del "$probe" 2>/dev/null
    nl_skip "cannot create veth pairs (no veth kernel module?)"
  fi
  if ! ip -n "$probe" link add b0 type bridge 2>/dev/null; then
    ip netns del "$probe" 2>/dev/null
    nl_skip "cannot create a Linux bridge (no bridge kernel module?)"
  fi
  ip netns del "$probe"
  # Namespaces of an earlier run of these tests that was killed (e.g. a ctest timeout
  # sends SIGKILL, so its trap never ran): sw<PID>-* with a dead PID.
  local ns pid
  for ns in $(ip netns list | awk '{print $1}' | grep -E '^sw[0-9]+-(br|w|ds|h|[0-9]+|probe)$'); do
    pid=${ns#sw}
    pid=${pid%%-*}
    kill -0 "$pid" 2>/dev/null && continue
    local p
    p=$(ip netns pids "$ns" 2>/dev/null)
    [[ -n $p ]] && kill -KILL $p 2>/dev/null
    ip netns del "$ns" 2>/dev/null && echo "   removed stale namespace $ns"
  done
}

nl_ns() { echo "${NL_TAG}-$1"; }

nl_addr() { echo "${NL_ADDR[$1]}"; }

# nl_setup PREFIX NODE...: the bridge namespace and one namespace per node.
nl_setup() {
  NL_PREFIX=$1
  shift
  trap nl_cleanup EXIT
  trap 'exit 130' INT
  trap 'exit 143' TERM
  NL_MADE=1
  ip netns add "$NL_BRIDGE_NS" || return 1
  ip -n "$NL_BRIDGE_NS" link set lo up
  ip -n "$NL_BRIDGE_NS" link add br0 type bridge || return 1
  ip -n "$NL_BRIDGE_NS" link set br0 up
  local host=10 node ns
  for node in "$@"; do
    ns=$(nl_ns "$node")
    ip netns add "$ns" || return 1
    NL_NODES+=("$node")
    ip -n "$ns" link set lo up
    ip -n "$NL_BRIDGE_NS" link add "v$node" type veth peer name eth0 netns "$ns" || return 1
    ip -n "$NL_BRIDGE_NS" link set "v$node" master br0
    ip -n "$NL_BRIDGE_NS" link set "v$node" up
    NL_ADDR[$node]="$NL_PREFIX.$host"
    ip -n "$ns" addr add "$NL_PREFIX.$host/24" dev eth0
    ip -n "$ns" link set eth0 up
    # Multicast (SIMPLE discovery) goes out on eth0; no default route exists, so
    # nothing can leave the /24.
    ip -n "$ns" route add 224.0.0.0/4 dev eth0
    host=$((host + 1))
  done
}

nl_exec() {
  local node=$1
  shift
  ip netns exec "$(nl_ns "$node")" "$@"
}

nl_link_down() { ip -n "$NL_BRIDGE_NS" link set "v$1" down; }

# Block IP multicast in and out of every node namespace (no SIMPLE discovery).
nl_block_multicast() {
  local node ns
  command -v iptables >/dev/null 2>&1 || return 1
  for node in "${NL_NODES[@]}"; do
    ns=$(nl_ns "$node")
    ip netns exec "$ns" iptables -A OUTPUT -d 224.0.0.0/4 -j DROP || return 1
    ip netns exec "$ns" iptables -A INPUT -d 224.0.0.0/4 -j DROP || return 1
  done
}

# The profile file FILE with an <interfaceWhiteList> of ADDRESS... in place of the
# commented example (marker SWARM_INTERFACE_ALLOW_LIST), written to OUT.
nl_allow_list_xml() {  # FILE OUT ADDRESS...
  local in=$1 out=$2
  shift 2
  awk -v addrs="$*" '
    /SWARM_INTERFACE_ALLOW_LIST/ {
      n = split(addrs, a, " ")
      print "        <interfaceWhiteList>"
      for (i = 1; i <= n; i++) print "          <address>" a[i] "</address>"
      print "        </interfaceWhiteList>"
      skip = 1
      next
    }
    skip && /-->/ { skip = 0; next }
    !skip { print }
  ' "$in" >"$out"
  grep -q "<interfaceWhiteList>" "$out"
}

nl_cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  ((NL_MADE)) || return "$rc"
  local node ns pids t
  for node in "${NL_NODES[@]}"; do
    ns=$(nl_ns "$node")
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [[ -n $pids ]] && kill -TERM $pids 2>/dev/null
  done
  for ((t = 0; t < 30; t++)); do
    pids=""
    for node in "${NL_NODES[@]}"; do pids+=$(ip netns pids "$(nl_ns "$node")" 2>/dev/null); done
    [[ -z $pids ]] && break
    sleep 0.1
  done
  for node in "${NL_NODES[@]}"; do
    ns=$(nl_ns "$node")
    pids=$(ip netns pids "$ns" 2>/dev/null)
    [[ -n $pids ]] && kill -KILL $pids 2>/dev/null
    ip netns del "$ns" 2>/dev/null
  done
  ip netns del "$NL_BRIDGE_NS" 2>/dev/null
  NL_MADE=0
  # Nothing of ours may remain.
  if ip netns list | grep -q "^${NL_TAG}-"; then
    echo "netns_lib: namespaces left behind: $(ip netns list | grep "^${NL_TAG}-" | tr '\n' ' ')" >&2
    ((rc == 0)) && rc=1
  fi
  exit "$rc"
}

# nl_spawn NODE LOG CMD...: start CMD in NODE's namespace in the background, output to
# LOG; its PID in NL_PID.
nl_spawn() {
  local node=$1 log=$2
  shift 2
  ip netns exec "$(nl_ns "$node")" "$@" >"$log" 2>&1 &
  NL_PID=$!
}

# nl_reap SECONDS PID...: wait up to SECONDS for the PIDs to exit, then SIGTERM (and
# SIGKILL 3 s later) the ones still running. Returns the number that had to be ended.
nl_reap() {
  local secs=$1 t p left=0
  shift
  for ((t = 0; t <= secs * 10; t++)); do
    left=0
    for p in "$@"; do kill -0 "$p" 2>/dev/null && left=$((left + 1)); done
    ((left == 0 || t == secs * 10)) && break
    sleep 0.1
  done
  if ((left)); then
    for p in "$@"; do kill -TERM "$p" 2>/dev/null; done
    for ((t = 0; t < 30; t++)); do
      kill -0 "$@" 2>/dev/null || break
      sleep 0.1
    done
    for p in "$@"; do kill -KILL "$p" 2>/dev/null; done
  fi
  for p in "$@"; do wait "$p" 2>/dev/null; done
  return "$left"
}

# nl_wait_for SECONDS FILE EXTENDED-REGEX
nl_wait_for() {
  local t
  for ((t = 0; t < $1 * 20; t++)); do
    grep -Eq -- "$3" "$2" 2>/dev/null && return 0
    sleep 0.05
  done
  return 1
}
