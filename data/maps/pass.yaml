# map_server map of a mountain pass, 0.5 m cells (80 m x 50 m); see data/README.md
image: pass.pgm
resolution: 0.5
origin: [0.0, 0.0, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
mode: trinary
