#!/usr/bin/env python3
"""Writes the environment-lighting example: a glTF model without lights (a floor, a sphere, a
torus and a box, diffuse materials, one camera) and an equirectangular sky with a sun as a
Radiance .hdr file (+Y up, -Z at the map's centre: docs/conventions.md, "Environment maps").

    python3 samples/environment/make_scene.py OUT_DIR
writes OUT_DIR/still_life.gltf and OUT_DIR/sky.hdr."""
import base64, json, math, os, struct, sys


def sphere(cx, cy, cz, r, rings=24, segs=48):
    pos, nrm, idx = [], [], []
    for i in range(rings + 1):
        t = math.pi * i / rings
        for j in range(segs + 1):
            p = 2 * math.pi * j / segs
            n = (math.sin(t) * math.cos(p), math.cos(t), math.sin(t) * math.sin(p))
            pos.append((cx + r * n[0], cy + r * n[1], cz + r * n[2])); nrm.append(n)
    for i in range(rings):
        for j in range(segs):
            a, b, c, d = i * (segs + 1) + j, (i + 1) * (segs + 1) + j, (i + 1) * (segs + 1) + j + 1, i * (segs + 1) + j + 1
            idx += [a, d, c, a, c, b]  # counter-clockwise seen from outside
    return pos, nrm, idx


def torus(cx, cy, cz, R, r, segs=64, sides=24):
    pos, nrm, idx = [], [], []
    for i in range(segs + 1):
        u = 2 * math.pi * i / segs
        for j in range(sides + 1):
            v = 2 * math.pi * j / sides
            n = (math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u))
            pos.append((cx + (R + r * math.cos(v)) * math.cos(u), cy + r * math.sin(v), cz + (R + r * math.cos(v)) * math.sin(u)))
            nrm.append(n)
    for i in range(segs):
        for j in range(sides):
            a, b, c, d = i * (sides + 1) + j, (i + 1) * (sides + 1) + j, (i + 1) * (sides + 1) + j + 1, i * (sides + 1) + j + 1
            idx += [a, c, b, a, d, c]  # counter-clockwise seen from outside
    return pos, nrm, idx


def box(cx, cy, cz, hx, hy, hz):
    pos, nrm, idx = [], [], []
    for axis in range(3):
        for sign in (-1, 1):
            n = [0, 0, 0]; n[axis] = sign
            u = [0, 0, 0]; u[(axis + 1) % 3] = 1
            v = [0, 0, 0]; v[(axis + 2) % 3] = 1
            h = (hx, hy, hz)
            base = len(pos)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                pos.append(tuple([cx, cy, cz][k] + n[k] * h[k] + a * u[k] * h[k] + b * v[k] * h[k] for k in range(3)))
                nrm.append(tuple(n))
            q = [base, base + 1, base + 2, base, base + 2, base + 3]
            idx += q if sign > 0 else [q[0], q[2], q[1], q[3], q[5], q[4]]
    return pos, nrm, idx


def floor(size):
    pos = [(-size, 0, -size), (-size, 0, size), (size, 0, size), (size, 0, -size)]
    return pos, [(0, 1, 0)] * 4, [0, 1, 2, 0, 2, 3]


