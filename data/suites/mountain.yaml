# An offline terrain test suite (docs/running.md, "Test suites"): `ridgeline check data/suites/mountain.yaml`.
# Every case must reach its goal, keep the vehicle's footprint off lethal ground and outside the
# safety margins, and stay on ground the vehicle can drive.
name: mountain
defaults:
  expect:
    reaches_goal: true
    time_to_goal_max_s: 200
    min_clearance_static_m: 0.0        # the footprint never touches a lethal cell
    min_clearance_moving_m: 0.5
    max_slope_deg: 28
    max_step_m: 0.4
    path_length_within_pct: 10         # driven route at most 10 % longer than the first A* plan
    replans_max: 3
cases:
  # The demo terrain regenerated from several seeds.
  - name: demo
    scene: ../scenes/demo.yaml
    seeds: [7, 11, 12]
  # The demo vehicle slowed down and made wider.
  - name: demo_wide_slow
    scene: ../scenes/demo.yaml
    overrides:
      vehicle: {footprint_radius_m: 0.7, max_speed_mps: 1.2}
    expect:
      time_to_goal_max_s: 150
  # The shipped LAS scan, three routes across it.
  - name: scan
    scene: ../scenes/mountain_scan.yaml
    routes:
      - {start: [6.0, 6.0], goal: [72.0, 70.0]}
      - {start: [10.0, 72.0], goal: [62.0, 20.0]}
      - {start: [40.0, 4.0], goal: [40.0, 76.0]}
    expect:
      # Route 1 crosses the 28 m patrol line of obstacle 1, whose ends the vehicle has not seen,
      # and keeps the whole moving margin from wherever a reversal could put it: it circles there
      # until the line is clear (15.9 % longer than the plan; 3 % shorter when a reversal could
      # cost half the margin, before 2026-12-18).
      path_length_within_pct: 20
  # The paper's dynamic-obstacle experiment on a flat 2D map.
  - name: fig7_dynamic
    scene: ../scenes/fig7_dynamic.yaml
    expect:                            # a flat map has no slope or step layer
      max_slope_deg: null
      max_step_m: null
