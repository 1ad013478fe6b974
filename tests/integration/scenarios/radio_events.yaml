# Equivalence over DDS with the link models on (tests/integration/CMakeLists.txt): Scenario 1 for
# 400 steps, disk model with a bitrate cap (two steps per share), a queue limit, a fixed
# delay, a partition, a cut and two jamming regions.
name: radio_events
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 400}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm:
  range_m: 1000
  delay_steps: 1
  link: {bitrate_bps: 400000, queue_limit_shares: 3, queue_limit_bytes: 40000}
  events:
    - {type: partition, start_s: 5, end_s: 15, groups: [[1, 2]]}
    - {type: cut, start_s: 20, end_s: 25, links: [[1, 3], [2, 4]], both_directions: false}
    - {type: jam, start_s: 0, end_s: 40, shape: disk, x_m: 0, y_m: 0, radius_m: 400, loss_prob: 1}
    - {type: jam, start_s: 10, end_s: 30, shape: rect, x_min_m: -1000, y_min_m: 0, x_max_m: 0, y_max_m: 1000, loss_prob: 0.5}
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
