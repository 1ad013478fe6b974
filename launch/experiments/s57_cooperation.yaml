# Sec. 5.7: uncooperative map update vs cooperative map merging (Scenario 7).
# Group A: maps.fusion = none (each UAV only its own observations); Group B: consensus (13).
# The paper gives no range for Scenario 7; scenario7.yaml uses R_c = 1000 m, N = 4.
name: s57_cooperation
title: "Sec. 5.7: uncooperative vs cooperative maps, Scenario 7"
section: "5.7"
scenario: launch/scenarios/scenario7.yaml
runs: 100
set: [mission.stop_uncertainty=0.1, time.max_steps=10000]
groups:
  - label: A uncooperative
    scenario: launch/scenarios/scenario7_uncooperative.yaml
  - label: B cooperative
    scenario: launch/scenarios/scenario7.yaml
metrics: [mission_time_s, t_eta_0.5_s, uncertainty_at_20s, uncertainty_at_60s, deviation_mean, deviation_max, final_deviation,
          deviation_at_20s, deviation_at_60s, t_dev_0.01_s, last_confirmation_s, unconfirmed_targets,
          false_confirmations]
series: [avg_uncertainty, deviation, coverage]
plots:
  bars: [mission_time_s, deviation_mean]
  series: [avg_uncertainty, deviation]
