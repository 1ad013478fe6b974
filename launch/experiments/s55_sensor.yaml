# Sec. 5.5: AMCT vs detection and false alarm probabilities (Scenario 5): p_d in {0.6, 0.7, 0.9}
# x p_f in {0.2, 0.3, 0.4}, N = 5, M = 3, R_c = 4000 m, R_s = 60 m, mission complete at
# eta <= 0.01. Random placement per seed. p_d = 0.6 with p_f = 0.4 gains only
# ~0.08 nats per observation (and /N after fusion), so those missions take ~1000 s.
name: s55_sensor
title: "Sec. 5.5: AMCT vs p_d and p_f (N = 5, threshold 0.01)"
section: "5.5"
scenario: launch/scenarios/scenario5.yaml
runs: 100
set: [team.size=5, mission.stop_uncertainty=0.01, time.max_steps=30000]
sweep:
  sensor.p_detect: [0.6, 0.7, 0.9]
  sensor.p_false: [0.2, 0.3, 0.4]
sweep_names: {sensor.p_detect: p_d, sensor.p_false: p_f}
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, t_eta_0.1_s, false_confirmations]
series: [avg_uncertainty]
series_dt_s: 5.0
series_until_s: 1500
plots:
  bars: [mission_time_s]
  series: [avg_uncertainty]
