# The other two motion models: a sinusoidal (erratic) obstacle weaving across the route and a
# constant-velocity one crossing it once. Expected: reached, margins kept.
map: ../maps/dynamic.yaml
start: [2.0, 10.0]
goal: [38.0, 10.0]
moving_obstacles:
  - {id: 1, model: sinusoidal, from: [12.0, 10.0], to: [26.0, 10.0], speed_mps: 0.7, radius_m: 0.5,
     amplitude_m: 3.0, wavelength_m: 7.0}
  - {id: 2, model: constant_velocity, from: [30.0, -2.0], to: [30.0, 20.0], speed_mps: 0.9, radius_m: 0.6,
     phase_s: -8.0}
