#!/usr/bin/env bash
# Bad input to swarm-sim: exit code 2 and a message naming field, value and rule;
# nothing is written.
set -uo pipefail
sim=$1 scenario=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0

expect() {  # expected-substring, args...
  local want=$1; shift
  local out code
  out=$("$sim" "$@" --out "$work/run" -q 2>&1); code=$?
  if [[ $code -ne 2 ]]; then echo "FAIL: exit $code (want 2) for: $*"; fail=1; fi
  if [[ $out != *"$want"* ]]; then echo "FAIL: message for '$*' lacks '$want': $out"; fail=1; fi
  if [[ -e $work/run ]]; then echo "FAIL: a run folder was written for bad input: $*"; fail=1; fi
}

expect "sensor.p_false = 0.6: must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)" \
  "$scenario" --set sensor.p_false=0.6
expect "override: planner.horizont: unknown key; did you mean 'planner.horizon'?" "$scenario" --set planner.horizont=3
expect "expected a finite number, got 'abc'" "$scenario" --set sensor.p_detect=abc
printf 'name: x\nsensor: {radius: 60}\n' > "$work/bad.yaml"
expect "bad.yaml:2:10: sensor.radius: unknown key; did you mean 'sensor.radius_m'?" "$work/bad.yaml"
printf 'team: {size: 2, placement: table, uavs: [{m: 1, n: 1, heading_deg: 225}, {m: 5, n: 5, heading_deg: 0}]}\n' > "$work/corner.yaml"
expect "team.uavs[0].heading_deg = 225: from cell (1, 1) every path leaves the region" "$work/corner.yaml"
printf 'grid: [1, 2\n' > "$work/broken.yaml"
expect "broken.yaml: not valid YAML" "$work/broken.yaml"
exit $fail
