# Scenario 5 (Sec. 5.5): AMCT vs p_d in {0.6, 0.7, 0.9} x p_f in {0.2, 0.3, 0.4}; threshold 0.01.
# Random UAV positions and headings and random target cells per seed (Sec. 5.3-5.7).
name: scenario5
seed: 1
grid: {cells_x: 50, cells_y: 50, cell_size_m: 40}
time: {dt_s: 0.1, max_steps: 6000}
sensor: {radius_m: 60, p_detect: 0.9, p_false: 0.3}
comm: {range_m: 4000}
maps: {fusion: consensus}
connectivity: {mode: mst}
mission: {stop_uncertainty: 0.01}
team: {size: 5, placement: random, uavs: []}
targets: {count: 3, placement: random, cells: []}
