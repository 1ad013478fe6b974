# Equivalence over DDS with the link models on (tests/integration/CMakeLists.txt): Scenario 1 for
# 400 steps with the esp_now preset (log-distance path loss, shadowing, 250 B fragments,
# 1 Mbit/s cap and a queue), a Gilbert-Elliott overlay, i.i.d. loss and asymmetric pairs.
name: radio_preset
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 400}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm:
  range_m: 1000
  loss_prob: 0.05
  radio: esp_now
  link:
    shadowing_sigma_db: 6
    queue_limit_shares: 4
    ge_p: 0.05
    ge_r: 0.3
    ge_h: 0.1
    ge_k: 0.98
    pairs:
      - {src: 1, dst: 2, extra_path_loss_db: 10, loss_prob: 0.1}
      - {src: 3, dst: 4, extra_path_loss_db: 6}
pheromone: {revisit: true}
connectivity: {mode: mst}
mission: {stop_uncertainty: 0.01}
team:
  size: 4
  placement: table
  uavs:
    - {m: 10, n: 1, heading_deg: 45}
    - {m: 20, n: 1, heading_deg: 135}
    - {m: 30, n: 1, heading_deg: 45}
    - {m: 40, n: 1, heading_deg: 135}
targets:
  count: 3
  placement: table
  cells:
    - {m: 10, n: 10}
    - {m: 10, n: 40}
    - {m: 40, n: 10}
