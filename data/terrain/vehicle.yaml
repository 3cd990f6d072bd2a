# A small ground vehicle (read by `ridgeline grid --vehicle`). Top-level keys other than the three
# below belong to other readers (the simulator's length_m, width_m, max_speed_mps, ...).
footprint_radius_m: 1.0   # circle covering the vehicle [m]
clearance_height_m: 2.0   # free height needed above the ground [m]
safety_margin_m: 0.5      # kept from static obstacles (the paper's 0.5 m) [m]
traversability:
  # Each feature costs 0 up to safe_, rises linearly to 1 at max_ and is lethal beyond.
  safe_slope_deg: 10
  max_slope_deg: 30
  safe_rise_m: 0.05       # step up
  max_rise_m: 0.3
  safe_drop_m: 0.1        # step down
  max_drop_m: 0.5
  safe_roughness_m: 0.02  # RMS residual of a local plane fit
  max_roughness_m: 0.15
  safe_gully_depth_m: 0.1
  max_gully_depth_m: 0.5
  slope_weight: 1.0
  step_weight: 1.0
  roughness_weight: 0.5
  gully_weight: 1.0
  roughness_radius_m: 0.5
  step_radius_m: 0.5
  gully_max_width_m: 2.0
  gully_min_depth_m: 0.1
  hole_fill_radius_m: 1.0
  unknown_policy: unknown # unknown | lethal | cost
  unknown_cost: 0.5
