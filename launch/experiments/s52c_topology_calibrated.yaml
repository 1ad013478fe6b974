# Sec. 5.2 at the calibrated parameters (ours: launch/tools/calibrate.py, docs/RESULTS.md
# "Calibration"): s52_topology on launch/scenarios/scenario2_calibrated.yaml.
# Group A: connectivity.mode = mst (the proposed method); Group B: full (ref. [26]).
name: s52c_topology_calibrated
title: "Sec. 5.2 at the calibrated parameters (ours), Scenario 2 (R_c = 1000 m)"
section: "5.2"
scenario: launch/scenarios/scenario2_calibrated.yaml
runs: 100
set: [time.max_steps=6000]
groups:
  - label: A MST
    set: [connectivity.mode=mst]
  - label: B full
    set: [connectivity.mode=full]
metrics:
  - coverage_at_20s
  - coverage_at_40s
  - coverage_at_60s
  - confirm_T1_s
  - confirm_T2_s
  - confirm_T3_s
  - unconfirmed_targets
  - last_confirmation_s
  - mission_time_s
  - t_eta_0.1_s
  - eta_auc_60s
  - min_lambda2
  - steps_disconnected
  - min_lambda2_maintained
  - steps_disconnected_maintained
  - collisions
series: [avg_uncertainty, coverage, lambda2, lambda2_maintained, deviation]
series_dt_s: 0.5
plots:
  bars: [mission_time_s, coverage_at_20s, coverage_at_40s, coverage_at_60s]
  series: [coverage, avg_uncertainty, lambda2, lambda2_maintained]
