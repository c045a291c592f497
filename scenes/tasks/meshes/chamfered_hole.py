#!/usr/bin/env python3
"""Writes chamfered_hole.obj: a round fixture (radius 30 mm, 30 mm tall) with a blind bore of
radius 5.1 mm and 20 mm depth whose mouth has a 0.5 mm x 45 deg chamfer, as a closed triangle
mesh in metres. Frame: origin at the centre of the top face, z up (the bore's axis), so the
fixture lies below z = 0. The bore is a 96-gon whose flats are 5.1 mm * cos(pi/96) = 5.0997 mm
from the axis (0.3 um less than the circle). Run: python3 chamfered_hole.py > chamfered_hole.obj
"""
import math

SEGMENTS = 96
OUTER_M = 0.030
HEIGHT_M = 0.030
BORE_M = 0.0051
CHAMFER_M = 0.0005
DEPTH_M = 0.020

# The profile (r, z) from the bore's bottom centre round to the bottom's centre, the solid on
# the left when walking it: revolved about z, consecutive points make a band of quads.
PROFILE = [
    (0.0, -DEPTH_M),
    (BORE_M, -DEPTH_M),
    (BORE_M, -CHAMFER_M),
    (BORE_M + CHAMFER_M, 0.0),
    (OUTER_M, 0.0),
    (OUTER_M, -HEIGHT_M),
    (0.0, -HEIGHT_M),
]


def main():
    vertices = []
    index = {}

    def vertex(k, j):
        r, z = PROFILE[j]
        key = (0 if r == 0.0 else k % SEGMENTS, j)
        if key not in index:
            a = 2.0 * math.pi * key[0] / SEGMENTS
            vertices.append((r * math.cos(a), r * math.sin(a), z))
            index[key] = len(vertices)
        return index[key]

    faces = []
    for j in range(len(PROFILE) - 1):
        for k in range(SEGMENTS):
            a, b = vertex(k, j), vertex(k + 1, j)
            c, d = vertex(k + 1, j + 1), vertex(k, j + 1)
            for tri in ((a, b, c), (a, c, d)):
                if len(set(tri)) == 3:
                    faces.append(tri)
    print("# chamfered_hole.obj, written by chamfered_hole.py (see its docstring)")
    for x, y, z in vertices:
        print(f"v {x:.9f} {y:.9f} {z:.9f}")
    for a, b, c in faces:
        print(f"f {a} {b} {c}")


if __name__ == "__main__":
    main()
