#!/usr/bin/env bash
# DDS Security (docs/DEPLOYMENT.md "DDS Security"): credentials from launch/keys.sh, a
# Scenario 1 mission with --secure, and what an outsider or a wrong credential gets.
#
#   secure_test.sh CASE BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR
#
# CASE
#   equivalence  run_mission.sh --secure == swarm-sim byte for byte, no rejection
#   intruder     a participant without credentials reads every swarm topic and writes on
#                every one during a secure mission: it receives no sample, the world and
#                the agents count no rejection (nothing it wrote arrived), files == swarm-sim.
#                Control: an observer-credential probe in the same mission receives
#                samples of every topic.
#   agent2       a participant holding agent 2's credentials: its reader of agent 3's
#                sensor, and its writers of the mission, readings, the relay and ground
#                truth are refused by the access control; its own topics (agent 2's sensor,
#                the relay, the mission, status) are allowed and receive samples; the
#                DONE it writes as the world is refused by every agent
#                (status.foreign_participant), its shares / commands claiming agent 3 by the
#                world (foreign_participant); files == swarm-sim
#   view         swarm-view --secure (observer credentials) follows a secure mission from its
#                first step to DONE with the maps; a swarm-view without credentials on the
#                same domain sees no mission; files == swarm-sim (both views only read)
#   credentials  expired, not-yet-valid and wrongly signed certificates, wrongly signed
#                permissions, a missing key and a subject that does not match the grant:
#                each refused with exit 2 and a message naming the file; an expired
#                certificate handed to Fast DDS without our check is refused by Fast DDS
set -u
(($# == 6)) || { echo "usage: $0 CASE BIN_DIR SWARM_SIM SCENARIO DOMAIN WORKDIR" >&2; exit 2; }
case_=$1 bin=$2 sim=$3 scenario=$4 domain=$5 work=$6
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$here/../..
rm -rf "$work"
mkdir -p "$work"
# shellcheck source=lib.sh
source "$here/lib.sh"
spoof=$bin/tests/integration/swarm-spoof
keys=$work/keys
"$root/launch/keys.sh" "$keys" --agents 4 2>/dev/null || fail "keys.sh failed"

# secure_mission WID [PROBE ARGS]...: world + agents 1..4 with --secure (paced, so the
# probes act during the mission), started 0.15 s apart as run_mission.sh --secure does
# (docs/DEPLOYMENT.md, pitfalls), then one probe per PROBE ARGS word list separated by
# "--"; waits for every process, then compares with swarm-sim.
run_secure_mission() {
  local wid=$1
  shift
  "$bin/world/swarm-world" "$scenario" --domain "$domain" --world-id "$wid" --secure "$keys" --pace 0.004 \
    --out "$work/dds" --quiet >"$work/world.out" 2>&1 &
  local world=$!
  pids+=("$world")
  local i
  for i in 1 2 3 4; do
    sleep 0.15
    secure_agent "$i" "$wid" &
    pids+=($!)
  done
  local args=()
  while (($#)); do
    if [[ $1 == -- ]]; then
      sleep 0.15
      probe "${args[@]}"
      args=()
    else
      args+=("$1")
    fi
    shift
  done
  ((${#args[@]})) && { sleep 0.15; probe "${args[@]}"; }
  wait "$world"
  world_rc=$?
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null; done
  ((world_rc == 0)) || { cat "$work/world.out"; fail "swarm-world exited with $world_rc (see $work/dds/world.log)"; }
  "$sim" "$scenario" --out "$work/sim" --quiet || fail "swarm-sim failed"
  "$here/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the secure run differs from swarm-sim"
}

# secure_mission WID [PROBE ARGS]...: run_secure_mission, once more when a probe with
# credentials never heard the world's mission (TRANSIENT_LOCAL, readable with any of the
# test's credentials): its authentication with the world did not complete, the Fast DDS
# 2.9 case secure_agent restarts agents for (docs/DEPLOYMENT.md "DDS Security"). A
# permission fault fails both runs alike.
secure_mission() {
  local try name word credentialed unheard
  for try in 1 2; do
    run_secure_mission "$@"
    unheard=()
    name="" credentialed=0
    for word in "${@:2}" --; do
      if [[ $word == -- ]]; then
        ((credentialed)) && [[ $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["received"].get("swarm/mission", 0))' \
          "$work/probe-$name.json" 2>/dev/null) == 0 ]] && unheard+=("$name")
        name="" credentialed=0
      elif [[ -z $name ]]; then
        name=$word
      elif [[ $word == --secure ]]; then
        credentialed=1
      fi
    done
    ((${#unheard[@]} == 0)) && return 0
    ((try == 2)) && return 0  # the checks that follow name what the probe missed
    echo "probe(s) ${unheard[*]} never heard the world (authentication not completed): the mission once more" >&2
    rm -rf "${work:?}/dds" "$work/sim" "$work/logs" "$work"/probe-*
    pids=()
  done
}

# secure_agent ID WID: swarm-agent --secure, started again (at most 3 times) when it exits 1
# without a mission while the world waits, as run_mission.sh --secure does (a Fast DDS
# 2.9 authentication that never completes; docs/DEPLOYMENT.md "DDS Security").
secure_agent() {
  local try rc
  for try in 0 1 2 3; do
    "$bin/agent/swarm-agent" --id "$1" --domain "$domain" --world-id "$2" --secure "$keys" --log-dir "$work/logs" \
      --wait-timeout 20 --quiet >/dev/null 2>&1
    rc=$?
    ((rc == 1)) && [[ $(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["steps"])' \
      "$work/logs/agent-$1.stats.json" 2>/dev/null) == 0 ]] || return "$rc"
    echo "agent $1 saw no mission (authentication not completed): restart $((try + 1)) of 3" >&2
  done
  return "$rc"
}

# probe NAME CREDENTIAL_ARGS...: a swarm-spoof --probe for the whole mission (~5 s of steps),
# also when an agent's authentication never completed and secure_agent restarted it after
# its 20 s wait: the mission then starts ~21 s late (a 9 s probe missed it, CI 2026-12-18).
probe() {
  local name=$1
  shift
  "$spoof" --domain "$domain" --world-id "$wid" --agents 4 --probe 32 --report "$work/probe-$name.json" "$@" \
    >"$work/probe-$name.out" 2>&1 &
  pids+=($!)
}

# check_rejections STATS_DIR WORLD_KEYS AGENT_KEYS: the rejection reasons (each counted > 0)
# in summary.json and in every agent's stats file
check_rejections() {
  python3 - "$work/dds/summary.json" "$1" "$2" "$3" <<'EOF' || fail "rejections not as expected"
import json, sys, glob
world = json.load(open(sys.argv[1]))["rejections"]
want_world, want_agent = set(json.loads(sys.argv[3])), set(json.loads(sys.argv[4]))
print("world rejections:", json.dumps(world, sort_keys=True))
ok = set(world) == want_world and all(v > 0 for v in world.values())
files = sorted(glob.glob(sys.argv[2] + "/agent-*.stats.json"))
ok &= len(files) == 4
for f in files:
    s = json.load(open(f))
    print(f"agent {s['agent']} exit {s['exit_code']} rejections:", json.dumps(s["rejections"], sort_keys=True))
    ok &= s["exit_code"] == 0 and set(s["rejections"]) == want_agent and all(v > 0 for v in s["rejections"].values())
sys.exit(0 if ok else 1)
EOF
}

case $case_ in
  equivalence)
    SWARM_BIN_DIR=$bin "$root/launch/run_mission.sh" "$scenario" --domain "$domain" --secure "$keys" --out "$work/dds" \
      --quiet
    rc=$?
    ((rc == 0)) || fail "run_mission.sh --secure exited with $rc (see $work/dds/world.log)"
    grep -q "DDS Security on" "$work/dds/world.log" || fail "world.log does not say DDS Security is on"
    "$sim" "$scenario" --out "$work/sim" --quiet || fail "swarm-sim failed"
    "$here/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the secure run differs from swarm-sim"
    check_rejections "$work/dds" '[]' '[]'
    ;;
  intruder)
    wid="secure-intruder-$$"
    secure_mission "$wid" none -- observer --secure "$keys" --as observer
    python3 - "$work/probe-none.json" "$work/probe-observer.json" <<'EOF' || fail "the probes saw what they should not (or the control saw nothing)"
import json, sys
none, obs = (json.load(open(f)) for f in sys.argv[1:3])
print("without credentials, received:", json.dumps(none["received"], sort_keys=True))
print("without credentials, written:  ", json.dumps(none["written"], sort_keys=True))
print("observer (control), received:  ", json.dumps(obs["received"], sort_keys=True))
ok = len(none["received"]) == 10 and all(v == 0 for v in none["received"].values())
ok &= len(none["written"]) == 10 and all(v > 0 for v in none["written"].values())  # it did try
ok &= len(obs["received"]) == 10 and all(v > 0 for v in obs["received"].values())
ok &= not any(v for k, v in obs["created"].items() if k.startswith("writer"))  # an observer only reads
sys.exit(0 if ok else 1)
EOF
    check_rejections "$work/logs" '[]' '[]'
    ;;
  agent2)
    wid="secure-agent2-$$"
    secure_mission "$wid" agent2 --secure "$keys" --as agent-2 --claim 3
    python3 - "$work/probe-agent2.json" <<'EOF' || fail "agent 2's credentials allowed more (or less) than its permissions"
import json, sys
p = json.load(open(sys.argv[1]))
c, got = p["created"], p["received"]
print("created:", json.dumps(c, sort_keys=True))
print("received:", json.dumps(got, sort_keys=True))
allowed = {"reader swarm/mission", "reader swarm/status", "reader swarm/uav/2/sensor",
           "reader swarm/relay", "writer swarm/status", "writer swarm/share", "writer swarm/command"}
ok = len(c) == 20 and {k for k, v in c.items() if v} == allowed
for t in ("swarm/mission", "swarm/status", "swarm/uav/2/sensor", "swarm/relay"):
    ok &= got.get(t, 0) > 0
ok &= "swarm/uav/3/sensor" not in got
sys.exit(0 if ok else 1)
EOF
    check_rejections "$work/logs" '["share.foreign_participant", "command.foreign_participant"]' '["status.foreign_participant"]'
    ;;
  view)
    # start_view NAME ARGS...: a swarm-view on the domain, its address in $work/NAME.url.json
    start_view() {
      local name=$1
      shift
      "$bin/view/swarm-view" --domain "$domain" --port 0 --url-file "$work/$name.url.json" --quiet "$@" \
        >"$work/$name.out" 2>&1 &
      pids+=($!)
      eval "${name}_pid=$!"
      for ((t = 0; t < 100; t++)); do
        [[ -f $work/$name.url.json ]] && return 0
        sleep 0.1
      done
      fail "$name: swarm-view did not start serving (see $work/$name.out)"
    }
    start_view secure_view --secure "$keys"
    start_view plain_view
    # The world waits for one reader of the ground truth: only the secure view can match.
    SWARM_BIN_DIR=$bin "$root/launch/run_mission.sh" "$scenario" --domain "$domain" --secure "$keys" --out "$work/dds" \
      --pace 0.002 --wait-observers 1 --quiet
    rc=$?
    ((rc == 0)) || fail "run_mission.sh --secure exited with $rc (see $work/dds/world.log)"
    grep -q "observer(s) matched" "$work/dds/world.log" || fail "the world did not see the secure view"
    for v in secure_view plain_view; do
      python3 - "$work/$v.url.json" "$work/$v.json" <<'EOF' || fail "$v: no answer from its server"
import json, sys, urllib.request
base = json.load(open(sys.argv[1]))["url"].rstrip("/")
info = json.load(urllib.request.urlopen(base + "/api/info", timeout=5))
grid = None
if info["last"] >= 0:
    grid = json.load(urllib.request.urlopen(f"{base}/api/step?k={info['last']}&uav=2&layer=uncertainty", timeout=5))
json.dump({"info": info, "step": grid}, open(sys.argv[2], "w"))
EOF
    done
    python3 - "$work/secure_view.json" "$work/plain_view.json" "$work/dds/summary.json" <<'EOF' || fail "the views saw other than expected"
import json, sys
secure, plain, summary = (json.load(open(f)) for f in sys.argv[1:4])
last = summary["steps"] - 1
s = secure["info"]
print(f"secure view: steps {s['steps']} ({s['first']}..{s['last']}), done {s['done']}, maps from {s['maps_from']}; "
      f"mission's last step {last}")
print(f"plain view: steps {plain['info']['steps']}, source {plain['info']['source']!r}")
ok = s["done"] and s["first"] == 0 and s["last"] == last and s["team_size"] == 4 and s["maps_from"] >= 0
ok &= secure["step"] is not None and secure["step"].get("grid") is not None
ok &= plain["info"]["steps"] == 0 and plain["info"]["last"] == -1 and "waiting" in plain["info"]["source"]
sys.exit(0 if ok else 1)
EOF
    for v in secure_view plain_view; do
      pid_var=${v}_pid
      kill -TERM "${!pid_var}"
      wait "${!pid_var}"
      rc=$?
      ((rc == 130)) || fail "$v stopped with exit code $rc, expected 130 (see $work/$v.out)"
    done
    "$sim" "$scenario" --out "$work/sim" --quiet || fail "swarm-sim failed"
    "$here/../compare_runs.sh" "$work/dds" "$work/sim" || fail "the observed secure run differs from swarm-sim"
    # the view checks its credentials like every process: a wrong one is exit 2 naming the file
    out=$("$bin/view/swarm-view" --domain "$domain" --port 0 --secure "$work/nowhere" 2>&1)
    rc=$?
    echo "view with a missing credentials folder: exit $rc: $out"
    ((rc == 2)) && [[ $out == *"$work/nowhere"* ]] || fail "swarm-view --secure with no credentials: exit $rc"
    ;;
  credentials)
    agent=$bin/agent/swarm-agent
    # expect_refused LABEL FILE_NAMED WORDS KEYS_DIR: swarm-agent --id 2 exits 2 naming the file
    expect_refused() {
      local out rc
      out=$("$agent" --id 2 --domain "$domain" --secure "$4" --wait-timeout 2 2>&1)
      rc=$?
      echo "$1: exit $rc: $out"
      ((rc == 2)) || fail "$1: exit $rc, expected 2"
      [[ $out == *"$2"* ]] || fail "$1: the message does not name $2"
      [[ $out == *"$3"* ]] || fail "$1: the message does not say '$3'"
    }
    other=$work/other
    "$root/launch/keys.sh" "$other" --agents 4 2>/dev/null || fail "keys.sh (other CAs) failed"
    mk() { rm -rf "${work:?}/$1" && cp -r "$keys" "$work/$1"; }
    mk expired
    "$root/launch/keys.sh" "$work/expired" --agents 4 --only agent-2 --not-before 20200101000000Z \
      --not-after 20210101000000Z 2>/dev/null || fail "keys.sh --only failed"
    expect_refused expired "$work/expired/agent-2/cert.pem" "expired on" "$work/expired"
    mk future
    "$root/launch/keys.sh" "$work/future" --agents 4 --only agent-2 --not-before 20400101000000Z \
      --not-after 20410101000000Z 2>/dev/null || fail "keys.sh --only failed"
    expect_refused not-yet-valid "$work/future/agent-2/cert.pem" "not valid before" "$work/future"
    mk foreign_cert
    cp "$other/agent-2/cert.pem" "$other/agent-2/key.pem" "$work/foreign_cert/agent-2/"
    expect_refused wrongly-signed-certificate "$work/foreign_cert/agent-2/cert.pem" "not signed by the identity CA" \
      "$work/foreign_cert"
    mk foreign_perm
    cp "$other/agent-2/permissions.p7s" "$work/foreign_perm/agent-2/"
    expect_refused wrongly-signed-permissions "$work/foreign_perm/agent-2/permissions.p7s" "does not verify" \
      "$work/foreign_perm"
    mk foreign_gov
    cp "$other/governance.p7s" "$work/foreign_gov/"
    expect_refused wrongly-signed-governance "$work/foreign_gov/governance.p7s" "does not verify" "$work/foreign_gov"
    mk swapped
    cp "$keys/agent-3/permissions.p7s" "$work/swapped/agent-2/"
    expect_refused subject-mismatch "$work/swapped/agent-2/permissions.p7s" "CN=agent-2,O=swarmsearch" "$work/swapped"
    mk nokey
    rm "$work/nokey/agent-2/key.pem"
    expect_refused missing-key "$work/nokey/agent-2/key.pem" "missing" "$work/nokey"
    mk tampered
    sed -i 's/swarm\/uav\/2\/sensor/swarm\/uav\/3\/sensor/' "$work/tampered/agent-2/permissions.p7s"
    expect_refused tampered-permissions "$work/tampered/agent-2/permissions.p7s" "does not verify" "$work/tampered"
    # Fast DDS itself refuses an expired certificate (a process that skips our check).
    out=$("$spoof" --domain "$domain" --world-id x --probe 1 --secure "$work/expired" --as agent-2 --unchecked 2>&1)
    rc=$?
    echo "unchecked expired certificate: exit $rc: $(tail -n 1 <<<"$out")"
    ((rc == 1)) && [[ $out == *"Fast DDS refused the credentials $work/expired/agent-2/cert.pem"* ]] ||
      fail "Fast DDS accepted an expired certificate (exit $rc)"
    # and the valid set passes the same check (the test can tell good from bad)
    "$bin/world/swarm-world" "$scenario" --domain "$domain" --secure "$keys" --check || fail "valid credentials refused"
    ;;
  *) fail "unknown case $case_" ;;
esac
left=$(pgrep -f -- "swarm-(agent|world|spoof|view) .*--domain $domain( |\$)" || true)
[[ -z $left ]] || fail "processes left behind on domain $domain: $(ps -o pid=,args= -p $left | tr '\n' ';')"
echo PASS
