# The goal-unreachable (GNRON) case with traditional APF: a block 1 m beyond the goal keeps
# pushing the vehicle away from it, so it settles short of the goal. Expected: unreachable.
map: ../maps/goal_obstacle.yaml
start: [3.0, 6.0]
goal: [15.0, 6.0]
mode: apf
planner:
  goal_tolerance_m: 0.2
apf:
  variant: traditional
  k_rep: 2.0
