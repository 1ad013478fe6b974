# scenario2.yaml at the parameters of the calibration study (ours: launch/tools/calibrate.py,
# docs/RESULTS.md "Calibration"): the point closest to the paper's twelve confirmation
# times, 20 seeds per group, RMS distance 16.2 s. Written by calibrate.py --stage scenarios.
name: scenario2_calibrated
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 4000}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm: {range_m: 1000}
pheromone: {revisit: true, g_s: 0.5597, e_s: 0.2043, d_s: 0.5509, t0_s: 91.0897}
connectivity: {mode: mst}
mission: {stop_uncertainty: 0.01}
maps: {p_max: 0.7324, fusion: consensus}
planner: {lambda_b: 1.432, horizon: 2}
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
