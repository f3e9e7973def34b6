#!/usr/bin/env python3
"""Writes the glTF test corpus read by tests/test_gltf.cpp: small valid scenes under valid/ and
one defect per file under malformed/. Standard library only; the output is deterministic, so
running it again reproduces the committed files byte for byte.

    python3 tests/gltf/make_corpus.py
"""
import base64
import copy
import json
import math
import struct
import zlib
from pathlib import Path

HERE = Path(__file__).resolve().parent
VALID = HERE / "valid"
MALFORMED = HERE / "malformed"

FLOAT, UBYTE, USHORT, UINT = 5126, 5121, 5123, 5125
TRIANGLES, LINES, STRIP, FAN = 4, 1, 5, 6


class Gltf:
    """A glTF document with one binary buffer that grows as views are added."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "irad make_corpus.py"}}
        self.bin = bytearray()

    def array(self, name):
        return self.doc.setdefault(name, [])

    def add(self, name, item):
        items = self.array(name)
        items.append(item)
        return len(items) - 1

    def view(self, data, stride=None):
        while len(self.bin) % 4:  # glTF aligns views for their components
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        self.bin += data
        return self.add("bufferViews", view)

    def accessor(self, view, component_type, count, type_, **extra):
        accessor = {"componentType": component_type, "count": count, "type": type_}
        if view is not None:
            accessor["bufferView"] = view
        accessor.update(extra)
        return self.add("accessors", accessor)

    def vec3s(self, points):
        data = b"".join(struct.pack("<3f", *p) for p in points)
        lo = [min(p[i] for p in points) for i in range(3)]
        hi = [max(p[i] for p in points) for i in range(3)]
        return self.accessor(self.view(data), FLOAT, len(points), "VEC3", min=lo, max=hi)

    def vec2s(self, uvs):
        return self.accessor(self.view(b"".join(struct.pack("<2f", *uv) for uv in uvs)), FLOAT, len(uvs), "VEC2")

    def indices(self, values, component_type=USHORT):
        fmt = {UBYTE: "B", USHORT: "H", UINT: "I"}[component_type]
        return self.accessor(self.view(struct.pack("<%d%s" % (len(values), fmt), *values)),
                             component_type, len(values), "SCALAR")

    def mesh(self, name, primitives):
        return self.add("meshes", {"name": name, "primitives": primitives})

    def material(self, name, **fields):
        return self.add("materials", dict(name=name, **copy.deepcopy(fields)))

    def node(self, **fields):
        return self.add("nodes", fields)

    def scene(self, nodes):
        self.doc["scenes"] = [{"nodes": nodes}]
        self.doc["scene"] = 0

    def lights(self, lights):
        self.doc.setdefault("extensions", {})["KHR_lights_punctual"] = {"lights": lights}
        self.array("extensionsUsed").append("KHR_lights_punctual")

    def _padded_bin(self):
        return bytes(self.bin) + b"\0" * (-len(self.bin) % 4)

    def write_gltf(self, path, bin_name=None):
        """Embeds the buffer as a data URI, or writes it beside the file as bin_name."""
        doc = copy.deepcopy(self.doc)
        data = self._padded_bin()
        if data:
            if bin_name:
                (path.parent / bin_name).write_bytes(data)
                uri = bin_name
            else:
                uri = "data:application/octet-stream;base64," + base64.b64encode(data).decode()
            doc["buffers"] = [{"byteLength": len(data), "uri": uri}]
        path.write_text(pretty(doc) + "\n")

    def glb_bytes(self):
        doc = copy.deepcopy(self.doc)
        data = self._padded_bin()
        doc["buffers"] = [{"byteLength": len(data)}]
        text = json.dumps(doc, separators=(",", ":")).encode()
        text += b" " * (-len(text) % 4)
        chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(data), 0x004E4942) + data
        return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def pretty(value, indent=""):
    """JSON with one member per line but lists of numbers kept on one line, for reading."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        members = (inner + json.dumps(k) + ": " + pretty(v, inner) for k, v in value.items())
        return "{\n" + ",\n".join(members) + "\n" + indent + "}"
    if isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        return "[\n" + ",\n".join(inner + pretty(v, inner) for v in value) + "\n" + indent + "]"
    return json.dumps(value)


