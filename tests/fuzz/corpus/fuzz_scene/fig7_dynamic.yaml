# Paper Fig. 7: three moving obstacles cross the global route diagonally, longitudinally and
# laterally (reciprocal motion, 0.6-1.0 m/s). Expected: each is detected ahead of time and
# avoided with the 1.0 m moving / 0.5 m static margins kept, the vehicle returns to its route and
# reaches the goal.
map: ../maps/dynamic.yaml
start: [2.0, 10.0]
goal: [38.0, 10.0]
planner:
  algorithm: improved-exp-weighted
safety:
  static_margin_m: 0.5
  moving_margin_m: 1.0
moving_obstacles:
  - {id: 1, model: reciprocal, from: [8.0, 16.0], to: [16.0, 4.0], speed_mps: 0.8, radius_m: 0.5}   # diagonal
  - {id: 2, model: reciprocal, from: [19.0, 10.0], to: [25.0, 10.0], speed_mps: 0.6, radius_m: 0.5} # longitudinal
  - {id: 3, model: reciprocal, from: [31.0, 3.0], to: [31.0, 17.0], speed_mps: 1.0, radius_m: 0.5}  # lateral
