# Issue 10: the effect of a jamming region on coverage, Scenario 2 (R_c = 1000 m). A
# jammer at the centre of the region blocks every link of a UAV inside its disk (loss 1)
# for the whole mission; radius 400 m (8 % of the area) and 800 m (31 %).
name: s62_jamming
title: "Issue 10: a jamming region and coverage (Scenario 2)"
section: "10.3"
scenario: launch/scenarios/scenario2.yaml
runs: 100
set: [time.max_steps=4000]
groups:
  - label: A no jammer
  - label: B jam r=400 m
    set: ["comm.events=[{type: jam, start_s: 0, end_s: 400, shape: disk, x_m: 0, y_m: 0, radius_m: 400, loss_prob: 1}]"]
  - label: C jam r=800 m
    set: ["comm.events=[{type: jam, start_s: 0, end_s: 400, shape: disk, x_m: 0, y_m: 0, radius_m: 800, loss_prob: 1}]"]
metrics: [mission_time_s, coverage_at_30s, coverage_at_60s, final_coverage, deviation_mean, last_confirmation_s,
          radio_delivered_pct, unconfirmed_targets]
series: [coverage, deviation]
plots:
  bars: [coverage_at_30s, mission_time_s]
  series: [coverage]
