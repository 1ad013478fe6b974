# Scenario 1, Group B (Sec. 5.1.2): no controllable revisit (the method of ref. [16]).
# Tables 1 and 2; Table 1's A_3 x = -180 is a typo for 180 (its cell is (30, 1)).
name: scenario1_revisit_off
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 4000}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm: {range_m: 4000}
pheromone: {revisit: false}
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
