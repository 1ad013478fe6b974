#!/usr/bin/env bash
# The command line of swarm-sim and swarm-world (and --version of swarm-agent): a bad
# option exits 2; --version; --check exits 0 or 2 and prints nothing when valid; an
# unknown key names the closest known key (and the file's line); --out into a non-empty
# folder is refused unless --force; summary.json records its provenance; config.yaml
# has the shortest exact numbers; Ctrl-C still ends events.csv with its mission_end row.
#
#   cli_test.sh SWARM_SIM SWARM_WORLD SWARM_AGENT SCENARIO
set -uo pipefail
sim=$1 world=$2 agent=$3 scenario=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
bad() { echo "FAIL: $*"; fail=1; }

run() {  # want-code want-substring exe args...: runs, checks code and combined output
  local code=$1 want=$2; shift 2
  local out rc
  out=$("$@" 2>&1); rc=$?
  ((rc == code)) || bad "exit $rc (want $code) for: $*: $out"
  [[ $out == *"$want"* ]] || bad "output of '$*' lacks '$want': $out"
  last_out=$out
}

# A bad option: exit 2 with CLI11's message.
run 2 "no-such-option" "$sim" "$scenario" --no-such-option
run 2 "no-such-option" "$world" "$scenario" --no-such-option
run 2 "no-such-option" "$agent" --id 1 --no-such-option
run 2 "seed" "$sim" "$scenario" --seed -4

# --version: one line, exit 0, without the required arguments.
for exe in "$sim" "$world" "$agent"; do
  name=$(basename "$exe")
  run 0 "$name " "$exe" --version
  [[ $last_out =~ ^$name\ [0-9]+\.[0-9]+\.[0-9]+\ \([^,]+(,\ dirty)?,\ [A-Za-z]+,\ Fast\ DDS\ [0-9.]+\)$ ]] ||
    bad "--version of $name: unexpected text: $last_out"
done

# --check: valid -> exit 0, nothing printed, nothing written; invalid -> exit 2 with the message.
for exe in "$sim" "$world"; do
  run 0 "" "$exe" "$scenario" --set sensor.p_detect=0.8 --set team.size=4 --check --out "$work/check"
  [[ -z $last_out ]] || bad "--check printed something: $last_out"
  [[ ! -e $work/check ]] || bad "--check wrote $work/check"
  run 2 "sensor.p_false = 0.6: must satisfy" "$exe" "$scenario" --set sensor.p_false=0.6 --check
  run 2 "did you mean 'planner.horizon'?" "$exe" "$scenario" --set planner.horizont=3 --check
done

# An unknown key in a file: file, line and column, and the closest key.
printf 'name: typo\nsensor:\n  radius_m: 60\n  p_detcet: 0.8\n' >"$work/typo.yaml"
for exe in "$sim" "$world"; do
  run 2 "typo.yaml:4:3: sensor.p_detcet: unknown key; did you mean 'sensor.p_detect'?" "$exe" "$work/typo.yaml" --check
done

# Hostile input (issue 13): each class refused with exit 2 and a message naming where and
# the rule, by both executables, fast, and before anything is written.
printf '[1, 2]: 3\n' >"$work/listkey.yaml"
printf 'sensor:\n  p_detect: 0.9\n  p_detect: 7\n' >"$work/dup.yaml"
printf 'name: a\n---\nname: b\n' >"$work/twodocs.yaml"
printf 'seed: !!str 5\n' >"$work/tag.yaml"
printf 'name: "bad\xff\xfe"\n' >"$work/utf8.yaml"
{ echo "name: big"; head -c 2000000 /dev/zero | tr '\0' '#'; echo; } >"$work/big.yaml"
deep=$(printf 'a.%.0s' $(seq 1 20000))a
for exe in "$sim" "$world"; do
  run 2 "listkey.yaml:1:1: top level: a key must be a plain name, got a list as a key" "$exe" "$work/listkey.yaml" --check
  run 2 "override 'grid={[1, 2]: 3}': override: grid: a key must be a plain name" "$exe" "$scenario" --set 'grid={[1, 2]: 3}' --check
  run 2 "dup.yaml:3:3: sensor.p_detect: duplicate key (first at line 2, again at line 3)" "$exe" "$work/dup.yaml" --check
  run 2 "twodocs.yaml:2:1: text after the first YAML document" "$exe" "$work/twodocs.yaml" --check
  run 2 "tag.yaml:1:7: seed: YAML tags are not accepted" "$exe" "$work/tag.yaml" --check
  run 2 "name: 'bad\xff\xfe' is not valid UTF-8 text" "$exe" "$work/utf8.yaml" --check
  run 2 "big.yaml: the file is 2000011 bytes, more than the limit of 1048576 bytes" "$exe" "$work/big.yaml" --check
  run 2 "/dev/zero: more than 1048576 bytes (1 MiB, docs/CONFIG.md) (not a regular file)" "$exe" /dev/zero --check
  run 2 "runtime.step_timeout_s = 1e-300: must be in [0.05, 3600]" "$exe" "$scenario" --set runtime.step_timeout_s=1e-300 --check
  start=$SECONDS
  run 2 "the key is 40001 bytes; keys are at most 256" "$exe" "$scenario" --set "$deep=1" --check
  ((SECONDS - start <= 5)) || bad "a 20000-level --set key took $((SECONDS - start)) s"
  # --seed: the generator's whole range (uint64), an error beyond it (no silent clamp).
  run 0 "" "$exe" "$scenario" --seed 18446744073709551615 --check
  run 2 "seed: '18446744073709551616' is out of range [0, 18446744073709551615]" "$exe" "$scenario" --seed 18446744073709551616 --check
  run 2 "--seed '1e3': expected an integer in [0, 18446744073709551615]" "$exe" "$scenario" --seed 1e3 --check
