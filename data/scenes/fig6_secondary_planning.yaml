# Paper Fig. 6(c): single-pass planning traps the vehicle. The A* route runs straight through a
# 3 m gap in a wall, but a strong static repulsion (k_rep 3, influence 2 m) holds the vehicle at
# the gap's mouth: a local minimum. Secondary planning marks the stagnation point as an obstacle,
# replans from where the vehicle stands and takes the wide passage at the top. Expected: reached,
# at least one local_minimum and one replan event.
map: ../maps/gap_trap.yaml
start: [3.0, 12.0]
goal: [33.0, 12.0]
planner:
  algorithm: improved-exp-weighted
  max_replans: 3
apf:
  k_rep: 3.0
  influence_radius_m: 2.0
