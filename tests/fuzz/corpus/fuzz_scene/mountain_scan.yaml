# A real-format scan: the shipped 80 m LAS point cloud of mountain terrain, gridded at 0.5 m, with
# two moving obstacles. `ridgeline run data/scenes/mountain_scan.yaml --out out/scan`.
name: mountain_scan
terrain:
  file: ../terrain/mountain_80m.las
  cell_m: 0.5
  vehicle: ../terrain/vehicle.yaml     # terrain limits (slope, step, roughness, gully)
start: [6.0, 6.0]
goal: [72.0, 70.0]
max_time_s: 300
vehicle:
  length_m: 1.2
  width_m: 0.8
  footprint_radius_m: 0.5
  max_speed_mps: 2.0
moving_obstacles:
  - {model: reciprocal, from: [25.0, 45.0], to: [45.0, 25.0], speed_mps: 0.8, radius_m: 0.6}
  - {model: constant_velocity, from: [70.0, 40.0], to: [40.0, 70.0], speed_mps: 0.5, radius_m: 0.5}
render:
  cameras: [chase, top]
  every: 5