def write_gltf(path):
    parts = [(floor(3.0), [0.7, 0.7, 0.7]), (sphere(-0.7, 0.5, 0.0, 0.5), [0.75, 0.2, 0.15]),
             (torus(0.55, 0.18, 0.35, 0.45, 0.18), [0.8, 0.8, 0.75]), (box(0.5, 0.35, -0.75, 0.3, 0.35, 0.3), [0.2, 0.35, 0.7])]
    blob, views, accessors, meshes, materials, nodes = b"", [], [], [], [], []
    def add(data, fmt, count, target, typ, ctype, minmax=None):
        nonlocal blob
        while len(blob) % 4: blob += b"\0"
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": len(data), "target": target})
        blob += data
        a = {"bufferView": len(views) - 1, "componentType": ctype, "count": count, "type": typ}
        if minmax: a["min"], a["max"] = minmax
        accessors.append(a)
        return len(accessors) - 1
    for k, ((pos, nrm, idx), colour) in enumerate(parts):
        p = add(b"".join(struct.pack("<3f", *v) for v in pos), None, len(pos), 34962, "VEC3", 5126,
                ([min(v[i] for v in pos) for i in range(3)], [max(v[i] for v in pos) for i in range(3)]))
        n = add(b"".join(struct.pack("<3f", *v) for v in nrm), None, len(nrm), 34962, "VEC3", 5126)
        i = add(struct.pack("<%dI" % len(idx), *idx), None, len(idx), 34963, "SCALAR", 5125)
        materials.append({"pbrMetallicRoughness": {"baseColorFactor": colour + [1], "metallicFactor": 0, "roughnessFactor": 1}})
        meshes.append({"primitives": [{"attributes": {"POSITION": p, "NORMAL": n}, "indices": i, "material": k}]})
        nodes.append({"mesh": k})
    # The camera: 4.2 units out on the +Z side, 1.2 up, looking at (0, 0.5, 0): the sky shows
    # above the floor's far edge.
    eye, at = (0.9, 1.2, 4.2), (0.0, 0.5, 0.0)
    f = [at[i] - eye[i] for i in range(3)]; l = math.sqrt(sum(x * x for x in f)); f = [x / l for x in f]
    s = [f[1] * 0 - f[2] * 1, f[2] * 0 - f[0] * 0, f[0] * 1 - f[1] * 0]; l = math.sqrt(sum(x * x for x in s)); s = [x / l for x in s]
    u = [s[1] * f[2] - s[2] * f[1], s[2] * f[0] - s[0] * f[2], s[0] * f[1] - s[1] * f[0]]
    matrix = [s[0], s[1], s[2], 0, u[0], u[1], u[2], 0, -f[0], -f[1], -f[2], 0, eye[0], eye[1], eye[2], 1]
    nodes.append({"camera": 0, "matrix": matrix})
    doc = {"asset": {"version": "2.0", "generator": "irad samples/environment/make_scene.py"},
           "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes, "meshes": meshes,
           "materials": materials, "accessors": accessors, "bufferViews": views,
           "cameras": [{"type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.01}}],
           "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}]}
    with open(path, "w") as out:
        json.dump(doc, out)


def rgbe(r, g, b):
    m = max(r, g, b)
    if m < 1e-32:
        return b"\0\0\0\0"
    mant, e = math.frexp(m)
    s = mant * 256.0 / m
    return bytes([int(r * s), int(g * s), int(b * s), e + 128])


def write_sky(path, w=512, h=256):
    # A blue sky brightening toward the horizon, a grey-brown ground, and a sun 4.8 degrees
    # across (a few texels, so that the map resolves it) of radiance ~1250, 35 degrees above the
    # horizon, behind the scene on the camera's left: it gives ~70 % of the light.
    sun = (-0.55, math.sin(math.radians(35)), -0.45)
    l = math.sqrt(sum(x * x for x in sun)); sun = [x / l for x in sun]
    with open(path, "wb") as out:
        out.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y %d +X %d\n" % (h, w))
        for y in range(h):
            row = []
            for x in range(w):
                u, v = (x + 0.5) / w, (y + 0.5) / h
                phi, theta = 2 * math.pi * (u - 0.5), math.pi * v
                d = (math.sin(theta) * math.sin(phi), math.cos(theta), -math.sin(theta) * math.cos(phi))
                if d[1] > 0:
                    t = 1 - d[1]
                    c = (0.25 + 0.55 * t, 0.45 + 0.45 * t, 0.9 + 0.1 * t)
                else:
                    c = (0.18, 0.15, 0.12)
                if sum(d[i] * sun[i] for i in range(3)) > math.cos(math.radians(2.4)):
                    c = (1250.0, 1125.0, 940.0)
                row.append(rgbe(*c))
            out.write(b"".join(row))


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "."
    os.makedirs(out, exist_ok=True)
    write_gltf(os.path.join(out, "still_life.gltf"))
    write_sky(os.path.join(out, "sky.hdr"))
