# Scenario 7, Group B (Sec. 5.7): cooperative map merging (13). The paper gives no range; we use R_c = 1000 m so maps can disagree.
# Random UAV positions and headings and random target cells per seed (Sec. 5.3-5.7).
name: scenario7
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 6000}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm: {range_m: 1000}
maps: {fusion: consensus}
connectivity: {mode: mst}
mission: {stop_uncertainty: 0.1}
team: {size: 4, placement: random, uavs: []}
targets: {count: 3, placement: random, cells: []}
