# Ours, beside Sec. 5.1: the trade-off behind the revisit claim. Scenario 1 with the
# revisit mechanism on, sweeping lambda_B (the weight of the pheromone reward J_B (23) in
# (31); the paper gives no value, ours is 0.2). lambda_B = 0 flies exactly as revisit off
# (no pheromone in the objective). Each step up in lambda_B confirms the targets sooner
# and slows the fall of the global average uncertainty (33): docs/STUDIES.md explains why.
name: s51b_revisit_weight
title: "Ours: revisit trade-off vs lambda_B, Scenario 1"
section: "5.1"
scenario: launch/scenarios/scenario1.yaml
runs: 100
set: [time.max_steps=4000, pheromone.revisit=true]
sweep:
  planner.lambda_b: [0, 0.05, 0.1, 0.2, 0.5, 1.0]
sweep_names: {planner.lambda_b: lambda_B}
metrics:
  - last_confirmation_s
  - unconfirmed_targets
  - mission_time_s
  - t_eta_0.5_s
  - t_eta_0.1_s
  - eta_auc_60s
  - collisions
series: [avg_uncertainty]
series_dt_s: 0.5
plots:
  bars: [mission_time_s, last_confirmation_s]
  series: [avg_uncertainty]
