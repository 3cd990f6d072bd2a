# a wall with a 3 m gap (a local minimum under strong repulsion) and a 5 m passage at the top
image: gap_trap.pgm
resolution: 0.5
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