def png(width, height, color_type, bit_depth, rows):
    """A PNG from raw scanlines (no filtering), as stb_image reads it."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + row for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


# Geometry shared by the scenes. Quads wind counter-clockwise seen from where they face.
FLOOR = [(-1, 0, -1), (-1, 0, 1), (1, 0, 1), (1, 0, -1)]  # faces +Y
LAMP = [(-0.25, 1.9, -0.25), (0.25, 1.9, -0.25), (0.25, 1.9, 0.25), (-0.25, 1.9, 0.25)]  # faces -Y
QUAD_INDICES = [0, 1, 2, 0, 2, 3]
TRIANGLE = [(0, 0, 0), (1, 0, 0), (0, 1, 0)]

DIFFUSE = {"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1], "metallicFactor": 0}}
LAMP_MATERIAL = {"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0},
                 "emissiveFactor": [1, 0.9, 0.8],
                 "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}}
POINT_LIGHT = {"type": "point", "color": [1, 1, 1], "intensity": 5}


def quarter_turn(axis, sign=1):
    """Quaternion x, y, z, w of a 90-degree turn about a coordinate axis."""
    q = [0.0, 0.0, 0.0, math.cos(math.pi / 4)]
    q["xyz".index(axis)] = sign * math.sin(math.pi / 4)
    return q


def floor_and_lamp(g, floor_material=0, lamp_material=1):
    """A diffuse floor (mesh 0, node 0) and an emissive quad above it (mesh 1, node 1)."""
    floor = {"attributes": {"POSITION": g.vec3s(FLOOR), "NORMAL": g.vec3s([(0, 1, 0)] * 4)},
             "indices": g.indices(QUAD_INDICES), "material": floor_material}
    lamp = {"attributes": {"POSITION": g.vec3s(LAMP), "NORMAL": g.vec3s([(0, -1, 0)] * 4)},
            "indices": g.indices(QUAD_INDICES), "material": lamp_material}
    g.mesh("floor", [floor])
    g.mesh("lamp", [lamp])
    g.node(name="floor", mesh=0)
    g.node(name="lamp", mesh=1)


def lit_floor():
    """The smallest scene validateScene accepts: a floor and its emissive lamp."""
    g = Gltf()
    g.material("white", **DIFFUSE)
    g.material("lamp", **LAMP_MATERIAL)
    floor_and_lamp(g)
    g.scene([0, 1])
    return g


# ---------------------------------------------------------------------------------------------
# Valid scenes.

def emissive_quad_floor():
    g = lit_floor()
    g.doc["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    g.doc["cameras"] = [{"name": "main", "type": "perspective", "perspective": {"yfov": 0.6, "znear": 0.1}},
                        {"name": "second", "type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1}},
                        {"name": "plan", "type": "orthographic",
                         "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}}]
    g.node(name="main camera", camera=0, translation=[0, 1, 4])
    g.node(name="scaled camera", camera=1, translation=[2, 0, 0], scale=[2, 3, 4])
    g.node(name="plan camera", camera=2)
    # Listed out of node order: cameras still come out in node order.
    g.scene([4, 3, 2, 0, 1])
    g.write_gltf(VALID / "emissive_quad_floor.gltf")


def orthographic_camera():
    """The lit floor seen by an orthographic camera from in front and 50 degrees above, the
    lamp's dark back in front of the floor's far edge."""
    g = lit_floor()
    g.doc["extensionsUsed"] = ["KHR_materials_emissive_strength"]
    g.doc["cameras"] = [{"name": "side view", "type": "orthographic",
                         "orthographic": {"xmag": 1.1, "ymag": 1.1, "znear": 0.1, "zfar": 20}}]
    angle = -math.atan2(2.4, 2.0)
    g.node(name="orthographic camera", camera=0, translation=[0, 2.4, 2.0],
           rotation=[math.sin(angle / 2), 0.0, 0.0, math.cos(angle / 2)])
    g.scene([0, 1, 2])
    g.write_gltf(VALID / "orthographic_camera.gltf")


def instanced():
    g = Gltf()
    g.material("lamp", **LAMP_MATERIAL)
    g.mesh("triangle", [{"attributes": {"POSITION": g.vec3s(TRIANGLE)}, "indices": g.indices([0, 1, 2]),
                         "material": 0}])
    g.node(name="trs", mesh=0, translation=[1, 2, 3], rotation=quarter_turn("y"), scale=[2, 2, 2])
    g.node(name="parent", translation=[10, 0, 0], children=[2])
    # Column-major: x scaled by 3, then moved up by 5.
    g.node(name="matrix", mesh=0, matrix=[3, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 5, 0, 1])
    g.scene([0, 1])
    g.write_gltf(VALID / "instanced.gltf", bin_name="instanced.bin")


CHECKER = png(2, 2, 2, 8, [bytes([255, 0, 0, 0, 255, 0]), bytes([0, 0, 255, 255, 255, 255])])
# 16-bit grey + alpha: (white, half alpha), (black, opaque); PNG stores 16-bit big-endian.
GREY16 = png(2, 1, 4, 16, [struct.pack(">4H", 0xFFFF, 0x8000, 0x0000, 0xFFFF)])


def textured_quad():
    g = Gltf()
    quad = [(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)]
    g.mesh("quad", [{"attributes": {"POSITION": g.vec3s(quad), "NORMAL": g.vec3s([(0, 0, 1)] * 4),
                                    "TEXCOORD_0": g.vec2s([(0, 1), (1, 1), (1, 0), (0, 0)])},
                     "indices": g.indices(QUAD_INDICES), "material": 0}])
    g.node(name="quad", mesh=0)
    g.scene([0])
    g.doc["images"] = [{"uri": "checker.png"}]
    g.doc["samplers"] = [{"wrapS": 33071, "wrapT": 33648, "magFilter": 9728, "minFilter": 9728}]
    g.doc["textures"] = [{"source": 0, "sampler": 0}, {"source": 0}]
    g.material("checker", pbrMetallicRoughness={"baseColorFactor": [1, 0.5, 0.25, 1], "metallicFactor": 0.5,
                                                "baseColorTexture": {"index": 0},
                                                "metallicRoughnessTexture": {"index": 1}},
               emissiveFactor=[0.5, 0.5, 0.5],
               # Read through TEXCOORD_1, which irad does not interpolate: left out.
               emissiveTexture={"index": 0, "texCoord": 1}, doubleSided=True)
    g.write_gltf(VALID / "textured_quad.gltf", bin_name="textured_quad.bin")
    (VALID / "checker.png").write_bytes(CHECKER)


def ubyte_indices_no_normals():
    """Binary: interleaved POSITION + normalized UNSIGNED_SHORT TEXCOORD_0 (16-byte stride),
    UNSIGNED_BYTE indices, no normals, and a texture stored in a bufferView."""
    g = Gltf()
    quad = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    uvs = [(0, 0), (65535, 0), (65535, 32768), (0, 65535)]
    view = g.view(b"".join(struct.pack("<3f2H", *p, *uv) for p, uv in zip(quad, uvs)), stride=16)
    position = g.accessor(view, FLOAT, 4, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
    texcoord = g.accessor(view, USHORT, 4, "VEC2", byteOffset=12, normalized=True)
    g.mesh("interleaved", [{"attributes": {"POSITION": position, "TEXCOORD_0": texcoord},
                            "indices": g.indices(QUAD_INDICES, UBYTE), "material": 0}])
    g.doc["images"] = [{"bufferView": g.view(GREY16), "mimeType": "image/png", "name": "grey16"}]
    g.doc["textures"] = [{"source": 0}]
    g.material("glow", emissiveFactor=[1, 1, 1], emissiveTexture={"index": 0})
    g.node(name="interleaved", mesh=0)
    g.scene([0])
    (VALID / "ubyte_indices_no_normals.glb").write_bytes(g.glb_bytes())


def punctual_lights():
    g = Gltf()
    g.material("white", **DIFFUSE)
    g.mesh("floor", [{"attributes": {"POSITION": g.vec3s(FLOOR)}, "indices": g.indices(QUAD_INDICES),
                      "material": 0}])
    g.lights([{"name": "bulb", "type": "point", "color": [1, 0.5, 0.25], "intensity": 10},
              {"name": "spot", "type": "spot", "intensity": 50, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
              {"name": "sun", "type": "directional", "color": [1, 1, 0.9], "intensity": 3}])
    down = quarter_turn("x", -1)  # turns glTF's -Z light direction to -Y
    g.node(name="floor", mesh=0)
    g.node(name="bulb", translation=[0, 3, 0], extensions={"KHR_lights_punctual": {"light": 0}})
    g.node(name="spot", translation=[1, 2, 0], rotation=down, extensions={"KHR_lights_punctual": {"light": 1}})
    g.node(name="rig", translation=[0, 5, 0], children=[4])
    g.node(name="sun", rotation=down, extensions={"KHR_lights_punctual": {"light": 2}})
    g.scene([0, 1, 2, 3])
    g.write_gltf(VALID / "punctual_lights.gltf")


def non_indexed():
    g = Gltf()
    points = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
    g.mesh("soup", [{"attributes": {"POSITION": g.vec3s(points)}}])  # no material either
    g.lights([POINT_LIGHT])
    g.node(name="soup", mesh=0)
    g.node(name="light", translation=[0, 0, 2], extensions={"KHR_lights_punctual": {"light": 0}})
    g.scene([0, 1])
    g.write_gltf(VALID / "non_indexed.gltf")


def strip_fan():
    g = Gltf()
    strip = g.vec3s([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0)])
    fan = g.vec3s([(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (-1, 1, 1)])
    g.mesh("strips", [{"attributes": {"POSITION": strip}, "mode": STRIP},
                      {"attributes": {"POSITION": fan}, "indices": g.indices([0, 1, 2, 3, 4]), "mode": FAN},
                      {"attributes": {"POSITION": strip}, "mode": LINES}])  # not a surface: skipped
    g.lights([POINT_LIGHT])
    g.node(name="strips", mesh=0)
    g.node(name="light", translation=[0, 0, 3], extensions={"KHR_lights_punctual": {"light": 0}})
    g.scene([0, 1])
    g.write_gltf(VALID / "strip_fan.gltf")


def sparse():
    """POSITION with one vertex replaced sparsely; NORMAL with no bufferView (zeros) and two
    sparse normals."""
    g = Gltf()
    positions = g.vec3s(FLOOR)
    g.doc["accessors"][positions].pop("min")  # min/max would have to include the substitute
    g.doc["accessors"][positions].pop("max")
    g.doc["accessors"][positions]["sparse"] = {
        "count": 1, "indices": {"bufferView": g.view(bytes([2])), "componentType": UBYTE},
        "values": {"bufferView": g.view(struct.pack("<3f", 5, 5, 5))}}
    normals = g.accessor(None, FLOAT, 4, "VEC3", sparse={
        "count": 2, "indices": {"bufferView": g.view(struct.pack("<2I", 0, 3)), "componentType": UINT},
        "values": {"bufferView": g.view(struct.pack("<6f", 0, 1, 0, 0, 1, 0))}})
    g.mesh("sparse", [{"attributes": {"POSITION": positions, "NORMAL": normals}, "indices": g.indices(QUAD_INDICES)}])
    g.lights([POINT_LIGHT])
    g.node(name="sparse", mesh=0)
    g.node(name="light", translation=[0, 2, 0], extensions={"KHR_lights_punctual": {"light": 0}})
    g.scene([0, 1])
    g.write_gltf(VALID / "sparse.gltf")


# ---------------------------------------------------------------------------------------------
# Malformed inputs, one defect each (named in the file name; test_gltf.cpp says what the
# message must contain).

def malformed(name, edit):
    """lit_floor() with `edit(g)` applied, written as malformed/<name>.gltf."""
    g = lit_floor()
    edit(g)
    g.write_gltf(MALFORMED / (name + ".gltf"))


def set_accessor(index, **fields):
    return lambda g: g.doc["accessors"][index].update(fields)


def write_nan_position(g):
    position = g.doc["accessors"][0]
    view = g.doc["bufferViews"][position["bufferView"]]
    g.bin[view["byteOffset"] + 4:view["byteOffset"] + 8] = struct.pack("<I", 0x7FC00000)  # quiet NaN as y
    position.pop("min")
    position.pop("max")


def write_inf_normal(g):
    normal = g.doc["accessors"][1]
    view = g.doc["bufferViews"][normal["bufferView"]]
    g.bin[view["byteOffset"] + 12:view["byteOffset"] + 16] = struct.pack("<I", 0xFF800000)  # -inf as x of vertex 1
    normal.pop("min")
    normal.pop("max")


def nan_texcoord(g):
    uvs = struct.pack("<8f", 0, 0, 1, 0, 1, 1, 0, 1)
    uvs = uvs[:8] + struct.pack("<I", 0x7FC00000) + uvs[12:]  # quiet NaN as u of vertex 1
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = g.accessor(g.view(uvs), FLOAT, 4, "VEC2")


def index_out_of_range(g):
    view = g.doc["bufferViews"][g.doc["accessors"][2]["bufferView"]]
    g.bin[view["byteOffset"] + 4:view["byteOffset"] + 6] = struct.pack("<H", 7)


def node_cycle(g):
    g.doc["nodes"][0]["children"] = [2]
    g.node(name="loop", children=[0])


def light_out_of_range(g):
    g.doc["scenes"][0]["nodes"].append(g.node(extensions={"KHR_lights_punctual": {"light": 2}}))


def missing_image(g):
    g.doc["images"] = [{"uri": "missing.png"}]
    g.doc["textures"] = [{"source": 0}]
    g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}


def lights_with(lights):
    def edit(g):
        g.doc["materials"][1]["emissiveFactor"] = [0, 0, 0]
        g.lights(lights)
        g.node(name="light", translation=[0, 2, 0], extensions={"KHR_lights_punctual": {"light": 0}})
        g.doc["scenes"][0]["nodes"].append(2)
    return edit


def orthographic_with(**magnifications):
    def edit(g):
        g.doc["cameras"] = [{"name": "plan", "type": "orthographic",
                             "orthographic": dict(znear=0.1, zfar=10, **magnifications)}]
        g.node(name="plan camera", camera=0, translation=[0, 1, 3])
        g.doc["scenes"][0]["nodes"].append(len(g.doc["nodes"]) - 1)
    return edit


def write_malformed_gltf():
    # Floor: POSITION 0, NORMAL 1, indices 2 (USHORT, 6). Lamp: 3, 4, 5. Nodes 0 and 1.
    malformed("accessor_past_buffer", set_accessor(0, count=5))
    malformed("huge_count", set_accessor(0, count=2 ** 31))
    malformed("position_wrong_type", set_accessor(0, componentType=UBYTE, type="VEC2"))
    malformed("normal_wrong_type", set_accessor(1, type="VEC4"))
    malformed("indices_wrong_type", set_accessor(2, componentType=FLOAT))
    malformed("missing_accessor", lambda g: g.doc["meshes"][0]["primitives"][0]["attributes"].update(NORMAL=42))
    malformed("bufferview_past_buffer", lambda g: g.doc["bufferViews"][0].update(byteLength=4096))
    malformed("stride_too_small", lambda g: g.doc["bufferViews"][0].update(byteStride=8))
    malformed("index_out_of_range", index_out_of_range)
    malformed("indices_not_triangles", set_accessor(2, count=5))
    malformed("nan_position", write_nan_position)
    malformed("node_cycle", node_cycle)
    malformed("self_parent", lambda g: g.doc["nodes"][1].update(children=[1]))
    malformed("two_parents", lambda g: g.doc["nodes"][0].update(children=[1]))
    malformed("child_out_of_range", lambda g: g.doc["nodes"][0].update(children=[9]))
    malformed("scene_node_out_of_range", lambda g: g.doc["scenes"][0].update(nodes=[0, 1, 7]))
    malformed("default_scene_out_of_range", lambda g: g.doc.update(scene=3))
    malformed("mesh_out_of_range", lambda g: g.doc["nodes"][1].update(mesh=4))
    malformed("material_out_of_range", lambda g: g.doc["meshes"][1]["primitives"][0].update(material=3))
    malformed("texture_out_of_range",
              lambda g: g.doc["materials"][0]["pbrMetallicRoughness"].update(baseColorTexture={"index": 5}))
    malformed("light_out_of_range", light_out_of_range)
    malformed("missing_image", missing_image)
    malformed("required_extension", lambda g: g.doc.update(extensionsRequired=["KHR_draco_mesh_compression"],
                                                           extensionsUsed=["KHR_draco_mesh_compression"]))
    malformed("no_light", lambda g: g.doc["materials"][1].update(emissiveFactor=[0, 0, 0]))
    malformed("zero_area_emitter", lambda g: g.doc["nodes"][1].update(scale=[0, 1, 1]))
    malformed("negative_intensity", lights_with([{"type": "point", "intensity": -1}]))
    malformed("spot_cone_inverted",
              lights_with([{"type": "spot", "spot": {"innerConeAngle": 0.7, "outerConeAngle": 0.3}}]))
    malformed("unknown_light_type", lights_with([{"type": "area"}]))
    malformed("orthographic_zero_ymag", orthographic_with(xmag=1, ymag=0))
    malformed("orthographic_negative_xmag", orthographic_with(xmag=-1, ymag=1))
    malformed("sparse_index_out_of_range", lambda g: g.doc["accessors"][0].update(sparse={
        "count": 1, "indices": {"bufferView": g.view(bytes([9])), "componentType": UBYTE},
        "values": {"bufferView": g.view(struct.pack("<3f", 1, 2, 3))}}))
    malformed("uv_not_normalized", lambda g: g.doc["meshes"][0]["primitives"][0]["attributes"].update(
        TEXCOORD_0=g.accessor(g.view(bytes(8)), UBYTE, 4, "VEC2")))
    # Non-finite numbers, from the binary buffer or from JSON numbers past float's range.
    malformed("inf_normal", write_inf_normal)
    malformed("nan_texcoord", nan_texcoord)
    malformed("huge_scale", lambda g: g.doc["nodes"][0].update(scale=[1e39, 1, 1]))
    malformed("huge_emission", lambda g: g.doc["materials"][1].update(emissiveFactor=[1e39, 1, 1]))
    malformed("huge_intensity", lights_with([{"type": "point", "intensity": 1e39}]))
    (MALFORMED / "invalid_json.gltf").write_text('{"asset": {"version": "2.0"}, "meshes": [\n')


def write_malformed_glb():
    glb = bytearray(lit_floor().glb_bytes())
    (MALFORMED / "bad_magic.glb").write_bytes(b"glTX" + glb[4:])
    (MALFORMED / "empty.glb").write_bytes(b"")
    # Cut off in the binary chunk, header untouched: the file is shorter than it declares.
    (MALFORMED / "truncated_file.glb").write_bytes(glb[:len(glb) - 40])
    # Consistent header, but the binary chunk claims more bytes than the file holds.
    json_length = struct.unpack_from("<I", glb, 12)[0]
    bin_chunk = 20 + json_length
    truncated = bytearray(glb)
    struct.pack_into("<I", truncated, bin_chunk, struct.unpack_from("<I", glb, bin_chunk)[0] + 1024)
    (MALFORMED / "truncated_bin_chunk.glb").write_bytes(truncated)

    # An embedded image whose bufferView runs past the end of the buffer (tinygltf itself
    # does not check this range).
    g = lit_floor()
    g.doc["images"] = [{"bufferView": g.view(CHECKER), "mimeType": "image/png"}]
    g.doc["bufferViews"][-1]["byteLength"] += 4096
    g.doc["textures"] = [{"source": 0}]
    g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    (MALFORMED / "image_view_past_buffer.glb").write_bytes(g.glb_bytes())


def main():
    VALID.mkdir(exist_ok=True)
    MALFORMED.mkdir(exist_ok=True)
    emissive_quad_floor()
    orthographic_camera()
    instanced()
    textured_quad()
    ubyte_indices_no_normals()
    punctual_lights()
    non_indexed()
    strip_fan()
    sparse()
    write_malformed_gltf()
    write_malformed_glb()


if __name__ == "__main__":
    main()
