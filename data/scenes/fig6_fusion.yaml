# Paper Fig. 6(b): the A*-APF fusion on the same strips: the pruned inflection points of the
# improved exponential-weighted A* are the APF's sub-goals. Expected: reached, no replan needed.
map: ../maps/strips.yaml
start: [3.0, 12.0]
goal: [33.0, 12.0]
mode: fusion
planner:
  algorithm: improved-exp-weighted
