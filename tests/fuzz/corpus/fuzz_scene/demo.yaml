# The demo (`ridgeline demo`, compiled into the executable): generated mountainous terrain with
# gullies, rocks and trees, a rover crossing it diagonally, three moving obstacles crossing its
# route, and a chase-camera replay. Every key is documented in docs/running.md, "Scene files".
name: demo
terrain:
  generator:
    seed: 7
    size_m: 64
    relief_m: 7
    wavelength_m: 48
    gullies: 3
    rocks_per_ha: 12
    trees_per_ha: 10
  cell_m: 0.5
  traversability:
    max_slope_deg: 28
start: [5.0, 6.0]
goal: [54.0, 52.0]
max_time_s: 240
vehicle:
  length_m: 1.2
  width_m: 0.8
  footprint_radius_m: 0.5
  max_speed_mps: 2.0
moving_obstacles:                # each crosses the planned route
  - {model: reciprocal, from: [18.0, 22.0], to: [18.0, 35.0], speed_mps: 0.8, radius_m: 0.6}
  - {model: sinusoidal, from: [25.0, 38.0], to: [39.0, 36.0], speed_mps: 0.6, radius_m: 0.6, amplitude_m: 1.5, wavelength_m: 8.0}
  - {model: reciprocal, from: [47.0, 58.0], to: [49.0, 49.0], speed_mps: 1.0, radius_m: 0.6}
render:
  cameras: [chase]
  every: 4
  width_px: 960
  height_px: 540
