# Issue 10: the bandwidth-accuracy front. Scenario 1 with each share encoding under each
# radio preset (comm.radio: log-distance path loss, fragments, a bitrate cap with a
# transmit queue of 8 shares; docs/CONFIG.md "Radio presets"), against the same encodings
# on the paper's ideal disk radio (s63_encodings). R_c stays 4000 m (the planner's disks
# never bind in Scenario 1); the presets decide the deliveries. observations needs
# evidence fusion (its float32 reference is group C). A mission still running at 300 s
# (time.max_steps 3000) ends at the step limit and counts as such.
name: s64_radio_front
title: "Issue 10: encodings under radio presets (Scenario 1)"
section: "10.4"
scenario: launch/scenarios/scenario1.yaml
runs: 100
set: [comm.encoding.keyframe_every=10, time.max_steps=3000]
groups:
  - label: A float32
    set: [comm.encoding.kind=float32]
  - label: B delta16
    set: [comm.encoding.kind=delta16]
  - label: C float32 evidence
    set: [comm.encoding.kind=float32, maps.fusion=evidence]
  - label: D observations evidence
    set: [comm.encoding.kind=observations, maps.fusion=evidence]
sweep:
  comm.radio: [sik_telemetry, esp_now, lora_sf7, wifi_80211a]
sweep_names: {comm.radio: radio}
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, deviation_mean, final_deviation,
          radio_bytes_per_step, radio_delivered_pct, radio_delay_mean_steps, false_confirmations]
series: [avg_uncertainty, deviation]
plots:
  bars: [mission_time_s, deviation_mean, radio_bytes_per_step]
  series: [deviation]
