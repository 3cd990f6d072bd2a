# Every scene key with its default value and unit (see docs/running.md, "Scene files"). Running it gives
# the default fusion on the dynamic map with one reciprocal obstacle. A test checks that the values
# below are the library's defaults, so this file cannot drift from the code.
map: ../maps/dynamic.yaml          # required: map_server YAML or Moving AI .map (relative to this file)
# elevation: hill.asc              # optional ESRI ASCII elevation [m] on the map's geometry
# slope: slope.asc                 # optional ESRI ASCII slope [deg] (else derived from elevation)
start: [2.0, 10.0]                 # required [x, y] m, map frame
goal: [38.0, 10.0]                 # required [x, y] m
# start_heading_deg: 0             # default: facing the first sub-goal
mode: fusion                       # fusion | apf | dwa
dt_s: 0.1                          # s
max_time_s: 300.0                  # s
vehicle:
  length_m: 1.0
  width_m: 0.6
  footprint_radius_m: 0.3          # m, the disc used for clearances
  max_speed_mps: 1.5
  max_accel_mps2: 1.0
  max_turn_rate_degps: 68.75493541569879   # 1.2 rad/s
  slope_slowdown_start_deg: 8.0
  max_slope_deg: 30.0
  min_slope_speed_factor: 0.25
  max_climb_deg: 25.0              # direction-aware: a move climbing, descending or rolling beyond max_* is forbidden
  safe_climb_deg: 10.0             # between safe_* and max_* it costs a ramp from 0 to 1
  max_descent_deg: 25.0
  safe_descent_deg: 10.0
  max_roll_deg: 20.0
  safe_roll_deg: 8.0
  mass_kg: 200.0                   # energy objective
  rolling_resistance_coeff: 0.05
  descent_recovery_fraction: 0.0
planner:
  algorithm: improved-exp-weighted # astar | improved-heuristic | exp-weighted | improved-exp-weighted
  heuristic: euclidean             # euclidean | octile
  exp_weight: normalized           # normalized | literal
  connectivity: 8                  # 4 | 8 | 16
  objective: distance              # distance | time | energy (anything but distance is direction-aware)
  direction_aware: false           # plan and drive by pitch and roll along each move
  corner_cutting: false
  turn_cost_m_per_rad: 0.0         # m of straight driving per radian of heading change (0: none)
  cost_weight: 1.0
  unknown: lethal                  # lethal | free | cost
  subgoal_radius_m: 1.0
  goal_tolerance_m: 0.3
  route_lookahead_m: 2.5
  plan_clearance_extra_m: 0.4
  stagnation_window_s: 4.0
  stagnation_window_avoiding_s: 12.0
  min_progress_m: 0.5
  max_replans: 6
  mark_radius_m: 1.0
  mark_ahead_m: 1.5
  oscillation_factor: 3.0          # a local minimum is "oscillation" above this x min_progress_m driven
  goal_braking_fraction: 0.5       # approach the goal braking at this fraction of max_accel_mps2
apf:
  profile: default                 # default | paper (the equations as printed; sets the other keys' defaults)
  variant: improved                # improved | traditional
  k_att: 1.0
  k_rep: 0.5
  influence_radius_m: 1.5          # lambda, from the footprint
  n: 1.0                           # exponent of |rho|^n
  attraction_saturation_m: 3.0
  goal_factor_saturation_m: 5.0
  k_rep_moving: 4.0
  moving_influence_radius_m: 3.0
safety:
  static_margin_m: 0.5
  moving_margin_m: 1.0
  threat_horizon_s: 4.0
  threat_buffer_m: 0.5
  filter: true
  filter_horizon_s: 4
  filter_step_s: 0.25
  filter_buffer_m: 0.1
  filter_comfort_m: 0.3     # room preferred beyond margin + buffer when some command keeps it
  filter_turn_gate_deg: 30.0       # a rollout turns on the spot first beyond this heading error
  filter_fan_headings: 16          # alternative headings of the fan (even, 4-64), 4 speeds each
  predict_with_model: false         # true: predicted by the obstacles' true motion models (an oracle)
  predict_turn_back: true
  turn_back_margin_m: 1.0
  predict_turn_rate: true
  prediction_sigmas: 0.5
  predict_weave: true
  weave_margin_m: 0.75
  predict_turn_points: true
  predict_patrol: true             # a track seen to turn back at two places patrols between them
  predict_weave_path: true         # a track whose path fits a sinusoid goes on along it
dwa:                               # mode dwa: the dynamic window approach instead of the APF
  speed_samples: 7                 # speeds sampled across the window
  turn_samples: 15                 # turn rates sampled
  heading_weight: 0.8              # objective: heading + clearance + velocity terms, each in [0, 1]
  clearance_weight: 0.4
  velocity_weight: 0.3
  clearance_cap_m: 1.5             # the clearance term saturates this far beyond the margins
  horizon_s: 2.5                   # arcs held this long (at most safety.filter_horizon_s)
sensing:
  observed: true                   # false: the planner reads the obstacles' true positions and velocities
  range_m: 15.0                    # obstacles whose centre is this close are measured
  rate_hz: 10.0                    # measurements per second
  position_noise_m: 0.05           # standard deviation per axis
  accel_noise_mps2: 1.0            # the filter's process noise (white acceleration)
  track_timeout_s: 1.0             # a track not measured for this long is dropped
  seed: 1                          # measurement noise
moving_obstacles:
  - id: 1                          # default: its index in the list
    model: reciprocal              # reciprocal | sinusoidal | constant_velocity
    from: [20.0, 4.0]              # required [x, y] m
    to: [20.0, 16.0]               # required [x, y] m
    speed_mps: 0.8                 # along from -> to
    radius_m: 0.5
    amplitude_m: 1.0               # sinusoidal only
    wavelength_m: 6.0              # sinusoidal only
    phase_s: 0.0                   # time offset
