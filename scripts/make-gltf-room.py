#!/usr/bin/env python3
"""Writes cases/gltf_room/room.gltf: a meeting room as an architect's tool exports it, glTF 2.0,
y up, in centimetres (the root node scaled by 0.01). Nodes: the room's floor, ceiling and four
walls facing in; a table (top and four legs) and a cabinet, each a closed box facing out; a
globe of 1 280 facets on the cabinet.
Materials: carpet, paint, oak, laminate. Usage: scripts/make-gltf-room.py"""
import base64
import importlib.util
import json
import os
import struct


def quad(a, b, c, d):
    return [a, b, c, d]


def box(x0, y0, z0, x1, y1, z1, inward=False):
    """Six quads of an axis-aligned box, counter-clockwise seen from outside (or inside)."""
    p = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
         (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    faces = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (0, 4, 7, 3)]
    out = []
    for f in faces:
        q = [p[i] for i in f]
        out.append(list(reversed(q)) if inward else q)
    return out


def icosphere(level, centre, radius):
    """make-spheres.py's unit icosphere, split `level` times, moved to `centre` and scaled
    to `radius`: triangles counter-clockwise seen from outside."""
    spec = importlib.util.spec_from_file_location(
        "make_spheres", os.path.join(os.path.dirname(os.path.abspath(__file__)), "make-spheres.py"))
    spheres = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(spheres)
    verts, faces = spheres.icosphere(level)
    return [[tuple(centre[k] + radius * verts[i][k] for k in range(3)) for i in f] for f in faces]


def main():
    W, H, D = 600.0, 300.0, 500.0  # x, y (up), z in cm
    room = box(0, 0, 0, W, H, D, inward=True)
    # box() order: z0 side, z1 side, y0 (floor), y1 (ceiling), x1 side, x0 side
    nodes = [("floor", "carpet", [room[2]]), ("ceiling", "paint", [room[3]]),
             ("wall-south", "paint", [room[0]]), ("wall-north", "paint", [room[1]]),
             ("wall-east", "paint", [room[4]]), ("wall-west", "paint", [room[5]])]
    table = box(200, 72, 180, 400, 75, 320)
    for (x, z) in ((205, 185), (390, 185), (205, 310), (390, 310)):
        table += box(x, 0, z, x + 5, 72, z + 5)
    nodes.append(("table", "oak", table))
    nodes.append(("cabinet", "laminate", box(20, 0, 420, 180, 110, 480)))
    # A glass-fibre globe on the cabinet: a finely tessellated curved object, 1 280 facets.
    nodes.append(("globe", "laminate", icosphere(3, (150, 136, 450), 25)))

    data = b""
    meshes, accessors, views, gnodes, materials = [], [], [], [], []
    for name, material, polys in nodes:
        positions, indices = [], []
        for poly in polys:
            first = len(positions)
            positions += poly
            for k in range(1, len(poly) - 1):
                indices += [first, first + k, first + k + 1]
        pos_at = len(data)
        data += b"".join(struct.pack("<3f", *p) for p in positions)
        idx_at = len(data)
        data += struct.pack("<%dI" % len(indices), *indices)
        views += [{"buffer": 0, "byteOffset": pos_at, "byteLength": idx_at - pos_at},
                  {"buffer": 0, "byteOffset": idx_at, "byteLength": len(data) - idx_at}]
        lo = [min(p[c] for p in positions) for c in range(3)]
        hi = [max(p[c] for p in positions) for c in range(3)]
        accessors += [{"bufferView": len(views) - 2, "componentType": 5126,
                       "count": len(positions), "type": "VEC3", "min": lo, "max": hi},
                      {"bufferView": len(views) - 1, "componentType": 5125,
                       "count": len(indices), "type": "SCALAR"}]
        if material not in materials:
            materials.append(material)
        meshes.append({"primitives": [{"attributes": {"POSITION": len(accessors) - 2},
                                       "indices": len(accessors) - 1,
                                       "material": materials.index(material)}]})
        gnodes.append({"name": name, "mesh": len(meshes) - 1})
    gltf = {"asset": {"version": "2.0", "generator": "scripts/make-gltf-room.py"},
            "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"name": "meeting-room", "scale": [0.01, 0.01, 0.01],
                       "children": list(range(1, len(gnodes) + 1))}] + gnodes,
            "meshes": meshes, "materials": [{"name": m} for m in materials],
            "buffers": [{"byteLength": len(data),
                         "uri": "data:application/octet-stream;base64," +
                                base64.b64encode(data).decode()}],
            "bufferViews": views, "accessors": accessors}
    here = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases", "gltf_room")
    with open(os.path.join(here, "room.gltf"), "w") as f:
        json.dump(gltf, f)


if __name__ == "__main__":
    main()
