# Sec. 5.3: AMCT vs number of UAVs (Scenario 3): N = 5, 6, 7, M = 3, R_c = 4000 m,
# R_s = 60 m, p_d = 0.9, p_f = 0.3, mission complete at eta <= 0.01. Random placement per seed.
name: s53_uavs
title: "Sec. 5.3: AMCT vs number of UAVs (threshold 0.01)"
section: "5.3"
scenario: launch/scenarios/scenario3.yaml
runs: 100
set: [team.placement=random, mission.stop_uncertainty=0.01, time.max_steps=8000]
sweep:
  team.size: [5, 6, 7]
sweep_names: {team.size: N}
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, t_eta_0.1_s, collisions, false_confirmations]
series: [avg_uncertainty, coverage]
plots:
  bars: [mission_time_s]
  series: [avg_uncertainty]
