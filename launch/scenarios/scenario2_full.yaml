# Scenario 2, Group B (Sec. 5.2.2): every link in range is maintained (the method of ref. [26]).
# Tables 1 and 2 as Scenario 1 (A_3 at cell (30, 1)).
name: scenario2_full
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 4000}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm: {range_m: 1000}
pheromone: {revisit: true}
connectivity: {mode: full}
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
