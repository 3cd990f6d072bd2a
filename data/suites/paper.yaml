# The paper's local-planning experiments (Chen et al., Vehicles 2025, Figs. 6 and 7) as a suite:
# `ridgeline check data/suites/paper.yaml`. Flat 2D maps, so no slope or step expectations.
name: paper
defaults:
  expect:
    reaches_goal: true
    min_clearance_static_m: 0.0      # never touches an obstacle
cases:
  - scene: ../scenes/fig6_fusion.yaml
    expect: {replans_max: 0, path_length_within_pct: 10}
  - scene: ../scenes/fig6_secondary_planning.yaml
    expect: {replans_max: 3}
  - scene: ../scenes/fig6_apf_only.yaml        # the traditional APF alone stalls at the first strip
    expect: {reaches_goal: false}
  - scene: ../scenes/fig7_dynamic.yaml
    expect: {min_clearance_moving_m: 1.0, margin_violations_max: 0}
  - scene: ../scenes/goal_unreachable_traditional.yaml
    expect: {reaches_goal: false}
  - scene: ../scenes/goal_unreachable_improved.yaml
  - scene: ../scenes/sinusoidal_and_constant.yaml
    expect: {min_clearance_moving_m: 0.0}
