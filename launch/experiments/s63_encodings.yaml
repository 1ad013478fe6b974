# Issue 10 (ours): what goes on the wire. Scenario 1 with each share encoding
# (comm.encoding.kind, docs/CONFIG.md "Share encodings") against float32 with the same
# fusion: consensus (13) for float32 / int8 / delta8 / delta16, evidence for observations
# only (which needs it) and its reference float32. Lossless links, and 20% i.i.d. loss,
# under which a delta copy goes stale until the sender's next keyframe (keyframes every 10
# shares; stale copies left out or fused as they are: comm.encoding.stale_copy).
# Bytes per share of each encoding: swarm_bench_encodings (docs/PERFORMANCE.md).
# Without loss int8 and delta8 (int16 and delta16) hand the receivers the same maps (the
# runs are identical, byte for byte), so the dense kinds are run only with loss. A
# radio-preset dimension (the links session's comm.radio) is a sweep over every group:
#   sweep: {comm.radio: [sik_telemetry, esp_now, lora_sf7, wifi_80211a]}
name: s63_encodings
title: "Issue 10 (ours): share encodings against float32, Scenario 1"
section: "ours"
scenario: launch/scenarios/scenario1.yaml
runs: 100
set: [comm.encoding.keyframe_every=10]
groups:
  - label: A float32
    set: [comm.encoding.kind=float32]
  - label: B delta16
    set: [comm.encoding.kind=delta16]
  - label: C delta8
    set: [comm.encoding.kind=delta8]
  - label: D float32 evidence
    set: [comm.encoding.kind=float32, maps.fusion=evidence]
  - label: E observations evidence
    set: [comm.encoding.kind=observations, maps.fusion=evidence]
  - label: F float32 loss 0.2
    set: [comm.encoding.kind=float32, comm.loss_prob=0.2]
  - label: G int8 loss 0.2
    set: [comm.encoding.kind=int8, comm.loss_prob=0.2]
  - label: H delta8 exclude loss 0.2
    set: [comm.encoding.kind=delta8, comm.encoding.stale_copy=exclude, comm.loss_prob=0.2]
  - label: I delta8 fuse loss 0.2
    set: [comm.encoding.kind=delta8, comm.encoding.stale_copy=fuse, comm.loss_prob=0.2]
  - label: J delta16 fuse loss 0.2
    set: [comm.encoding.kind=delta16, comm.encoding.stale_copy=fuse, comm.loss_prob=0.2]
metrics: [mission_time_s, last_confirmation_s, unconfirmed_targets, deviation_mean, deviation_max, final_deviation,
          false_confirmations, t_dev_0.01_s]
series: [avg_uncertainty, deviation]
plots:
  bars: [mission_time_s, deviation_mean]
  series: [avg_uncertainty, deviation]
