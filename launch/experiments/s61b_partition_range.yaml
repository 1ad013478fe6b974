# Issue 10: re-convergence after a 20 s partition heals, Scenario 2 (R_c = 1000 m: the
# team relays over several hops, so a healed partition takes more than one exchange).
# UAVs 1, 2 and UAVs 3, 4 cannot talk for 20 s <= t < 40 s; the metric is the time from
# t = 40 s until the deviation (35) is back under 0.001.
name: s61b_partition_range
title: "Issue 10: re-convergence after a 20 s partition heals (Scenario 2, R_c = 1000 m)"
section: "10.2b"
scenario: launch/scenarios/scenario2.yaml
runs: 100
set: [time.max_steps=10000]
groups:
  - label: A no partition
  - label: B partition 20-40 s
    set: ["comm.events=[{type: partition, start_s: 20, end_s: 40, groups: [[1, 2]]}]"]
metrics: [mission_time_s, last_confirmation_s, deviation_at_39s, deviation_max, t_reconverge_40_0.001_s, deviation_mean]
series: [avg_uncertainty, deviation]
plots:
  bars: [mission_time_s, deviation_max]
  series: [deviation]
