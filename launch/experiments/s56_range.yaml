# Sec. 5.6: AMCT vs communication range (Scenario 6): R_c = 800 ... 1800 m, N = 4, M = 3,
# R_s = 60 m, p_d = 0.9, p_f = 0.3, MST connectivity, mission complete at eta <= 0.1.
# Random placement per seed (a connected start graph is drawn for each R_c).
# 2400, 3000 and 4000 m are ours: the paper's claim that the AMCT "is essentially
# unchanged" once R_c no longer binds needs ranges where it does not. The region's
# diagonal is 2828 m; at 4000 m (the range of Scenarios 1, 3-5) the disks (26) and the
# potential (28) never bind.
name: s56_range
title: "Sec. 5.6: AMCT vs communication range (N = 4, threshold 0.1)"
section: "5.6"
scenario: launch/scenarios/scenario6.yaml
runs: 100
set: [team.size=4, mission.stop_uncertainty=0.1, time.max_steps=10000]
sweep:
  comm.range_m: [800, 1000, 1200, 1500, 1800, 2400, 3000, 4000]
sweep_names: {comm.range_m: R_c}
metrics: [mission_time_s, t_eta_0.5_s, deviation_mean, deviation_max, final_deviation, deviation_at_20s, deviation_at_40s,
          t_dev_0.01_s, last_confirmation_s, unconfirmed_targets, min_lambda2, steps_disconnected, collisions]
series: [avg_uncertainty, deviation, coverage]
plots:
  bars: [mission_time_s, deviation_mean]
  series: [avg_uncertainty, deviation]
