#!/usr/bin/env bash
# Benchmark of DDS Security (docs/PERFORMANCE.md "DDS Security"): steps/s and handshake
# time (mission published -> every agent READY: discovery, and with security the
# authentication and key exchange; above 20 s it includes a restarted agent, see
# run_mission.sh) of plain and --secure missions, alternating in one
# run, for N = 4 and 16 on 50 x 50 cells (Scenario 1, random placement, STEPS steps).
# Every figure is read from summary.json ("process" steps_per_s, handshake_s).
#
#   bench_secure.sh OUT.md [STEPS]     (env ROUNDS: alternations per N, default 3;
#                                       BENCH_DOMAIN, default 127; SWARM_BIN_DIR: build/)
set -u
(($# >= 1)) || { echo "usage: $0 OUT.md [STEPS]" >&2; exit 2; }
out=$1 steps=${2:-400}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$here/../..
export SWARM_BIN_DIR=${SWARM_BIN_DIR:-$root/build}
export SWARM_QOS_FILE=$root/common/dds/swarm_qos.xml
domain=${BENCH_DOMAIN:-127}
rounds=${ROUNDS:-3}
work=$(mktemp -d /tmp/bench_secure.XXXXXX)
trap 'rm -rf "$work"' EXIT
"$root/launch/keys.sh" "$work/keys" --agents 16 2>/dev/null || exit 1
mission() {  # plain|secure N OUT
  local sec=()
  [[ $1 == secure ]] && sec=(--secure "$work/keys")
  "$root/launch/run_mission.sh" "$root/launch/scenarios/scenario1.yaml" --domain "$domain" --out "$3" --quiet \
    --set team.placement=random --set "team.size=$2" --set "time.max_steps=$steps" \
    --set mission.stop_uncertainty=1e-9 "${sec[@]}" >/dev/null 2>&1
}
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
for n in 4 16; do
  for round in $(seq 1 "$rounds"); do
    for mode in plain secure; do
      mission "$mode" "$n" "$work/$mode-$n-$round"
      rc=$?
      ((rc == 0 || rc == 3)) || echo "N=$n round $round $mode: mission failed (exit $rc)" >&2
    done
  done
done
python3 - "$work" "$rounds" "$steps" "$load_before" "$(cut -d' ' -f1-3 /proc/loadavg)" >"$out" <<'PY'
import json, sys, statistics as st
w, rounds, steps, l0, l1 = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4], sys.argv[5]
def proc(mode, n, r):
    try:
        return json.load(open(f"{w}/{mode}-{n}-{r}/summary.json"))["process"]
    except (OSError, KeyError, ValueError):
        return None
print(f"# DDS Security: plain vs --secure ({steps} steps, {rounds} alternations, load {l0} -> {l1})\n")
print("| N | plain steps/s | secure steps/s | secure/plain | plain handshake s | secure handshake s | secure/plain |")
print("|---|---|---|---|---|---|---|")
for n in (4, 16):
    v = {m: [p for r in range(1, rounds + 1) if (p := proc(m, n, r))] for m in ("plain", "secure")}
    if not v["plain"] or not v["secure"]:
        print(f"| {n} | (failed) | | | | | |"); continue
    sps = {m: [p["steps_per_s"] for p in v[m]] for m in v}
    hs = {m: [p["handshake_s"] for p in v[m]] for m in v}
    f = lambda xs, d=0: ", ".join(f"{x:.{d}f}" for x in xs)
    print(f"| {n} | {f(sps['plain'])} | {f(sps['secure'])} | {sum(sps['secure']) / sum(sps['plain']):.2f} | "
          f"{f(hs['plain'], 2)} | {f(hs['secure'], 2)} | {st.median(hs['secure']) / st.median(hs['plain']):.1f} |")
PY
cat "$out"
