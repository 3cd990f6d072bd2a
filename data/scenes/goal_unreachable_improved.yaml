# The same goal with the improved APF: the goal-distance factor |rho|^n switches the repulsion
# off at the goal and F_rep2 pulls towards it. Expected: reached.
map: ../maps/goal_obstacle.yaml
start: [3.0, 6.0]
goal: [15.0, 6.0]
mode: apf
planner:
  goal_tolerance_m: 0.2
apf:
  variant: improved
  k_rep: 2.0
  n: 1.0
