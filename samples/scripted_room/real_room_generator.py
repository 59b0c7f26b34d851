#!/usr/bin/env python3
"""Writes real_room.ply: the real geometry of the AR room (data/ar/ar_room_warm_lamp.json,
"environment"), as a room scan would give it: the floor (x in [-3, 3], y in [-2.5, 2.5], z = 0),
the table (a 1 x 0.6 x 0.75 m box at (-2, 1.6), turned by 10 degrees about Z), the cabinet
(0.6 x 0.5 x 1 m at (2.4, -1.9)) and the ball (radius 0.3 m at (-2.3, -1.8, 0.3)). The walls and
the ceiling are left out so the free camera sees the room from above. Surfaces are gridded
densely enough (floor every 12.5 cm, table and cabinet tops every 3-4 cm) for plane detection,
which works on the mesh's vertices (lumis/lua/behaviour_scene.hpp scenePlanes), to find the floor
and both tops. Binary little-endian PLY, metres, Z up.

Run: python3 samples/scripted_room/real_room_generator.py samples/scripted_room/real_room.ply
"""
import math
import struct
import sys

vertices = []
triangles = []


def grid(corner, u, v, nu, nv):
    """(nu + 1) x (nv + 1) vertices over corner + s u + t v, two triangles per cell (u x v faces out)."""
    base = len(vertices)
    for j in range(nv + 1):
        for i in range(nu + 1):
            s, t = i / nu, j / nv
            vertices.append(tuple(corner[k] + s * u[k] + t * v[k] for k in range(3)))
    for j in range(nv):
        for i in range(nu):
            a = base + j * (nu + 1) + i
            b, c = a + 1, a + nu + 1
            triangles.append((a, b, c + 1))
            triangles.append((a, c + 1, c))


def box(centre, size, turn_deg, top_cells):
    """The top (gridded) and the four sides (one strip of quads each) of a box standing on z = 0."""
    cx, cy, _ = centre
    sx, sy, sz = size
    a = math.radians(turn_deg)
    ex = (math.cos(a) * sx, math.sin(a) * sx, 0.0)
    ey = (-math.sin(a) * sy, math.cos(a) * sy, 0.0)
    corner = (cx - 0.5 * ex[0] - 0.5 * ey[0], cy - 0.5 * ex[1] - 0.5 * ey[1], 0.0)
    top = (corner[0], corner[1], sz)
    grid(top, ex, ey, top_cells[0], top_cells[1])
    up = (0.0, 0.0, sz)
    neg = lambda w: tuple(-x for x in w)
    add = lambda p, w: tuple(p[k] + w[k] for k in range(3))
    # Sides, counter-clockwise seen from outside: along u, then up.
    grid(corner, ex, up, top_cells[0], 1)
    grid(add(corner, ex), ey, up, top_cells[1], 1)
    grid(add(add(corner, ex), ey), neg(ex), up, top_cells[0], 1)
    grid(add(corner, ey), neg(ey), up, top_cells[1], 1)


def ball(centre, radius, rings=10, segments=16):
    base = len(vertices)
    for r in range(1, rings):
        theta = math.pi * r / rings
        for s in range(segments):
            phi = 2 * math.pi * s / segments
            vertices.append((centre[0] + radius * math.sin(theta) * math.cos(phi),
                             centre[1] + radius * math.sin(theta) * math.sin(phi),
                             centre[2] + radius * math.cos(theta)))
    top, bottom = len(vertices), len(vertices) + 1
    vertices.append((centre[0], centre[1], centre[2] + radius))
    vertices.append((centre[0], centre[1], centre[2] - radius))
    ring = lambda r, s: base + r * segments + s % segments
    for s in range(segments):
        triangles.append((top, ring(0, s), ring(0, s + 1)))
        triangles.append((bottom, ring(rings - 2, s + 1), ring(rings - 2, s)))
        for r in range(rings - 2):
            triangles.append((ring(r, s), ring(r + 1, s), ring(r + 1, s + 1)))
            triangles.append((ring(r, s), ring(r + 1, s + 1), ring(r, s + 1)))


grid((-3.0, -2.5, 0.0), (6.0, 0.0, 0.0), (0.0, 5.0, 0.0), 48, 40)
box((-2.0, 1.6, 0.375), (1.0, 0.6, 0.75), 10.0, (25, 15))
box((2.4, -1.9, 0.5), (0.6, 0.5, 1.0), 0.0, (20, 17))
ball((-2.3, -1.8, 0.3), 0.3)

with open(sys.argv[1], "wb") as f:
    f.write(("ply\nformat binary_little_endian 1.0\n"
             "comment the AR room's floor, table, cabinet and ball (samples/scripted_room/real_room_generator.py)\n"
             f"element vertex {len(vertices)}\nproperty float x\nproperty float y\nproperty float z\n"
             f"element face {len(triangles)}\nproperty list uchar int vertex_indices\nend_header\n").encode())
    for v in vertices:
        f.write(struct.pack("<3f", *v))
    for t in triangles:
        f.write(struct.pack("<B3i", 3, *t))
print(f"{sys.argv[1]}: {len(vertices)} vertices, {len(triangles)} triangles")
