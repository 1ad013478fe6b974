# Issue 10: bursty against i.i.d. loss at the same mean loss (20 %), Scenario 2 (R_c =
# 1000 m, MST connectivity). Gilbert-Elliott with h = 0, k = 1 loses a share exactly in
# the bad state: mean loss p / (p + r) = 0.2 (docs/CONFIG.md eq. L9); bad periods last
# 1 / r steps on average: 5 steps (0.5 s) and 20 steps (2 s).
name: s60_burst_loss
title: "Issue 10: bursty vs i.i.d. share loss at the same mean loss (Scenario 2)"
section: "10.1"
scenario: launch/scenarios/scenario2.yaml
runs: 100
set: [time.max_steps=10000]
groups:
  - label: A no loss
  - label: B iid 20%
    set: [comm.loss_prob=0.2]
  - label: C bursts 0.5 s
    set: [comm.link.ge_p=0.05, comm.link.ge_r=0.2, comm.link.ge_h=0, comm.link.ge_k=1]
  - label: D bursts 2 s
    set: [comm.link.ge_p=0.0125, comm.link.ge_r=0.05, comm.link.ge_h=0, comm.link.ge_k=1]
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, deviation_mean, deviation_max, radio_delivered_pct,
          steps_disconnected_maintained, collisions]
series: [avg_uncertainty, deviation]
plots:
  bars: [mission_time_s, deviation_mean]
  series: [deviation]
