#!/usr/bin/env python3
"""Writes the glTF/GLB bad-input corpus next to this script (deterministic, stdlib only).

Each file breaks exactly one rule, starting from a bundled sample:
  .gltf cases: samples/assets/simple-skin/SimpleSkin.gltf (data-URI buffers, 3 KB)
  .glb cases:  samples/assets/rigged-simple/RiggedSimple.glb
Run from anywhere: python3 tests/data/bad/make_bad_gltf.py
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
SIMPLE_SKIN = os.path.join(ROOT, "samples", "assets", "simple-skin", "SimpleSkin.gltf")
RIGGED_SIMPLE = os.path.join(ROOT, "samples", "assets", "rigged-simple", "RiggedSimple.glb")
DATA_PREFIX = "data:application/gltf-buffer;base64,"


def write(name, data):
    with open(os.path.join(HERE, name), "wb") as f:
        f.write(data)


class Gltf:
    """SimpleSkin with its data-URI buffers decoded for editing."""

    def __init__(self):
        with open(SIMPLE_SKIN, "rb") as f:
            self.doc = json.loads(f.read().decode("utf-8"))
        self.buffers = [bytearray(base64.b64decode(b["uri"][len(DATA_PREFIX):])) for b in self.doc["buffers"]]

    def element_offset(self, accessor, element, component=0):
        """(buffer index, byte offset) of one component of one accessor element."""
        a = self.doc["accessors"][accessor]
        view = self.doc["bufferViews"][a["bufferView"]]
        size = {5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4}[a["componentType"]]
        count = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}[a["type"]]
        stride = view.get("byteStride", size * count)
        offset = view.get("byteOffset", 0) + a.get("byteOffset", 0) + element * stride + component * size
        return view["buffer"], offset

    def set_float(self, accessor, element, component, value):
        b, o = self.element_offset(accessor, element, component)
        struct.pack_into("<f", self.buffers[b], o, value)

    def get_float(self, accessor, element, component):
        b, o = self.element_offset(accessor, element, component)
        return struct.unpack_from("<f", self.buffers[b], o)[0]

    def set_u16(self, accessor, element, component, value):
        b, o = self.element_offset(accessor, element, component)
        struct.pack_into("<H", self.buffers[b], o, value)

    def encode(self):
        doc = json.loads(json.dumps(self.doc))
        for i, data in enumerate(self.buffers):
            if doc["buffers"][i].get("uri", "").startswith("data:"):
                doc["buffers"][i]["uri"] = DATA_PREFIX + base64.b64encode(bytes(data)).decode("ascii")
        return (json.dumps(doc, separators=(",", ":")) + "\n").encode("utf-8")


# SimpleSkin accessors: 0 indices, 1 POSITION, 2 JOINTS_0, 3 WEIGHTS_0, 4 IBMs, 5 times, 6 rotations.
POSITION, JOINTS, WEIGHTS, TIMES, ROTATIONS = 1, 2, 3, 5, 6


def heaviest_slot(g, vertex):
    weights = [g.get_float(WEIGHTS, vertex, k) for k in range(4)]
    return weights.index(max(weights))


def gltf_cases():
    cases = {}

    with open(SIMPLE_SKIN, "rb") as f:
        text = f.read()
    cases["broken_json.gltf"] = text[: len(text) // 2]

    g = Gltf()
    g.doc["accessors"][POSITION]["byteOffset"] = 64  # 64 + 10 * 12 > the 120-byte view
    cases["accessor_outside_view.gltf"] = g.encode()

    g = Gltf()
    g.set_u16(0, 5, 0, 10)  # 10 vertices: index 10 is one past the end
    cases["index_past_vertex_count.gltf"] = g.encode()

    g = Gltf()
    g.set_u16(JOINTS, 4, heaviest_slot(g, 4), 2)  # the skin has joints 0 and 1
    cases["joint_index_past_count.gltf"] = g.encode()

    g = Gltf()
    g.set_float(POSITION, 3, 1, float("nan"))
    cases["nan_position.gltf"] = g.encode()

    g = Gltf()
    g.set_float(POSITION, 3, 0, float("inf"))
    cases["inf_position.gltf"] = g.encode()

    g = Gltf()
    g.set_float(WEIGHTS, 6, heaviest_slot(g, 6), float("nan"))
    cases["nan_weight.gltf"] = g.encode()

    g = Gltf()
    g.set_float(WEIGHTS, 6, heaviest_slot(g, 6), -0.5)
    cases["negative_weight.gltf"] = g.encode()

    g = Gltf()
    for k in range(4):
        g.set_float(WEIGHTS, 7, k, 0.0)
    cases["zero_weights.gltf"] = g.encode()

    g = Gltf()
    g.set_float(ROTATIONS, 3, 2, float("nan"))
    cases["nan_animation_key.gltf"] = g.encode()

    g = Gltf()
    g.set_float(TIMES, 4, 0, float("nan"))
    cases["nan_animation_time.gltf"] = g.encode()

    g = Gltf()  # uniform keys 1e29 s apart: accepted before issue 14 as a clip of 1.1e30 s at 0.00 Hz
    for k in range(g.doc["accessors"][TIMES]["count"]):
        g.set_float(TIMES, k, 0, k * 1e29)
    g.doc["accessors"][TIMES]["max"] = [11e29]
    cases["absurd_key_times.gltf"] = g.encode()

    g = Gltf()  # joints 1 -> 2 -> 1, reachable from no root
    g.doc["nodes"][0]["children"] = []
    g.doc["nodes"][2]["children"] = [1]
    cases["joint_cycle.gltf"] = g.encode()

    g = Gltf()  # joint 2 is a child of both node 0 and joint 1
    g.doc["nodes"][0]["children"] = [1, 2]
    cases["joint_two_parents.gltf"] = g.encode()

    g = Gltf()
    g.doc["buffers"][1]["uri"] = "missing_buffer.bin"
    cases["missing_buffer.gltf"] = g.encode()

    g = Gltf()  # sparse POSITION: mlod rejects sparse accessors
    g.doc["accessors"][POSITION]["sparse"] = {
        "count": 1,
        "indices": {"bufferView": 0, "byteOffset": 0, "componentType": 5123},
        "values": {"bufferView": 1, "byteOffset": 0},
    }
    cases["sparse_accessor.gltf"] = g.encode()

    g = Gltf()  # an extension that changes the data, required: mlod must refuse, naming it
    g.doc["extensionsUsed"] = ["EXT_made_up_geometry"]
    g.doc["extensionsRequired"] = ["EXT_made_up_geometry"]
    cases["required_unknown_extension.gltf"] = g.encode()

    g = Gltf()  # gltfpack -c marks meshopt compression required (tinygltf parses this one)
    g.doc["extensionsUsed"] = ["KHR_mesh_quantization", "EXT_meshopt_compression"]
    g.doc["extensionsRequired"] = ["KHR_mesh_quantization", "EXT_meshopt_compression"]
    cases["required_meshopt.gltf"] = g.encode()

    g = Gltf()  # integer weights must be normalized (glTF 2.0 3.7.2.1)
    g.doc["accessors"][WEIGHTS]["componentType"] = 5121
    cases["weights_not_normalized.gltf"] = g.encode()

    g = Gltf()  # MSFT_lod ids must name other nodes
    g.doc["nodes"][0].setdefault("extensions", {})["MSFT_lod"] = {"ids": [99]}
    cases["msft_lod_bad_ids.gltf"] = g.encode()

    g = Gltf()  # a base color texture whose KHR_texture_transform scale is not 2 numbers
    g.doc["textures"] = [{}]
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorTexture": {
        "index": 0, "extensions": {"KHR_texture_transform": {"scale": [2]}}}}}]
    g.doc["meshes"][0]["primitives"][0]["material"] = 0
    position = g.doc["accessors"][POSITION]
    g.doc["accessors"].append({"bufferView": position["bufferView"], "componentType": 5126, "type": "VEC2",
                               "count": position["count"]})
    g.doc["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = len(g.doc["accessors"]) - 1
    cases["texture_transform_bad_scale.gltf"] = g.encode()
    return cases


def glb_cases():
    with open(RIGGED_SIMPLE, "rb") as f:
        glb = bytearray(f.read())
    magic, version, length = struct.unpack_from("<III", glb, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(glb)
    json_length = struct.unpack_from("<I", glb, 12)[0]
    bin_header = 20 + json_length

    cases = {"empty.glb": b"", "truncated.glb": bytes(glb[: len(glb) // 2])}

    corrupt = bytearray(glb)
    struct.pack_into("<I", corrupt, bin_header, 0x7FFFFFF0)  # BIN chunk length far past the file end
    cases["corrupt_chunk.glb"] = bytes(corrupt)

    wrong_magic = bytearray(glb)
    wrong_magic[0:4] = b"glTX"
    cases["wrong_magic.glb"] = bytes(wrong_magic)

    wrong_version = bytearray(glb)
    struct.pack_into("<I", wrong_version, 4, 1)
    cases["wrong_version.glb"] = bytes(wrong_version)

    # gltfpack -c: meshopt-compressed data plus an uncompressed "fallback" buffer with no
    # bytes, which tinygltf refuses before mlod sees extensionsRequired.
    doc = json.loads(bytes(glb[20 : 20 + json_length]).decode("utf-8"))
    doc["extensionsUsed"] = doc.get("extensionsUsed", []) + ["EXT_meshopt_compression"]
    doc["extensionsRequired"] = doc.get("extensionsRequired", []) + ["EXT_meshopt_compression"]
    doc["buffers"].append({"byteLength": 4096, "extensions": {"EXT_meshopt_compression": {"fallback": True}}})
    cases["required_meshopt.glb"] = glb_with_json(glb, json_length, doc)
    return cases


def glb_with_json(glb, json_length, doc):
    text = json.dumps(doc, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    rest = bytes(glb[20 + json_length :])
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def main():
    for name, data in sorted({**gltf_cases(), **glb_cases()}.items()):
        write(name, data)
        print("%-32s %6d bytes" % (name, len(data)))


if __name__ == "__main__":
    main()
