# Sec. 5.1 at the calibrated parameters (ours: launch/tools/calibrate.py, docs/RESULTS.md
# "Calibration"): s51_revisit on launch/scenarios/scenario1_calibrated.yaml.
# Group A: revisit on (the proposed method); Group B: revisit off (ref. [16]).
# The table placement is fixed, so the seeds vary only the sensor draws Z_{i,c,k}.
name: s51c_revisit_calibrated
title: "Sec. 5.1 at the calibrated parameters (ours), Scenario 1"
section: "5.1"
scenario: launch/scenarios/scenario1_calibrated.yaml
runs: 100
set: [time.max_steps=4000]
groups:
  - label: A revisit on
    set: [pheromone.revisit=true]
  - label: B revisit off
    set: [pheromone.revisit=false]
metrics:
  - confirm_T1_s
  - confirm_T2_s
  - confirm_T3_s
  - unconfirmed_targets
  - last_confirmation_s
  - mission_time_s
  - t_eta_0.5_s
  - t_eta_0.1_s
  - revisited_rate_mean
  - revisited_rate_mean_35s
  - eta_auc_60s
  - final_coverage
  - false_confirmations
  - collisions
  - min_distance_m
series: [avg_uncertainty, revisited_rate, coverage, min_distance_m]
series_dt_s: 0.5
plots:
  bars: [mission_time_s, last_confirmation_s, t_eta_0.1_s]
  series: [avg_uncertainty, revisited_rate]
