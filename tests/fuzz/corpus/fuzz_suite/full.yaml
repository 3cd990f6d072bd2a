name: t
defaults:
  overrides: {max_time_s: 120, vehicle: {footprint_radius_m: 0.4}}
  expect: {reaches_goal: true, min_clearance_static_m: 0.0, max_slope_deg: 30}
cases:
  - name: a
    scene: s.yaml
    seeds: [3, 4]
    routes:
      - {start: [3, 3], goal: [15, 15]}
      - {start: [15, 3], goal: [3, 15]}
  - scene: s.yaml
    overrides: {render: {enabled: false}, planner: {algorithm: astar}}
    expect: {time_to_goal_max_s: 1.0, max_slope_deg: null, replans_max: 2, path_length_within_pct: 5}
