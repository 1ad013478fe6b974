# Sec. 5.4: AMCT vs sensing radius (Scenario 4): R_s = 20, 60, 100 m, N = 5, M = 3,
# R_c = 4000 m, p_d = 0.9, p_f = 0.3, mission complete at eta <= 0.1. Random placement per seed.
# With 40 m cells the FoV (6) is 1 cell at 20 m, the 3x3 block at 60 m and 29 cells at 100 m.
name: s54_sensing
title: "Sec. 5.4: AMCT vs sensing radius (N = 5, threshold 0.1)"
section: "5.4"
scenario: launch/scenarios/scenario4.yaml
runs: 100
set: [team.size=5, mission.stop_uncertainty=0.1, time.max_steps=10000]
sweep:
  sensor.radius_m: [20, 60, 100]
sweep_names: {sensor.radius_m: R_s}
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, t_eta_0.5_s, collisions]
series: [avg_uncertainty, coverage]
plots:
  bars: [mission_time_s]
  series: [avg_uncertainty]
