# Paper Fig. 6(a): traditional APF alone, attracted by the goal, on a map of long strip barriers.
# Expected: it stalls in front of the first barrier (a local minimum) -> status unreachable.
map: ../maps/strips.yaml
start: [3.0, 12.0]        # [x, y] metres, map frame
goal: [33.0, 12.0]
mode: apf                 # APF straight at the goal: no global plan, no secondary planning
apf:
  variant: traditional
