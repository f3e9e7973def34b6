#!/usr/bin/env python3
"""Writes cornell_small_light.gltf: a classic Cornell box that irad's defaults were not chosen
on, kept only to check them. A 2 m box (walls white, left red, right green), a tall and a short
block, and a small square ceiling light (0.25 m across, 1.6 % of the ceiling; the built-in
box's light covers 4.5 %), so that most of the image is lit indirectly and the VPL splotches
near the light dominate. Standard library only; running it again reproduces the file.

    python3 tests/scenes/make_cornell_small_light.py
"""
import base64
import json
import math
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent


def quad(corners, facing):
    """Two triangles, wound counter-clockwise seen from the side `facing` points to."""
    a, b, c, d = corners
    e1 = [b[i] - a[i] for i in range(3)]
    e2 = [c[i] - a[i] for i in range(3)]
    n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
    if sum(n[i] * facing[i] for i in range(3)) < 0:
        a, b, c, d = a, d, c, b
        n = [-x for x in n]
    length = math.sqrt(sum(x * x for x in n))
    n = [x / length for x in n]
    return [a, b, c, a, c, d], [n] * 6


def box_faces(cx, cz, w, d, h, angle):
    """A block on the floor: the four sides and the top, facing outwards."""
    ca, sa = math.cos(angle), math.sin(angle)
    def at(x, z, y):
        return (cx + ca * x - sa * z, y, cz + sa * x + ca * z)
    hw, hd = w / 2, d / 2
    base = [(-hw, -hd), (hw, -hd), (hw, hd), (-hw, hd)]
    faces = [([at(*base[0], h), at(*base[1], h), at(*base[2], h), at(*base[3], h)], (0, 1, 0))]
    for i in range(4):
        (x0, z0), (x1, z1) = base[i], base[(i + 1) % 4]
        out = (ca * (x0 + x1) - sa * (z0 + z1), 0, sa * (x0 + x1) + ca * (z0 + z1))
        faces.append(([at(x0, z0, 0), at(x1, z1, 0), at(x1, z1, h), at(x0, z0, h)], out))
    return faces


def main():
    s = 1.0  # half the box's side, metres
    prims = {"white": [], "red": [], "green": [], "light": []}
    inward = lambda c: tuple(-x for x in c)
    prims["white"] += [([(-s, 0, -s), (s, 0, -s), (s, 0, s), (-s, 0, s)], (0, 1, 0)),          # floor
                       ([(-s, 2 * s, -s), (s, 2 * s, -s), (s, 2 * s, s), (-s, 2 * s, s)], (0, -1, 0)),  # ceiling
                       ([(-s, 0, -s), (s, 0, -s), (s, 2 * s, -s), (-s, 2 * s, -s)], (0, 0, 1))]   # back
    prims["red"] += [([(-s, 0, -s), (-s, 0, s), (-s, 2 * s, s), (-s, 2 * s, -s)], (1, 0, 0))]
    prims["green"] += [([(s, 0, -s), (s, 0, s), (s, 2 * s, s), (s, 2 * s, -s)], (-1, 0, 0))]
    l, y = 0.125, 2 * s - 0.001
    prims["light"] += [([(-l, y, -l), (l, y, -l), (l, y, l), (-l, y, l)], (0, -1, 0))]
    prims["white"] += box_faces(-0.35, -0.3, 0.6, 0.6, 1.2, math.radians(17))
    prims["white"] += box_faces(0.35, 0.35, 0.6, 0.6, 0.6, math.radians(-17))

    colours = {"white": [0.73, 0.73, 0.73], "red": [0.63, 0.065, 0.05], "green": [0.14, 0.45, 0.091],
               "light": [0.0, 0.0, 0.0]}
    doc = {"asset": {"version": "2.0", "generator": "irad make_cornell_small_light.py"},
           "extensionsUsed": ["KHR_materials_emissive_strength"],
           "buffers": [], "bufferViews": [], "accessors": [], "materials": [], "meshes": [],
           "nodes": [], "cameras": []}
    blob = bytearray()
    primitives = []
    for name, quads in prims.items():
        material = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": colours[name] + [1.0],
                                                           "metallicFactor": 0.0, "roughnessFactor": 1.0}}
        if name == "light":
            material["emissiveFactor"] = [1.0, 0.78, 0.45]
            material["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": 60.0}}
        doc["materials"].append(material)
        positions, normals = [], []
        for corners, facing in quads:
            p, n = quad(corners, facing)
            positions += p
            normals += n
        for data, kind in ((positions, "POSITION"), (normals, "NORMAL")):
            offset = len(blob)
            blob += b"".join(struct.pack("<3f", *v) for v in data)
            doc["bufferViews"].append({"buffer": 0, "byteOffset": offset, "byteLength": len(blob) - offset})
            accessor = {"bufferView": len(doc["bufferViews"]) - 1, "componentType": 5126,
                        "count": len(data), "type": "VEC3"}
            if kind == "POSITION":
                accessor["min"] = [min(v[i] for v in data) for i in range(3)]
                accessor["max"] = [max(v[i] for v in data) for i in range(3)]
            doc["accessors"].append(accessor)
        primitives.append({"attributes": {"POSITION": len(doc["accessors"]) - 2,
                                          "NORMAL": len(doc["accessors"]) - 1},
                           "material": len(doc["materials"]) - 1})
    doc["meshes"].append({"name": "cornell", "primitives": primitives})
    doc["buffers"].append({"byteLength": len(blob),
                           "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()})
    doc["cameras"].append({"type": "perspective", "perspective": {"yfov": math.radians(39.3), "znear": 0.01}})
    doc["nodes"] = [{"mesh": 0, "name": "cornell"},
                    {"camera": 0, "name": "camera", "translation": [0.0, s, 3.9 * s]}]
    doc["scenes"] = [{"nodes": [0, 1]}]
    doc["scene"] = 0
    (HERE / "cornell_small_light.gltf").write_text(json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
