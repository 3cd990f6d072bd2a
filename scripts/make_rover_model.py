#!/usr/bin/env python3
"""Writes data/models/rover.obj (+ rover.mtl): the default vehicle model of the replay renderer.

A six-wheeled rover in its own frame: +x forward, +y left, +z up, the origin on the ground under
the centre, about 1 m long. The renderer scales it to the vehicle's length and width. Run it from
the repository root: python3 scripts/make_rover_model.py
"""
import math
import os

out_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "models")
vertices = []   # (x, y, z)
normals = []    # (x, y, z)
groups = []     # (material, [faces of (vertex, normal) index triples])


def add_box(material, x0, x1, y0, y1, z0, z1):
    faces = []
    corner = lambda i, j, k: (x1 if i else x0, y1 if j else y0, z1 if k else z0)
    sides = [  # normal, four corners counter-clockwise seen from outside
        ((1, 0, 0), [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)]),
        ((-1, 0, 0), [(0, 1, 0), (0, 0, 0), (0, 0, 1), (0, 1, 1)]),
        ((0, 1, 0), [(1, 1, 0), (0, 1, 0), (0, 1, 1), (1, 1, 1)]),
        ((0, -1, 0), [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)]),
        ((0, 0, 1), [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]),
        ((0, 0, -1), [(0, 1, 0), (1, 1, 0), (1, 0, 0), (0, 0, 0)]),
    ]
    for n, quad in sides:
        normals.append(n)
        ni = len(normals)
        ids = []
        for c in quad:
            vertices.append(corner(*c))
            ids.append(len(vertices))
        faces.append([(ids[0], ni), (ids[1], ni), (ids[2], ni)])
        faces.append([(ids[0], ni), (ids[2], ni), (ids[3], ni)])
    groups.append((material, faces))


def add_wheel(material, cx, cy, cz, radius, width, segments=20):
    """A cylinder whose axis is the y axis."""
    faces = []
    y0, y1 = cy - width / 2, cy + width / 2
    ring0, ring1 = [], []
    for s in range(segments):
        a = 2 * math.pi * s / segments
        vertices.append((cx + radius * math.cos(a), y0, cz + radius * math.sin(a)))
        ring0.append(len(vertices))
        vertices.append((cx + radius * math.cos(a), y1, cz + radius * math.sin(a)))
        ring1.append(len(vertices))
        normals.append((math.cos(a), 0, math.sin(a)))
    first_normal = len(normals) - segments + 1
    for s in range(segments):
        t = (s + 1) % segments
        na, nb = first_normal + s, first_normal + t
        # Counter-clockwise seen from outside, as the normals point (the renderer's own normals
        # come from the winding: it reads models through terrain::read_mesh).
        faces.append([(ring0[s], na), (ring1[t], nb), (ring0[t], nb)])
        faces.append([(ring0[s], na), (ring1[s], na), (ring1[t], nb)])
    for ring, ny in ((ring0, -1), (ring1, 1)):
        normals.append((0, ny, 0))
        n = len(normals)
        for s in range(1, segments - 1):
            tri = [(ring[0], n), (ring[s], n), (ring[s + 1], n)]
            faces.append(tri if ny < 0 else tri[::-1])
    groups.append((material, faces))


def add_arrow(material, z0, z1):
    """A flat prism shaped like an arrow pointing along +x, on the deck: shows the heading."""
    outline = [(0.40, 0.0), (0.05, 0.20), (0.05, 0.08), (-0.30, 0.08), (-0.30, -0.08), (0.05, -0.08), (0.05, -0.20)]
    faces = []
    normals.append((0, 0, 1))
    n_up = len(normals)
    top = []
    for x, y in outline:
        vertices.append((x, y, z1))
        top.append(len(vertices))
    # the arrow is not convex: head triangle plus shaft rectangle
    faces.append([(top[0], n_up), (top[1], n_up), (top[6], n_up)])
    faces.append([(top[2], n_up), (top[3], n_up), (top[4], n_up)])
    faces.append([(top[2], n_up), (top[4], n_up), (top[5], n_up)])
    for i in range(len(outline)):
        j = (i + 1) % len(outline)
        (xa, ya), (xb, yb) = outline[i], outline[j]
        nx, ny = yb - ya, -(xb - xa)
        length = math.hypot(nx, ny)
        normals.append((-nx / length, -ny / length, 0))
        n = len(normals)
        vertices.extend([(xa, ya, z0), (xb, yb, z0), (xb, yb, z1), (xa, ya, z1)])
        v = len(vertices)
        faces.append([(v - 3, n), (v - 1, n), (v - 2, n)])
        faces.append([(v - 3, n), (v, n), (v - 1, n)])
    groups.append((material, faces))


# wheels: three per side
for x in (-0.36, 0.0, 0.36):
    for y in (-0.31, 0.31):
        add_wheel("tyre", x, y, 0.13, 0.13, 0.10)
# rocker beams and chassis
add_box("frame", -0.42, 0.42, -0.27, -0.24, 0.12, 0.20)
add_box("frame", -0.42, 0.42, 0.24, 0.27, 0.12, 0.20)
add_box("body", -0.46, 0.46, -0.23, 0.23, 0.18, 0.40)
# light deck on top with the dark heading arrow
add_box("deck", -0.48, 0.48, -0.25, 0.25, 0.40, 0.43)
add_arrow("arrow", 0.43, 0.445)
# mast with a camera head at the front
add_box("frame", 0.30, 0.35, -0.025, 0.025, 0.43, 0.70)
add_box("camera", 0.26, 0.40, -0.08, 0.08, 0.70, 0.77)

materials = {
    "tyre": (0.12, 0.12, 0.13),
    "frame": (0.35, 0.36, 0.38),
    "body": (0.86, 0.87, 0.88),
    "deck": (0.96, 0.96, 0.94),
    "arrow": (0.10, 0.10, 0.12),
    "camera": (0.20, 0.20, 0.22),
}

with open(os.path.join(out_dir, "rover.mtl"), "w") as f:
    f.write("# Materials of rover.obj (generated by scripts/make_rover_model.py)\n")
    for name, (r, g, b) in materials.items():
        f.write(f"newmtl {name}\nKa 0 0 0\nKd {r:.3f} {g:.3f} {b:.3f}\nKs 0 0 0\nd 1\nillum 1\n\n")

with open(os.path.join(out_dir, "rover.obj"), "w") as f:
    f.write("# A six-wheeled rover: +x forward, +y left, +z up, metres, about 1 m long.\n")
    f.write("# Generated by scripts/make_rover_model.py; do not edit by hand.\n")
    f.write("mtllib rover.mtl\n")
    for v in vertices:
        f.write("v %.4f %.4f %.4f\n" % v)
    for n in normals:
        f.write("vn %.4f %.4f %.4f\n" % n)
    for i, (material, faces) in enumerate(groups):
        f.write(f"g part{i}\nusemtl {material}\n")
        for face in faces:
            f.write("f " + " ".join(f"{v}//{n}" for v, n in face) + "\n")
print(f"wrote {len(vertices)} vertices, {sum(len(f) for _, f in groups)} triangles to {out_dir}")