done
# The full seed reaches the run: summary.json says it, exactly.
run 3 "" "$sim" "$scenario" --seed 18446744073709551615 --set time.max_steps=3 -q --out "$work/bigseed"  # 3: step limit
grep -q '"seed": 18446744073709551615' "$work/bigseed/summary.json" || bad "summary.json lacks the full seed: $(grep seed "$work/bigseed/summary.json")"

# --out into a non-empty folder: refused (exit 2, names the folder, says --force) unless --force.
mkdir -p "$work/full" "$work/empty"
echo keep >"$work/full/notes.txt"
run 2 "--out $work/full: the folder is not empty (it holds notes.txt); pass --force" \
  "$sim" "$scenario" --out "$work/full" -q --set time.max_steps=5
run 2 "--out $work/full: the folder is not empty (it holds notes.txt); pass --force" \
  "$world" "$scenario" --out "$work/full" --print-plan
[[ ! -e $work/full/summary.json ]] || bad "a refused --out was written"
run 3 "" "$sim" "$scenario" --out "$work/full" -q --set time.max_steps=5 --force
[[ -s $work/full/summary.json && -s $work/full/notes.txt ]] || bad "--force did not write the run folder"
run 3 "" "$sim" "$scenario" --out "$work/empty" -q --set time.max_steps=5
# swarm-world ignores the agents' own files (launch/run_mission.sh starts them alongside).
mkdir -p "$work/agents"
touch "$work/agents/agent-1.stderr" "$work/agents/agent-2.log" "$work/agents/agent-3.stats.json"
run 0 "run_dir $work/agents" "$world" "$scenario" --out "$work/agents" --print-plan

# Provenance and the shortest numbers, from the run above.
python3 - "$work/empty" <<'PY' || fail=1
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
p = s.get("provenance", {})
want = ["swarmsearch_version", "git_revision", "git_dirty", "build_type", "fastdds_version", "config_hash", "host"]
missing = [k for k in want if k not in p]
errors = [f"provenance lacks {missing}"] if missing else []
if not isinstance(p.get("git_dirty"), bool): errors.append(f"git_dirty not a boolean: {p.get('git_dirty')}")
for k in ("swarmsearch_version", "git_revision", "fastdds_version", "config_hash", "host"):
    if not p.get(k): errors.append(f"provenance {k} is empty")
text = open(d + "/config.yaml").read()
if "dt_s: 0.1\n" not in text: errors.append("config.yaml: dt_s is not written as 0.1")
if "0000000" in text: errors.append("config.yaml has long numbers:\n" + text)
for e in errors: print("FAIL:", e)
sys.exit(1 if errors else 0)
PY

# Ctrl-C: exit 130, summary says interrupted, events.csv ends with its mission_end row.
"$sim" "$scenario" --out "$work/int" -q --pace 0.01 --set time.max_steps=100000 &
pid=$!
for ((t = 0; t < 100; t++)); do
  (($(cat "$work/int/metrics.csv" 2>/dev/null | wc -l) > 5)) && break
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
rc=$?
((rc == 130)) || bad "interrupted swarm-sim exited $rc, want 130"
last=$(tail -n 1 "$work/int/events.csv")
[[ $last == *,mission_end,0,0,0,0,0,"aborted: interrupted" ]] || bad "events.csv does not end with mission_end: $last"
grep -q '"reason": "interrupted"' "$work/int/summary.json" || bad "summary.json does not say interrupted"

((fail == 0)) && echo PASS
exit $fail
