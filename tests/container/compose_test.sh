#!/usr/bin/env bash
# Container test (DESIGN.md sec. 7): build docker/Dockerfile with podman and run a compose
# file made by launch/tools/compose.py with podman-compose (one world and
# $SWARM_TEST_AGENTS agent containers, default 8, on a user-defined bridge network, UDP
# only); the run folder written to the results volume must equal swarm-sim's for the same
# seed (trajectories, metrics, events). The committed docker/compose.yaml is the same
# tool's output for 4 agents (tests/tools/test_compose.py).
#
#   compose_test.sh SOURCE_DIR SWARM_SIM DOMAIN WORKDIR
#
# Installs what it needs when missing (apt-get: podman podman-compose runc debootstrap),
# writes /etc/containers/containers.conf with the settings of this kind of machine if
# the file does not exist (else uses its own copy through CONTAINERS_CONF), and builds
# the base image localhost/bookworm with debootstrap from the Debian mirror apt uses
# (cached: skipped when the image exists). No registry is contacted.
# Exit 77 (ctest SKIP) with the reason when this cannot work here (not root, apt-get
# or debootstrap impossible, podman cannot run containers).
#
# Environment: SWARM_SKIP_CONTAINER_TEST=1 skips it (exit 77);
#              SWARM_TEST_IMAGE (default localhost/swarmsearch:ctest-<hash of WORKDIR>),
#              SWARM_TEST_BUILD_JOBS (default 1: the machine's cores are shared),
#              SWARM_TEST_AGENTS (default 8).
set -u
(($# == 4)) || { echo "usage: $0 SOURCE_DIR SWARM_SIM DOMAIN WORKDIR" >&2; exit 2; }
src=$1 sim=$2 domain=$3 work=$4
# One image tag per work directory, so runs from different build trees at the same time
# never re-tag each other's image.
image=${SWARM_TEST_IMAGE:-localhost/swarmsearch:ctest-$(printf '%s' "$work" | md5sum | cut -c1-8)}
jobs=${SWARM_TEST_BUILD_JOBS:-1}
agents=${SWARM_TEST_AGENTS:-8}
base=localhost/bookworm
project="swarmct$$"
SKIP=77

skip() { echo "SKIP: $*"; exit "$SKIP"; }
fail() { echo "FAIL: $*" >&2; exit 1; }
t0=$(date +%s.%N)
since() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN{printf "%.1f", b-a}'; }
phase_t=$t0
phase() {  # name: prints the time of the previous phase
  echo "   ($(since "$phase_t") s)"
  phase_t=$(date +%s.%N)
  echo "== $*"
}

[[ -z ${SWARM_SKIP_CONTAINER_TEST:-} ]] || skip "SWARM_SKIP_CONTAINER_TEST is set (the image build takes minutes)"
[[ $(uname -s) == Linux ]] || skip "needs Linux"
[[ $(id -u) == 0 ]] || skip "needs root (rootful podman, apt-get, debootstrap); run ctest as root"
[[ -x $sim ]] || fail "$sim not built"
rm -rf "$work"
mkdir -p "$work"
echo "== tools"

# 1. Tools.
need=()
for pair in podman:podman podman-compose:podman-compose runc:runc debootstrap:debootstrap; do
  command -v "${pair%%:*}" >/dev/null 2>&1 || need+=("${pair#*:}")
done
if ((${#need[@]})); then
  command -v apt-get >/dev/null 2>&1 || skip "missing ${need[*]} and no apt-get to install them"
  echo "   apt-get install ${need[*]}"
  if ! DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}" >"$work/apt.log" 2>&1; then
    apt-get update >>"$work/apt.log" 2>&1 &&
      DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends "${need[@]}" >>"$work/apt.log" 2>&1 ||
      skip "cannot install ${need[*]} with apt-get (see $work/apt.log)"
  fi
fi

# 2. containers.conf: no CAP_SYS_RESOURCE, hybrid cgroups (docs/DEPLOYMENT.md).
conf_text='[containers]
default_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]
[engine]
runtime = "runc"
cgroup_manager = "cgroupfs"
events_logger = "file"'
if [[ ! -e /etc/containers/containers.conf ]]; then
  mkdir -p /etc/containers
  printf '%s\n' "$conf_text" >/etc/containers/containers.conf
  echo "   wrote /etc/containers/containers.conf"
elif ! grep -q '^ *runtime *= *"runc"' /etc/containers/containers.conf; then
  printf '%s\n' "$conf_text" >"$work/containers.conf"
  export CONTAINERS_CONF=$work/containers.conf
  echo "   /etc/containers/containers.conf has other settings: using $CONTAINERS_CONF for this test"
fi

# 3. Base image from the Debian mirror apt uses.
phase "base image $base"
if podman image exists "$base"; then
  echo "   cached"
else
  mirror=$( (
    cat /etc/apt/sources.list 2>/dev/null | awk '$1 == "deb" && $3 == "bookworm" {print $2}'
    for f in /etc/apt/sources.list.d/*.sources; do
      [[ -e $f ]] || continue
      awk 'BEGIN{RS=""} /Suites:[^\n]*bookworm([ \n]|$)/ && !/bookworm-security/ {
             if (match($0, /URIs: *[^ \n]+/)) { u = substr($0, RSTART, RLENGTH); sub(/URIs: */, "", u); print u } }' "$f"
    done
    cat /etc/apt/sources.list.d/*.list 2>/dev/null | awk '$1 == "deb" && $3 == "bookworm" {print $2}'
  ) | grep -m1 .)
  [[ -n $mirror ]] || skip "no Debian bookworm mirror found in /etc/apt/sources.list*"
  echo "   debootstrap --variant=minbase bookworm from $mirror"
  rootfs=$work/rootfs
  if ! debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >"$work/debootstrap.log" 2>&1; then
    tail -n 5 "$work/debootstrap.log"
    rm -rf "$rootfs"
    skip "debootstrap failed (see $work/debootstrap.log)"
  fi
  tar -C "$rootfs" -c . | podman import - "$base" >/dev/null || fail "podman import failed"
  rm -rf "$rootfs"
fi

# 4. The image.
phase "podman build -f docker/Dockerfile --build-arg BASE_IMAGE=$base -t $image (BUILD_JOBS=$jobs)"
(cd "$src" && nice podman build --build-arg BASE_IMAGE="$base" --build-arg BUILD_JOBS="$jobs" \
  -t "$image" -f docker/Dockerfile . >"$work/build.log" 2>&1) || {
  tail -n 20 "$work/build.log" >&2
  fail "podman build failed (see $work/build.log)"
}
# Images of earlier builds of docker/Dockerfile (label swarmsearch.stage) that no tag
# holds any more are removed by id; the newest build stage stays as the layer cache.
# (No global prune: other images on this machine are not ours.)
newest_build=$(podman images --filter label=swarmsearch.stage=build --format '{{.CreatedAt}}|{{.ID}}' | sort -r | head -n 1)
for id in $(podman images --filter label=swarmsearch.stage --filter dangling=true --format '{{.ID}}'); do
  [[ $id == "${newest_build#*|}" ]] || podman rmi "$id" >/dev/null 2>&1 || true
done
podman image inspect -f '{{.Id}} {{.Size}}' "$image" | awk '{printf "   image %.12s, %.0f MB\n", $1, $2 / 1e6}'

# 5. The compose file.
compose_file=$work/compose.yaml
python3 "$src/launch/tools/compose.py" --agents "$agents" --placement random --context "$src" --out "$compose_file" || fail "compose.py failed"
phase "podman-compose -p $project -f $compose_file up -d ($agents agents, domain $domain)"
results=$work/results
mkdir -p "$results"
chmod 0777 "$results"  # the image's user is uid 1000
compose() {
  (cd "$src" && SWARM_IMAGE="$image" SWARM_DOMAIN_ID="$domain" SWARM_RESULTS="$results" SWARM_RUN=run \
    SWARM_SEED=1 BASE_IMAGE="$base" podman-compose -p "$project" -f "$compose_file" "$@")
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  compose logs >"$work/compose-logs.txt" 2>&1
  compose down -v >"$work/down.log" 2>&1
  # Nothing of this project may remain.
  local left
  left=$(podman ps -a --filter "name=^${project}_" --format '{{.Names}}')
  if [[ -n $left ]]; then
    echo "containers left behind: $left" >&2
    podman rm -f $left >/dev/null 2>&1
    ((rc == 0)) && rc=1
  fi
  podman network rm "${project}_swarm" >/dev/null 2>&1
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
compose up -d >"$work/up.log" 2>&1 || { tail -n 20 "$work/up.log" >&2; fail "podman-compose up failed"; }
containers=("${project}_world_1")
for ((i = 1; i <= agents; i++)); do containers+=("${project}_agent${i}_1"); done
for c in "${containers[@]}"; do podman container exists "$c" || fail "container $c was not created (see $work/up.log)"; done
podman network inspect "${project}_swarm" --format '   network {{.Name}} {{range .Subnets}}{{.Subnet}}{{end}}' 2>/dev/null

# Wait for the world, then for the agents (they exit on DONE).
state() { podman inspect -f '{{.State.Status}} {{.State.ExitCode}}' "$1" 2>/dev/null; }
for ((t = 0; t < 1800; t++)); do
  [[ $(state "${containers[0]}") == exited* ]] && break
  sleep 0.2
done
read -r st world_rc <<<"$(state "${containers[0]}")"
[[ $st == exited ]] || fail "the world container did not finish within 6 minutes"
for ((t = 0; t < 100; t++)); do
  running=0
  for c in "${containers[@]:1}"; do [[ $(state "$c") == exited* ]] || running=1; done
  ((running == 0)) && break
  sleep 0.1
done
for c in "${containers[@]}"; do podman logs "$c" >"$work/$c.log" 2>&1; done
echo "   world exit code $world_rc; agents: $(for c in "${containers[@]:1}"; do state "$c" | awk '{printf "%s ", $2}'; done)"
grep -h '"steps_per_s"\|"wall_time_s"' "$results/run/summary.json" 2>/dev/null | sed 's/^ */   /'

phase "swarm-sim, same seed"
"$sim" "$src/launch/scenarios/scenario1.yaml" --seed 1 --set team.size="$agents" --set team.placement=random --out "$work/sim" --quiet
sim_rc=$?
[[ $world_rc == 0 || $world_rc == 3 ]] || { tail -n 20 "$work/${containers[0]}.log" >&2; fail "swarm-world exited $world_rc"; }
[[ $world_rc == "$sim_rc" ]] || fail "exit codes differ: containers $world_rc, swarm-sim $sim_rc"
for c in "${containers[@]:1}"; do
  [[ $(state "$c") == "exited 0" ]] || fail "$c: $(state "$c") (see $work/$c.log)"
done
"$(dirname "${BASH_SOURCE[0]}")/../compare_runs.sh" "$results/run" "$work/sim" || fail "the containers' run differs from swarm-sim"
echo "   ($(since "$phase_t") s)"
echo "PASS ($(since "$t0") s in all)"
