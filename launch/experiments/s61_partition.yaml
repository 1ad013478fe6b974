# Issue 10: re-convergence after a 20 s partition heals, Scenario 1 (R_c = 4000 m: the
# team is always in range, so the partition is the only interruption). UAVs 1, 2 and
# UAVs 3, 4 cannot talk for 20 s <= t < 40 s; the metric is the time from t = 40 s until
# the deviation (35) is back under 0.001.
name: s61_partition
title: "Issue 10: re-convergence after a 20 s partition heals (Scenario 1)"
section: "10.2"
scenario: launch/scenarios/scenario1.yaml
runs: 100
set: []
groups:
  - label: A no partition
  - label: B partition 20-40 s
    set: ["comm.events=[{type: partition, start_s: 20, end_s: 40, groups: [[1, 2]]}]"]
metrics: [mission_time_s, last_confirmation_s, deviation_at_39s, deviation_max, t_reconverge_40_0.001_s, deviation_mean]
series: [avg_uncertainty, deviation]
plots:
  bars: [mission_time_s, deviation_max]
  series: [deviation]
