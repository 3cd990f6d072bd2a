#!/usr/bin/env python3
"""Generates the small maps of data/maps/ used by the example scenes of data/scenes/.

Each map is a map_server pair (PGM + YAML, 0.5 m cells, origin at (0, 0)); obstacles are given as
rectangles in metres [x0, x1) x [y0, y1). Run from the repository root: python3 scripts/make_scene_maps.py
"""
import math
import os

RES = 0.5
OUT = os.path.join(os.path.dirname(__file__), "..", "data", "maps")


def write_map(name, width_m, height_m, rects, comment):
    w, h = int(round(width_m / RES)), int(round(height_m / RES))
    free = [[True] * w for _ in range(h)]  # [row from the bottom][column]
    for (x0, x1, y0, y1) in rects:
        for y in range(h):
            for x in range(w):
                cx, cy = (x + 0.5) * RES, (y + 0.5) * RES
                if x0 <= cx < x1 and y0 <= cy < y1:
                    free[y][x] = False
    with open(os.path.join(OUT, name + ".pgm"), "wb") as f:
        f.write(b"P5\n# %s\n%d %d\n255\n" % (comment.encode(), w, h))
        for y in reversed(range(h)):  # the image's top row is the grid's last row
            f.write(bytes(254 if free[y][x] else 0 for x in range(w)))
    with open(os.path.join(OUT, name + ".yaml"), "w") as f:
        f.write("# %s\n" % comment)
        f.write("image: %s.pgm\nresolution: %g\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n" % (name, RES))


def write_hill(name, width_m, height_m):
    w, h = int(round(width_m / RES)), int(round(height_m / RES))
    with open(os.path.join(OUT, name + ".asc"), "w") as f:
        f.write("ncols %d\nnrows %d\nxllcorner 0\nyllcorner 0\ncellsize %g\nNODATA_value -9999\n" % (w, h, RES))
        for y in reversed(range(h)):
            row = []
            for x in range(w):
                cx, cy = (x + 0.5) * RES, (y + 0.5) * RES
                # A ridge across the route: a Gaussian ridge 3 m high (slopes up to about 24 deg), 4 m wide, centred at x = 15.
                z = 3.0 * math.exp(-((cx - 15.0) ** 2) / (2 * 4.0 ** 2)) + 0.05 * cy
                row.append("%.3f" % z)
            f.write(" ".join(row) + "\n")


os.makedirs(OUT, exist_ok=True)
# Figure 6 (a, b): two long strip-shaped barriers across the straight line from start to goal.
write_map("strips", 36, 24, [(12, 13, 4, 24), (23, 24, 0, 20)],
          "two long strip barriers: APF alone stalls, the A* sub-goals lead round")
# Figure 6 (c): a wall with a narrow gap on the straight line, a wide passage at the top.
write_map("gap_trap", 36, 24, [(17, 18, 0, 10.5), (17, 18, 13.5, 19)],
          "a wall with a 3 m gap (a local minimum under strong repulsion) and a 5 m passage at the top")
# Figure 7: scattered blocks off the route, room for three moving obstacles.
write_map("dynamic", 40, 20, [(8, 10, 1, 5), (14, 17, 14, 18), (26, 29, 2, 6), (34, 36, 14, 18)],
          "scattered blocks beside a straight route, for moving obstacles")
# The goal-unreachable (GNRON) case: a block 1 m beside the goal.
write_map("goal_obstacle", 20, 12, [(16, 18, 4.5, 7.5)],
          "a block 1 m beyond the goal: traditional APF repulsion keeps the vehicle from it")
# Terrain: an open map with an elevation ridge to drive over.
write_map("open_terrain", 30, 16, [(8, 10, 11, 14)], "open ground with one block; see hill.asc")
write_hill("hill", 30, 16)
