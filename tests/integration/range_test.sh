#!/usr/bin/env bash
# Range limit over DDS: the distributed system with a small R_c and no connectivity
# control (Scenario 1, comm.range_m=R, connectivity.mode=none, a short max_steps) equals
# swarm-sim (equivalence_test.sh), and its run folder obeys the radio model
# (range_check.py: messages_sent = N(N-1), messages_dropped = ordered pairs farther than
# R from trajectories.csv, deviation grows after link losses and shrinks after gains).
#
#   range_test.sh RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR R MAX_STEPS
set -u
(($# == 7)) || { echo "usage: $0 RUN_MISSION SWARM_SIM SCENARIO DOMAIN WORKDIR R MAX_STEPS" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
run_mission=$1 sim=$2 scenario=$3 domain=$4 work=$5 range=$6 steps=$7
bash "$here/equivalence_test.sh" "$run_mission" "$sim" "$scenario" "$domain" "$work" 1 \
  --set comm.range_m="$range" --set connectivity.mode=none --set time.max_steps="$steps" || exit 1
echo "== radio model check of $work/dds (R_c = $range m)"
python3 "$here/range_check.py" "$work/dds" "$range" 5 || { echo "FAIL: radio model check" >&2; exit 1; }
echo "PASS"
