#!/usr/bin/env python3
"""Writes the tessellated unit spheres of cases/thermal (H5, concentric spheres).

An icosahedron subdivided `level` times, vertices pushed onto the unit sphere:
  sphere<level>_out.obj  faces counter-clockwise seen from outside (normals outward)
  sphere<level>_in.obj   the same faces reversed (normals inward, for the outer shell)
and prints each tessellation's area as a fraction of the sphere's (4 pi), which is what the
case READMEs quote. Usage: scripts/make-spheres.py [LEVEL ...]   (default 1 2)
"""
import math
import os
import sys


def icosphere(level):
    t = (1.0 + math.sqrt(5.0)) / 2.0
    verts = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
             (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]

    def unit(v):
        n = math.sqrt(sum(c * c for c in v))
        return tuple(c / n for c in v)

    verts = [unit(v) for v in verts]
    for _ in range(level):
        cache = {}

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                cache[key] = len(verts)
                verts.append(unit(tuple((verts[a][k] + verts[b][k]) / 2 for k in range(3))))
            return cache[key]

        nxt = []
        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nxt += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = nxt
    return verts, faces


def area(verts, faces):
    total = 0.0
    for a, b, c in faces:
        p, q, r = verts[a], verts[b], verts[c]
        u = [q[k] - p[k] for k in range(3)]
        v = [r[k] - p[k] for k in range(3)]
        x = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
        total += 0.5 * math.sqrt(sum(c * c for c in x))
    return total


def write(path, verts, faces, inward):
    with open(path, "w") as f:
        f.write("# unit icosphere, %d faces, normals %s (scripts/make-spheres.py)\n"
                % (len(faces), "inward" if inward else "outward"))
        for v in verts:
            f.write("v %.17g %.17g %.17g\n" % v)
        for a, b, c in faces:
            f.write("f %d %d %d\n" % ((a + 1, c + 1, b + 1) if inward else (a + 1, b + 1, c + 1)))


def main():
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases", "thermal")
    for level in [int(a) for a in sys.argv[1:]] or [1, 2]:
        verts, faces = icosphere(level)
        for inward in (False, True):
            write(os.path.join(here, "sphere%d_%s.obj" % (level, "in" if inward else "out")),
                  verts, faces, inward)
        print("level %d: %d faces, area %.6f of 4 pi" % (level, len(faces), area(verts, faces) / (4 * math.pi)))


if __name__ == "__main__":
    main()
