# The claims of the paper's Section 5 (and a few of ours), as docs/RESULTS.md tests them.
# launch/tools/results.py evaluates every entry with one generic function (evaluate_claim)
# against the committed summaries in docs/results/<experiment>/summary.json, in this
# order, one table row each. The closing discussion is discussion.md, beside this file.
#
# Every claim has: section, experiment (default of the group references), claim (the text),
# a test, and `measured` (the text of the measurement column). Tests:
#   difference: {metric, groups: [a, b], direction: lower|higher}
#       Welch 95% CI of mean(a) - mean(b); holds when it excludes 0 in that direction.
#       {diff} = the difference with its CI. Optional check: {metric, group, below, text}
#       appends "; TEXT: yes|no" (is that group's mean below the bound).
#   trend: {metric, groups: [g1, g2, ...], direction: lower|higher, labels: [...], flat_last: bool}
#       holds when g_last - g_first is significant in the direction and every adjacent
#       step of the means goes that way. {values} = each group's mean and CI, {steps} =
#       each adjacent difference with its CI.
#   flat: {metric, groups: [...], labels: [...]} with verdicts for the last step's outcome
#       ('n.s.', 'yes' = significant in direction, 'opposite'): the curve has flattened when
#       its last step is not significant.
#   zero: {metric, in: [{experiment, groups, tag, where}]}: holds when the metric is 0 in
#       every run of every group. {counts} = "label (tag): k in n runs; ...".
#   each_against: {base, metrics: [{metric, name, direction}]}: every other group of the
#       experiment against base; "yes" for the groups where every metric differs in its
#       direction; verdicts.no = the text when there is none.
# Placeholders in `measured`: {mci:GROUP:METRIC} mean [CI] with unit, {count:GROUP:METRIC}
# the metric summed over the runs, {runs:GROUP}, {min:METRIC} the smallest group mean of
# the experiment. GROUP may be EXPERIMENT/GROUP.
claims:
  - section: "5.1"
    experiment: s51_revisit
    claim: "The controllable revisit confirms the targets sooner (Figs. 11-17)"
    difference: {metric: last_confirmation_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "last confirmation on − off = {diff}; unconfirmed targets at mission end:
      {count:A_revisit_on:unconfirmed_targets} (on) vs {count:B_revisit_off:unconfirmed_targets} (off)
      in {runs:A_revisit_on} runs each"
  - section: "5.1"
    experiment: s51_revisit
    claim: "The revisit makes the global average uncertainty fall to 0 faster (Fig. 20): mission time (η̄ ≤ 0.01)"
    difference: {metric: mission_time_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "on − off = {diff} (on {mci:A_revisit_on:mission_time_s}, off {mci:B_revisit_off:mission_time_s})"
  - section: "5.1"
    experiment: s51_revisit
    claim: "The revisit makes the global average uncertainty fall to 0 faster (Fig. 20): time to η̄ ≤ 0.1"
    difference: {metric: t_eta_0.1_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "on − off = {diff} (on {mci:A_revisit_on:t_eta_0.1_s}, off {mci:B_revisit_off:t_eta_0.1_s})"
  - section: "5.1"
    experiment: s51b_revisit_weight
    claim: "(ours) Is there a weight λ_B of the pheromone reward for which the revisit gives both?
      Each λ_B against λ_B = 0 (= revisit off)"
    each_against:
      base: lambda_B=0
      metrics:
        - {metric: last_confirmation_s, name: confirmation, direction: lower}
        - {metric: mission_time_s, name: mission, direction: lower}
    verdicts: {"no": "**no**: every λ_B > 0 confirms sooner and ends the mission later"}
    measured: "{each}"
  - section: "5.1"
    experiment: s51_revisit
    claim: "The revisited rate (32) is higher with the revisit (Fig. 19)"
    difference: {metric: revisited_rate_mean, groups: [A_revisit_on, B_revisit_off], direction: higher}
    measured: "mean over the mission, on − off = {diff}"
  - section: "5.1"
    experiment: s51_revisit
    claim: "Collision avoidance: two UAVs are never in the same cell (Figs. 14, 18)"
    zero:
      metric: collisions
      in:
        - {experiment: s51_revisit, groups: [A_revisit_on, B_revisit_off], tag: S1, where: Scenario 1}
        - {experiment: s52_topology, groups: [A_MST, B_full], tag: S2, where: Scenario 2}
    measured: "collision events: {counts}. Scenario 1 mean per-run minimum distance ≥ {min:min_distance_m} m"
  - section: "5.2"
    experiment: s52_topology
    claim: "MST reaches a higher aggregated coverage (34) than the full topology at R_c = 1000 m (Fig. 29), t = 20 s"
    difference: {metric: coverage_at_20s, groups: [A_MST, B_full], direction: higher}
    measured: "MST − full = {diff} (MST {mci:A_MST:coverage_at_20s}, full {mci:B_full:coverage_at_20s})"
  - section: "5.2"
    experiment: s52_topology
    claim: "MST reaches a higher aggregated coverage (34) than the full topology at R_c = 1000 m (Fig. 29), t = 40 s"
    difference: {metric: coverage_at_40s, groups: [A_MST, B_full], direction: higher}
    measured: "MST − full = {diff} (MST {mci:A_MST:coverage_at_40s}, full {mci:B_full:coverage_at_40s})"
  - section: "5.2"
    experiment: s52_topology
    claim: "MST reaches a higher aggregated coverage (34) than the full topology at R_c = 1000 m (Fig. 29), t = 60 s"
    difference: {metric: coverage_at_60s, groups: [A_MST, B_full], direction: higher}
    measured: "MST − full = {diff} (MST {mci:A_MST:coverage_at_60s}, full {mci:B_full:coverage_at_60s})"
  - section: "5.2"
    experiment: s52_topology
    claim: "MST maps converge faster than with the full topology (Fig. 30): mission time"
    difference: {metric: mission_time_s, groups: [A_MST, B_full], direction: lower}
    measured: "MST − full = {diff}"
  - section: "5.2"
    experiment: s52_topology
    # Figs. 24 and 28 plot lambda_2 of the maintained topology (Sec. 5.2.1: "only the
    # communication links in the MST topology are maintained"), so the claim is tested on
    # the maintained links (kept by both ends, steps >= 1); the in-range graph is shown too.
    claim: "λ₂ of the maintained topology stays > 0: connectivity is maintained (Figs. 24, 28)"
    zero:
      metric: steps_disconnected_maintained
      in: [{experiment: s52_topology, groups: [A_MST, B_full], tag: S2, where: Scenario 2}]
    measured: "steps with λ₂ = 0 per run, maintained links: MST {mci:A_MST:steps_disconnected_maintained},
      full {mci:B_full:steps_disconnected_maintained} (smallest λ₂: MST {mci:A_MST:min_lambda2_maintained},
      full {mci:B_full:min_lambda2_maintained}); all links within R_c: MST {mci:A_MST:steps_disconnected},
      full {mci:B_full:steps_disconnected}"
  # The same claims at the calibrated parameters (ours: launch/tools/calibrate.py; the
  # scenario files scenario1_calibrated.yaml, scenario2_calibrated.yaml).
  - section: "5.1 (calibrated)"
    experiment: s51c_revisit_calibrated
    claim: "The controllable revisit confirms the targets sooner (Figs. 11-17)"
    difference: {metric: last_confirmation_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "last confirmation on − off = {diff}; unconfirmed targets at mission end:
      {count:A_revisit_on:unconfirmed_targets} (on) vs {count:B_revisit_off:unconfirmed_targets} (off)
      in {runs:A_revisit_on} runs each"
  - section: "5.1 (calibrated)"
    experiment: s51c_revisit_calibrated
    claim: "The revisit makes the global average uncertainty fall to 0 faster (Fig. 20): mission time (η̄ ≤ 0.01)"
    difference: {metric: mission_time_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "on − off = {diff} (on {mci:A_revisit_on:mission_time_s}, off {mci:B_revisit_off:mission_time_s})"
  - section: "5.1 (calibrated)"
    experiment: s51c_revisit_calibrated
    claim: "The revisit makes the global average uncertainty fall to 0 faster (Fig. 20): time to η̄ ≤ 0.1"
    difference: {metric: t_eta_0.1_s, groups: [A_revisit_on, B_revisit_off], direction: lower}
    measured: "on − off = {diff} (on {mci:A_revisit_on:t_eta_0.1_s}, off {mci:B_revisit_off:t_eta_0.1_s})"
  - section: "5.2 (calibrated)"
    experiment: s52c_topology_calibrated
    claim: "MST reaches a higher aggregated coverage (34) than the full topology (Fig. 29), t = 20 s"
    difference: {metric: coverage_at_20s, groups: [A_MST, B_full], direction: higher}
    measured: "MST − full = {diff} (MST {mci:A_MST:coverage_at_20s}, full {mci:B_full:coverage_at_20s})"
  - section: "5.2 (calibrated)"
    experiment: s52c_topology_calibrated
    claim: "MST maps converge faster than with the full topology (Fig. 30): mission time"
    difference: {metric: mission_time_s, groups: [A_MST, B_full], direction: lower}
    measured: "MST − full = {diff}"
  - section: "5.2 (calibrated)"
    experiment: s52c_topology_calibrated
    claim: "λ₂ of the maintained topology stays > 0 (Figs. 24, 28)"
    zero:
      metric: steps_disconnected_maintained
      in: [{experiment: s52c_topology_calibrated, groups: [A_MST, B_full], tag: S2c, where: Scenario 2 calibrated}]
    measured: "steps with λ₂ = 0 per run, maintained links: MST {mci:A_MST:steps_disconnected_maintained},
      full {mci:B_full:steps_disconnected_maintained}"
  - section: "5.3"
    experiment: s53_uavs
    claim: "AMCT decreases with the number of UAVs N (Fig. 31, η̄ ≤ 0.01)"
    trend: {metric: mission_time_s, groups: [N=5, N=6, N=7], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.4"
    experiment: s54_sensing
    claim: "AMCT decreases with the sensing radius R_s (Fig. 32, η̄ ≤ 0.1)"
    trend: {metric: mission_time_s, groups: [R_s=20, R_s=60, R_s=100], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT decreases with p_d at p_f = 0.2 (Fig. 33, η̄ ≤ 0.01)"
    trend: {metric: mission_time_s, groups: [p_d=0.6_p_f=0.2, p_d=0.7_p_f=0.2, p_d=0.9_p_f=0.2],
            labels: [p_d=0.6, p_d=0.7, p_d=0.9], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT decreases with p_d at p_f = 0.3 (Fig. 33, η̄ ≤ 0.01)"
    trend: {metric: mission_time_s, groups: [p_d=0.6_p_f=0.3, p_d=0.7_p_f=0.3, p_d=0.9_p_f=0.3],
            labels: [p_d=0.6, p_d=0.7, p_d=0.9], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT decreases with p_d at p_f = 0.4 (Fig. 33, η̄ ≤ 0.01)"
    trend: {metric: mission_time_s, groups: [p_d=0.6_p_f=0.4, p_d=0.7_p_f=0.4, p_d=0.9_p_f=0.4],
            labels: [p_d=0.6, p_d=0.7, p_d=0.9], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT increases with p_f at p_d = 0.6 (Fig. 33)"
    trend: {metric: mission_time_s, groups: [p_d=0.6_p_f=0.2, p_d=0.6_p_f=0.3, p_d=0.6_p_f=0.4],
            labels: [p_f=0.2, p_f=0.3, p_f=0.4], direction: higher}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT increases with p_f at p_d = 0.7 (Fig. 33)"
    trend: {metric: mission_time_s, groups: [p_d=0.7_p_f=0.2, p_d=0.7_p_f=0.3, p_d=0.7_p_f=0.4],
            labels: [p_f=0.2, p_f=0.3, p_f=0.4], direction: higher}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.5"
    experiment: s55_sensor
    claim: "AMCT increases with p_f at p_d = 0.9 (Fig. 33)"
    trend: {metric: mission_time_s, groups: [p_d=0.9_p_f=0.2, p_d=0.9_p_f=0.3, p_d=0.9_p_f=0.4],
            labels: [p_f=0.2, p_f=0.3, p_f=0.4], direction: higher}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.6"
    experiment: s56_range
    claim: "AMCT decreases with R_c over the paper's ranges 800-1800 m (Fig. 34, η̄ ≤ 0.1)"
    trend: {metric: mission_time_s, groups: [R_c=800, R_c=1000, R_c=1200, R_c=1500, R_c=1800], direction: lower}
    measured: "AMCT {values}; steps {steps}"
  - section: "5.6"
    experiment: s56_range
    claim: "AMCT is essentially unchanged once R_c no longer binds (Fig. 34); ranges beyond the
      region's diagonal (2828 m) are ours"
    # flat = the last step, where R_c no longer binds (>= the diagonal, 2828 m), is not significant
    flat: {metric: mission_time_s, groups: [R_c=1800, R_c=2400, R_c=3000, R_c=4000], direction: lower}
    verdicts:
      "n.s.": "**holds** (3000→4000 m n.s.)"
      "yes": "**does not hold** (3000→4000 m still lower)"
      "opposite": "**does not hold** (3000→4000 m still higher)"
    measured: "AMCT {values}; steps {steps}"
  - section: "5.6"
    experiment: s56_range
    claim: "The larger R_c, the faster the deviation (35) falls to 0 (Fig. 36): mean deviation over the mission"
    difference: {metric: deviation_mean, groups: [R_c=1800, R_c=800], direction: lower}
    measured: "R_c=800: {mci:R_c=800:deviation_mean}, R_c=1000: {mci:R_c=1000:deviation_mean},
      R_c=1200: {mci:R_c=1200:deviation_mean}, R_c=1500: {mci:R_c=1500:deviation_mean},
      R_c=1800: {mci:R_c=1800:deviation_mean}; 1800 − 800 = {diff}"
  - section: "5.7"
    experiment: s57_cooperation
    claim: "Cooperative map merging converges faster than uncooperative maps (Fig. 37): mission time (η̄ ≤ 0.1)"
    difference: {metric: mission_time_s, groups: [B_cooperative, A_uncooperative], direction: lower}
    measured: "cooperative − uncooperative = {diff} (coop {mci:B_cooperative:mission_time_s},
      uncoop {mci:A_uncooperative:mission_time_s})"
  - section: "5.7"
    experiment: s57_cooperation
    claim: "With cooperation the deviation (35) goes to 0; without, it does not (Fig. 38)"
    difference: {metric: deviation_mean, groups: [B_cooperative, A_uncooperative], direction: lower}
    check: {metric: final_deviation, group: B_cooperative, below: 0.01, text: "final deviation ≈ 0"}
    measured: "mean deviation coop − uncoop = {diff}; at mission end: coop {mci:B_cooperative:final_deviation},
      uncoop {mci:A_uncooperative:final_deviation}"
  - section: "10.1"
    experiment: s60_burst_loss
    claim: "Ours (issue 10): bursty loss costs more mission time than i.i.d. loss at the same mean loss (20 %), Scenario 2"
    difference: {metric: mission_time_s, groups: [C_bursts_0.5_s, B_iid_20], direction: higher}
    measured: "bursts of 0.5 s − i.i.d. = {diff}; no loss {mci:A_no_loss:mission_time_s}, i.i.d.
      {mci:B_iid_20:mission_time_s}, bursts 0.5 s {mci:C_bursts_0.5_s:mission_time_s}, bursts 2 s
      {mci:D_bursts_2_s:mission_time_s}; shares delivered {mci:B_iid_20:radio_delivered_pct} (i.i.d.) vs
      {mci:C_bursts_0.5_s:radio_delivered_pct} (bursts 0.5 s)"
  - section: "10.1"
    experiment: s60_burst_loss
    claim: "Ours (issue 10): longer bursts (2 s against 0.5 s, same mean loss) cost more still"
    difference: {metric: mission_time_s, groups: [D_bursts_2_s, C_bursts_0.5_s], direction: higher}
    measured: "2 s − 0.5 s = {diff}; collisions per run: i.i.d. {mci:B_iid_20:collisions}, 0.5 s
      {mci:C_bursts_0.5_s:collisions}, 2 s {mci:D_bursts_2_s:collisions}, no loss {mci:A_no_loss:collisions}"
  - section: "10.2"
    experiment: s61_partition
    claim: "Ours (issue 10): a 20 s partition (UAVs 1, 2 apart from 3, 4) opens a deviation (35) that closes within the first step after it heals, Scenario 1"
    difference: {metric: deviation_max, groups: [B_partition_20-40_s, A_no_partition], direction: higher}
    measured: "largest deviation {mci:B_partition_20-40_s:deviation_max} (none without the partition); at
      39 s {mci:B_partition_20-40_s:deviation_at_39s}; re-convergence to ≤ 0.001 after 40 s
      {mci:B_partition_20-40_s:t_reconverge_40_0.001_s}; mission time {mci:B_partition_20-40_s:mission_time_s}
      against {mci:A_no_partition:mission_time_s}"
  - section: "10.2"
    experiment: s61b_partition_range
    claim: "Ours (issue 10): the same partition with R_c = 1000 m (Scenario 2) raises the largest deviation (35)"
    difference: {metric: deviation_max, groups: [B_partition_20-40_s, A_no_partition], direction: higher}
    measured: "partition − none = {diff}; re-convergence to ≤ 0.001 after 40 s
      {mci:B_partition_20-40_s:t_reconverge_40_0.001_s} (without the partition
      {mci:A_no_partition:t_reconverge_40_0.001_s}); mission time {mci:B_partition_20-40_s:mission_time_s}
      against {mci:A_no_partition:mission_time_s}"
  - section: "10.3"
    experiment: s62_jamming
    claim: "Ours (issue 10): a jammer at the centre (r = 800 m, no link inside) lowers the coverage (34) at 30 s, Scenario 2"
    difference: {metric: coverage_at_30s, groups: [C_jam_r=800_m, A_no_jammer], direction: lower}
    measured: "r = 800 m − none = {diff}; none {mci:A_no_jammer:coverage_at_30s}, r = 400 m
      {mci:B_jam_r=400_m:coverage_at_30s}, r = 800 m {mci:C_jam_r=800_m:coverage_at_30s}; mission time
      {mci:A_no_jammer:mission_time_s}, {mci:B_jam_r=400_m:mission_time_s}, {mci:C_jam_r=800_m:mission_time_s}"

# The paper's target confirmation times (Sec. 5.1.1, 5.1.2, 5.2.1, 5.2.2), in s, against ours;
# parameters: default (our defaults, docs/CONFIG.md) or calibrated (the calibration study).
confirmation_times:
  - {experiment: s51_revisit, scenario: Scenario 1, group: A_revisit_on, paper: {T1: 1.4, T2: 7.7, T3: 18.2}}
  - {experiment: s51_revisit, scenario: Scenario 1, group: B_revisit_off, paper: {T2: 6.9, T3: 30.2, T1: 33.2}}
  - {experiment: s52_topology, scenario: Scenario 2, group: A_MST, paper: {T1: 1.4, T2: 8.9, T3: 19.4}}
  - {experiment: s52_topology, scenario: Scenario 2, group: B_full, paper: {T2: 9.2, T1: 27.9, T3: 56.0}}
  - {experiment: s51c_revisit_calibrated, scenario: Scenario 1 (calibrated), group: A_revisit_on,
     parameters: calibrated, paper: {T1: 1.4, T2: 7.7, T3: 18.2}}
  - {experiment: s51c_revisit_calibrated, scenario: Scenario 1 (calibrated), group: B_revisit_off,
     parameters: calibrated, paper: {T2: 6.9, T3: 30.2, T1: 33.2}}
  - {experiment: s52c_topology_calibrated, scenario: Scenario 2 (calibrated), group: A_MST,
     parameters: calibrated, paper: {T1: 1.4, T2: 8.9, T3: 19.4}}
  - {experiment: s52c_topology_calibrated, scenario: Scenario 2 (calibrated), group: B_full,
     parameters: calibrated, paper: {T2: 9.2, T1: 27.9, T3: 56.0}}

# One section per experiment, in this order, with a table of these metrics per group.
tables:
  s51_revisit: [confirm_T1_s, confirm_T2_s, confirm_T3_s, unconfirmed_targets, last_confirmation_s,
                mission_time_s, t_eta_0.1_s, revisited_rate_mean, false_confirmations, collisions]
  s51b_revisit_weight: [last_confirmation_s, unconfirmed_targets, mission_time_s, t_eta_0.1_s]
  s51c_revisit_calibrated: [confirm_T1_s, confirm_T2_s, confirm_T3_s, unconfirmed_targets, last_confirmation_s,
                            mission_time_s, t_eta_0.1_s, revisited_rate_mean, false_confirmations, collisions]
  s52_topology: [coverage_at_20s, coverage_at_40s, coverage_at_60s, last_confirmation_s,
                 mission_time_s, steps_disconnected, min_lambda2, steps_disconnected_maintained,
                 min_lambda2_maintained, collisions]
  s52c_topology_calibrated: [coverage_at_20s, coverage_at_40s, coverage_at_60s, last_confirmation_s,
                             mission_time_s, steps_disconnected_maintained, min_lambda2_maintained, collisions]
  s53_uavs: [mission_time_s, last_confirmation_s, t_eta_0.1_s]
  s54_sensing: [mission_time_s, last_confirmation_s, t_eta_0.5_s]
  s55_sensor: [mission_time_s, last_confirmation_s, t_eta_0.1_s, false_confirmations]
  s56_range: [mission_time_s, deviation_mean, final_deviation, t_dev_0.01_s, steps_disconnected]
  s57_cooperation: [mission_time_s, uncertainty_at_60s, deviation_mean, final_deviation, t_dev_0.01_s]
  s60_burst_loss: [mission_time_s, last_confirmation_s, deviation_mean, deviation_max, radio_delivered_pct,
                   steps_disconnected_maintained, collisions]
  s61_partition: [mission_time_s, deviation_at_39s, deviation_max, t_reconverge_40_0.001_s]
  s61b_partition_range: [mission_time_s, deviation_at_39s, deviation_max, t_reconverge_40_0.001_s]
  s62_jamming: [mission_time_s, coverage_at_30s, coverage_at_60s, final_coverage, deviation_mean, radio_delivered_pct]
  s63_encodings: [mission_time_s, last_confirmation_s, unconfirmed_targets, deviation_mean, final_deviation,
                  false_confirmations]
  s64_radio_front: [mission_time_s, last_confirmation_s, unconfirmed_targets, deviation_mean, radio_bytes_per_step,
                    radio_delivered_pct, radio_delay_mean_steps]
