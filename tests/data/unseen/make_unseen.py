#!/usr/bin/env python3
"""Derives 'unseen' characters and mocap from the bundled assets: the classes of input that real
files have and the bundled ones mostly do not (python3 + numpy only; glTF JSON + .bin written here).

usage: make_unseen.py OUT_DIR [--source FILE.glb|.gltf] [--bvh FILE.bvh] [--only NAME,...]

Every glTF variant keeps the source's geometry and motion (up to the stated change), so a variant
that imports differently from its source, or chooses other levels where it should not, is a defect:
  scale100, scale001   every length x100 / x0.01 (a centimetre rig; a rig in hectometres)
  zup                  a Z-up root rotation above the scene
  extra_nodes          a non-joint node (rotation + translation) between each joint and its joints
  permuted             skin.joints listed children first (not parent-first), JOINTS_0 remapped
  influences8          JOINTS_1/WEIGHTS_1: each weight split 60/40 over two slots (duplicates)
  weights_unnormalized every vertex's weights scaled by a factor in [0.6, 1.6]
  weights_u8, weights_u16  UNSIGNED_BYTE / UNSIGNED_SHORT normalized weights
  two_meshes           the triangles split over two meshes (two nodes) sharing one skin
  multi_primitive      one mesh of three primitives
  unused_joints        four leaf joints no vertex uses, added to the skin
  step, cubicspline    every sampler STEP / CUBICSPLINE (Catmull-Rom tangents)
  mixed_times          each channel keeps its own subset of the key times
  one_key              every channel has a single key
  translate_all        a translation channel on every joint (bind translation + a small wobble)
  scaled_bind          the RobotExpressive class: bind shape stored x100, the IBMs scale it back,
                       the skinned mesh node scaled x100 (glTF says: ignored)
BVH variants (from --bvh):
  bvh_order            every rotation reordered (ZXY -> XYZ ...), angles recomputed, same motion
  bvh_metres           lengths in metres with a non-zero root OFFSET (load with --unit 1)
  bvh_six_channels     six channels on every joint (position channels hold the OFFSET)
  bvh_truncated        the file cut inside a frame line
  bvh_tabs             tabs, CRLF and a 'Frame Time:' without spaces
"""
import argparse
import json
import math
import os
import struct
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
NCOMP = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
DTYPE = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
NORM_MAX = {5120: 127.0, 5121: 255.0, 5122: 32767.0, 5123: 65535.0}


# ---------------------------------------------------------------------------------------------
# A glTF document with every accessor decoded (floats for normalized ones).

class Doc:
    def __init__(self, path):
        raw = open(path, "rb").read()
        if raw[:4] == b"glTF":
            jlen = struct.unpack_from("<I", raw, 12)[0]
            self.j = json.loads(raw[20:20 + jlen])
            blen = struct.unpack_from("<I", raw, 20 + jlen)[0]
            bins = [raw[28 + jlen:28 + jlen + blen]]
        else:
            self.j = json.loads(raw)
            bins = []
            for b in self.j["buffers"]:
                uri = b["uri"]
                if uri.startswith("data:"):
                    import base64
                    bins.append(base64.b64decode(uri.split(",", 1)[1]))
                else:
                    bins.append(open(os.path.join(os.path.dirname(path), uri), "rb").read())
        self.acc = []  # per accessor: dict(data=np.ndarray (count, ncomp), ct, normalized, type)
        for a in self.j["accessors"]:
            n = NCOMP[a["type"]]
            ct = a["componentType"]
            dt = np.dtype(DTYPE[ct])
            v = self.j["bufferViews"][a["bufferView"]]
            buf = bins[v.get("buffer", 0)]
            stride = v.get("byteStride", dt.itemsize * n)
            start = v.get("byteOffset", 0) + a.get("byteOffset", 0)
            rows = np.empty((a["count"], n), dt)
            for i in range(a["count"]):
                rows[i] = np.frombuffer(buf, dt, n, start + i * stride)
            data = rows.astype(np.float64)
            if a.get("normalized"):
                data = data / NORM_MAX[ct]
            self.acc.append(dict(data=data, ct=ct, normalized=bool(a.get("normalized")), type=a["type"]))
        self.j.pop("images", None)
        self.j.pop("textures", None)
        self.j.pop("samplers", None)
        for m in self.j.get("materials", []):
            for k in list(m.keys()):
                if k.endswith("Texture"):
                    del m[k]
            pbr = m.get("pbrMetallicRoughness", {})
            for k in list(pbr.keys()):
                if k.endswith("Texture"):
                    del pbr[k]

    def add(self, data, type_, ct=5126, normalized=False):
        self.acc.append(dict(data=np.asarray(data, np.float64).reshape(len(data), NCOMP[type_]), ct=ct,
                             normalized=normalized, type=type_))
        return len(self.acc) - 1

    def nodes(self):
        return self.j["nodes"]

    def skin(self):
        return self.j["skins"][0]

    def skinned_prims(self):
        for n in self.nodes():
            if "mesh" in n and "skin" in n:
                for p in self.j["meshes"][n["mesh"]]["primitives"]:
                    yield p

    def write(self, out_dir, name):
        blob = bytearray()
        views = []
        accessors = []
        for a in self.acc:
            data = a["data"]
            ct = a["ct"]
            if a["normalized"]:
                data = np.round(np.clip(data, 0, 1) * NORM_MAX[ct])
            arr = data.astype(DTYPE[ct])
            size = np.dtype(DTYPE[ct]).itemsize
            row = size * NCOMP[a["type"]]
            if row % 4:  # vertex attributes need 4-byte aligned rows
                pad = (4 - row % 4) // size
                arr = np.concatenate([arr, np.zeros((len(arr), pad), arr.dtype)], axis=1)
            while len(blob) % 4:
                blob.append(0)
            view = dict(buffer=0, byteOffset=len(blob), byteLength=arr.nbytes)
            if arr.shape[1] != NCOMP[a["type"]]:
                view["byteStride"] = arr.shape[1] * size
            blob += arr.tobytes()
            views.append(view)
            acc = dict(bufferView=len(views) - 1, componentType=ct, count=len(data), type=a["type"])
            if a["normalized"]:
                acc["normalized"] = True
            if ct == 5126 and a["type"] != "MAT4":
                acc["min"] = [float(x) for x in arr[:, :NCOMP[a["type"]]].min(axis=0)]
                acc["max"] = [float(x) for x in arr[:, :NCOMP[a["type"]]].max(axis=0)]
            accessors.append(acc)
        j = json.loads(json.dumps(self.j))
        j["accessors"] = accessors
        j["bufferViews"] = views
        j["buffers"] = [dict(byteLength=len(blob), uri=name + ".bin")]
        j.setdefault("asset", {})["generator"] = "mlod tests/data/unseen/make_unseen.py"
        with open(os.path.join(out_dir, name + ".bin"), "wb") as f:
            f.write(blob)
        with open(os.path.join(out_dir, name + ".gltf"), "w") as f:
            json.dump(j, f, separators=(",", ":"))
        return os.path.join(out_dir, name + ".gltf")


# ---------------------------------------------------------------------------------------------
# Quaternion / matrix helpers (glTF: x, y, z, w; column-major matrices).

def qmul(a, b):
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def qconj(q):
    return q * np.array([-1, -1, -1, 1.0])


def qrot(q, v):
    p = np.concatenate([v, np.zeros(v.shape[:-1] + (1,))], axis=-1)
    return qmul(qmul(q, p), qconj(q))[..., :3]


def axis_angle(axis, deg):
    axis = np.asarray(axis, np.float64) / np.linalg.norm(axis)
    h = math.radians(deg) / 2
    return np.concatenate([axis * math.sin(h), [math.cos(h)]])


def node_matrix(n):
    if "matrix" in n:
        return np.array(n["matrix"], np.float64).reshape(4, 4).T
    t = np.array(n.get("translation", [0, 0, 0]), np.float64)
    x, y, z, w = n.get("rotation", [0, 0, 0, 1])
    s = np.array(n.get("scale", [1, 1, 1]), np.float64)
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * s
    m[:3, 3] = t
    return m


def parents(doc):
    p = {}
    for i, n in enumerate(doc.nodes()):
        for c in n.get("children", []):
            p[c] = i
    return p


def world(doc, i, par):
    m = node_matrix(doc.nodes()[i])
    while i in par:
        i = par[i]
        m = node_matrix(doc.nodes()[i]) @ m
    return m


def channels(doc, path=None):
    for anim in doc.j.get("animations", []):
        for ch in anim["channels"]:
            if path is None or ch["target"]["path"] == path:
                yield anim, ch, anim["samplers"][ch["sampler"]]


def sampler_values(doc, s):
    """(times, values, stride): CUBICSPLINE outputs hold in-tangent, value, out-tangent."""
    return doc.acc[s["input"]]["data"][:, 0], doc.acc[s["output"]]["data"], 3 if s.get("interpolation") == "CUBICSPLINE" else 1


def scale_matrix_translation(n, s):
    if "matrix" in n:
        m = list(n["matrix"])
        m[12:15] = [x * s for x in m[12:15]]
        n["matrix"] = m
    elif "translation" in n:
        n["translation"] = [x * s for x in n["translation"]]


# ---------------------------------------------------------------------------------------------
# glTF variants. Each edits a fresh Doc in place.

def v_scale(doc, s):
    for n in doc.nodes():
        scale_matrix_translation(n, s)
    for p in doc.skinned_prims():
        doc.acc[p["attributes"]["POSITION"]]["data"] *= s
        for t in p.get("targets", []):
            if "POSITION" in t:
                doc.acc[t["POSITION"]]["data"] *= s
    for skin in doc.j["skins"]:
        if "inverseBindMatrices" in skin:
            m = doc.acc[skin["inverseBindMatrices"]]["data"]
            m[:, 12:15] *= s
    done = set()
    for _, _, smp in channels(doc, "translation"):
        if smp["output"] not in done:
            done.add(smp["output"])
            doc.acc[smp["output"]]["data"] *= s


def v_zup(doc):
    scene = doc.j["scenes"][doc.j.get("scene", 0)]
    doc.nodes().append(dict(name="ZUpRoot", rotation=list(axis_angle([1, 0, 0], 90)), children=scene["nodes"]))
    scene["nodes"] = [len(doc.nodes()) - 1]


def joint_set(doc):
    return {j for s in doc.j["skins"] for j in s["joints"]}


def v_extra_nodes(doc):
    """Between each joint and each child joint, a node N = T(d) R; the child's local becomes
    (R^-1 (t - d), r^-1 q), keys included, so every joint's model transform is unchanged."""
    joints = joint_set(doc)
    r = axis_angle([0.3, 1.0, -0.2], 35.0)
    rinv = qconj(r)
    nodes = doc.nodes()
    changed_outputs = {}
    for ji in sorted(joints):
        kids = nodes[ji].get("children", [])
        for k, c in enumerate(kids):
            if c not in joints:
                continue
            cn = nodes[c]
            if "matrix" in cn:
                continue
            t = np.array(cn.get("translation", [0, 0, 0]), np.float64)
            d = 0.5 * t
            nodes.append(dict(name="between_%d_%d" % (ji, c), translation=list(d), rotation=list(r), children=[c]))
            kids[k] = len(nodes) - 1
            cn["translation"] = list(qrot(rinv, t - d))
            cn["rotation"] = list(qmul(rinv, np.array(cn.get("rotation", [0, 0, 0, 1]), np.float64)))
            changed_outputs[c] = d
    for _, ch, smp in channels(doc):
        c = ch["target"]["node"]
        if c not in changed_outputs or ch["target"]["path"] not in ("translation", "rotation"):
            continue
        key = (smp["output"], ch["target"]["path"])
        out = doc.acc[smp["output"]]
        data = out["data"]
        # a private copy: outputs may be shared between channels
        new = data.copy()
        stride = 3 if smp.get("interpolation") == "CUBICSPLINE" else 1
        for i in range(len(new)):
            tangent = stride == 3 and i % 3 != 1
            if ch["target"]["path"] == "translation":
                new[i] = qrot(rinv, new[i] - (0 if tangent else changed_outputs[c]))
            else:
                new[i] = qmul(rinv, new[i])
        smp["output"] = doc.add(new, out["type"], out["ct"], out["normalized"])


def remap_joints(doc, perm_new_of_old):
    for p in doc.skinned_prims():
        for k in ("JOINTS_0", "JOINTS_1"):
            if k in p["attributes"]:
                a = doc.acc[p["attributes"][k]]
                a["data"] = perm_new_of_old[a["data"].astype(np.int64)].astype(np.float64)


def v_permuted(doc):
    """skin.joints in reverse depth order (children before parents)."""
    skin = doc.skin()
    joints = skin["joints"]
    par = parents(doc)

    def depth(n):
        d = 0
        while n in par:
            n = par[n]
            d += 1
        return d
    order = sorted(range(len(joints)), key=lambda i: (-depth(joints[i]), i))  # new slot -> old slot
    new_of_old = np.empty(len(joints), np.int64)
    for new, old in enumerate(order):
        new_of_old[old] = new
    # Several primitives may share one JOINTS accessor: remap each accessor once.
    seen = set()
    for p in doc.skinned_prims():
        for k in ("JOINTS_0", "JOINTS_1"):
            if k in p["attributes"] and p["attributes"][k] not in seen:
                seen.add(p["attributes"][k])
                a = doc.acc[p["attributes"][k]]
                a["data"] = new_of_old[a["data"].astype(np.int64)].astype(np.float64)
    skin["joints"] = [joints[i] for i in order]
    if "inverseBindMatrices" in skin:
        ibm = doc.acc[skin["inverseBindMatrices"]]
        skin["inverseBindMatrices"] = doc.add(ibm["data"][order], "MAT4")
    skin.pop("skeleton", None)


def prim_weights(doc, p):
    j = doc.acc[p["attributes"]["JOINTS_0"]]["data"]
    w = doc.acc[p["attributes"]["WEIGHTS_0"]]["data"]
    return j, w


def v_influences8(doc):
    """Each of the 4 weights is split 60/40 over JOINTS_0 and JOINTS_1 (the same joint twice:
    duplicates the importer merges)."""
    for p in doc.skinned_prims():
        if "JOINTS_1" in p["attributes"]:
            continue
        j, w = prim_weights(doc, p)
        w0 = w * 0.6
        w1 = w * 0.4
        p["attributes"]["WEIGHTS_0"] = doc.add(w0, "VEC4")
        p["attributes"]["WEIGHTS_1"] = doc.add(w1, "VEC4")
        p["attributes"]["JOINTS_0"] = doc.add(j, "VEC4", 5123)
        p["attributes"]["JOINTS_1"] = doc.add(j, "VEC4", 5123)


def v_weights_unnormalized(doc):
    rng = np.random.default_rng(7)
    for p in doc.skinned_prims():
        j, w = prim_weights(doc, p)
        f = rng.uniform(0.6, 1.6, size=(len(w), 1))
        p["attributes"]["WEIGHTS_0"] = doc.add(w * f, "VEC4")


def quantize_weights(w, top):
    q = np.round(w * top)
    # put the rounding remainder on the largest weight so each vertex sums to exactly 1
    big = np.argmax(q, axis=1)
    q[np.arange(len(q)), big] += top - q.sum(axis=1)
    return q / top


def v_weights_int(doc, ct):
    for p in doc.skinned_prims():
        j, w = prim_weights(doc, p)
        w = w / np.maximum(w.sum(axis=1, keepdims=True), 1e-30)
        p["attributes"]["WEIGHTS_0"] = doc.add(quantize_weights(w, NORM_MAX[ct]), "VEC4", ct, True)


def first_skinned_node(doc):
    for i, n in enumerate(doc.nodes()):
        if "mesh" in n and "skin" in n:
            return i, n
    raise SystemExit("no skinned mesh")


def split_indices(doc, p, parts):
    idx = doc.acc[p["indices"]]["data"][:, 0]
    tris = idx.reshape(-1, 3)
    cuts = [len(tris) * k // parts for k in range(parts + 1)]
    return [tris[cuts[k]:cuts[k + 1]].reshape(-1) for k in range(parts)]


def v_two_meshes(doc):
    i, n = first_skinned_node(doc)
    mesh = doc.j["meshes"][n["mesh"]]
    p = mesh["primitives"][0]
    a, b = split_indices(doc, p, 2)
    ct = doc.acc[p["indices"]]["ct"]
    p2 = json.loads(json.dumps(p))
    p["indices"] = doc.add(a, "SCALAR", ct)
    p2["indices"] = doc.add(b, "SCALAR", ct)
    doc.j["meshes"].append(dict(name="second_half", primitives=[p2]))
    doc.nodes().append(dict(name="second_half", mesh=len(doc.j["meshes"]) - 1, skin=n["skin"]))
    scene = doc.j["scenes"][doc.j.get("scene", 0)]
    scene["nodes"].append(len(doc.nodes()) - 1)


def v_multi_primitive(doc):
    i, n = first_skinned_node(doc)
    mesh = doc.j["meshes"][n["mesh"]]
    p = mesh["primitives"][0]
    ct = doc.acc[p["indices"]]["ct"]
    prims = []
    for part in split_indices(doc, p, 3):
        q = json.loads(json.dumps(p))
        q["indices"] = doc.add(part, "SCALAR", ct)
        prims.append(q)
    mesh["primitives"] = prims + mesh["primitives"][1:]


def v_unused_joints(doc):
    skin = doc.skin()
    par = parents(doc)
    nodes = doc.nodes()
    ibm = doc.acc[skin["inverseBindMatrices"]]["data"] if "inverseBindMatrices" in skin else None
    new_rows = []
    for k, at in enumerate(skin["joints"][:4]):
        nodes.append(dict(name="unused_%d" % k, translation=[0.01 * (k + 1), 0.02, 0.0]))
        c = len(nodes) - 1
        nodes[at].setdefault("children", []).append(c)
        par[c] = at
        skin["joints"].append(c)
        new_rows.append(np.linalg.inv(world(doc, c, par)).T.reshape(16))
    if ibm is not None:
        skin["inverseBindMatrices"] = doc.add(np.concatenate([ibm, np.array(new_rows)]), "MAT4")


def v_interp(doc, mode):
    for anim in doc.j.get("animations", []):
        for s in anim["samplers"]:
            if s.get("interpolation", "LINEAR") != "LINEAR":
                continue
            if mode == "STEP":
                s["interpolation"] = "STEP"
                continue
            t = doc.acc[s["input"]]["data"][:, 0]
            v = doc.acc[s["output"]]["data"]
            # Catmull-Rom tangents in value units per second, scaled by the key interval (glTF)
            m = np.zeros_like(v)
            if len(t) > 1:
                m[1:-1] = (v[2:] - v[:-2]) / (t[2:] - t[:-2])[:, None]
                m[0] = (v[1] - v[0]) / (t[1] - t[0])
                m[-1] = (v[-1] - v[-2]) / (t[-1] - t[-2])
            out = np.empty((3 * len(v), v.shape[1]))
            out[0::3] = m  # in-tangent
            out[1::3] = v
            out[2::3] = m  # out-tangent
            s["interpolation"] = "CUBICSPLINE"
            s["output"] = doc.add(out, doc.acc[s["output"]]["type"])


def v_mixed_times(doc):
    for anim in doc.j.get("animations", []):
        for ci, ch in enumerate(anim["channels"]):
            s = anim["samplers"][ch["sampler"]]
            t, v, stride = sampler_values(doc, s)
            if stride != 1 or len(t) < 4:
                continue
            step = 1 + ci % 3
            keep = sorted(set(range(0, len(t), step)) | {len(t) - 1})
            anim["samplers"].append(dict(input=doc.add(t[keep], "SCALAR"),
                                         output=doc.add(v[keep], doc.acc[s["output"]]["type"]),
                                         interpolation=s.get("interpolation", "LINEAR")))
            ch["sampler"] = len(anim["samplers"]) - 1


def v_one_key(doc):
    for anim in doc.j.get("animations", []):
        for s in anim["samplers"]:
            t, v, stride = sampler_values(doc, s)
            s["input"] = doc.add(t[:1], "SCALAR")
            s["output"] = doc.add(v[stride // 2: stride // 2 + 1], doc.acc[s["output"]]["type"])
            s["interpolation"] = "LINEAR"


def v_translate_all(doc):
    nodes = doc.nodes()
    for anim in doc.j.get("animations", []):
        have = {ch["target"]["node"] for ch in anim["channels"] if ch["target"]["path"] == "translation"}
        t = None
        for ch in anim["channels"]:
            t = doc.acc[anim["samplers"][ch["sampler"]]["input"]]["data"][:, 0]
            break
        if t is None:
            continue
        for j in sorted(joint_set(doc) - have):
            n = nodes[j]
            if "matrix" in n:
                continue
            base = np.array(n.get("translation", [0, 0, 0]), np.float64)
            wob = 0.01 * max(np.linalg.norm(base), 1e-3) * np.sin(2 * np.pi * (t - t[0]) / max(t[-1] - t[0], 1e-3))
            vals = base[None, :] + wob[:, None] * np.array([1.0, 0.0, 0.0])
            anim["samplers"].append(dict(input=doc.add(t, "SCALAR"), output=doc.add(vals, "VEC3")))
            anim["channels"].append(dict(sampler=len(anim["samplers"]) - 1, target=dict(node=j, path="translation")))


def v_scaled_bind(doc):
    """Bind shape x100, IBM' = IBM * S(1/100): the same skinned result; mesh node scale 100."""
    for p in doc.skinned_prims():
        doc.acc[p["attributes"]["POSITION"]]["data"] *= 100.0
    for skin in doc.j["skins"]:
        m = doc.acc[skin["inverseBindMatrices"]]["data"]
        mats = m.reshape(-1, 4, 4).transpose(0, 2, 1)  # row-major
        s = np.diag([0.01, 0.01, 0.01, 1.0])
        mats = mats @ s
        skin["inverseBindMatrices"] = doc.add(mats.transpose(0, 2, 1).reshape(-1, 16), "MAT4")
    for n in doc.nodes():
        if "mesh" in n and "skin" in n:
            n.pop("matrix", None)
            n["scale"] = [100.0, 100.0, 100.0]


GLTF_VARIANTS = {
    "scale100": lambda d: v_scale(d, 100.0),
    "scale001": lambda d: v_scale(d, 0.01),
    "zup": v_zup,
    "extra_nodes": v_extra_nodes,
    "permuted": v_permuted,
    "influences8": v_influences8,
    "weights_unnormalized": v_weights_unnormalized,
    "weights_u8": lambda d: v_weights_int(d, 5121),
    "weights_u16": lambda d: v_weights_int(d, 5123),
    "two_meshes": v_two_meshes,
    "multi_primitive": v_multi_primitive,
    "unused_joints": v_unused_joints,
    "step": lambda d: v_interp(d, "STEP"),
    "cubicspline": lambda d: v_interp(d, "CUBICSPLINE"),
    "mixed_times": v_mixed_times,
    "one_key": v_one_key,
    "translate_all": v_translate_all,
    "scaled_bind": v_scaled_bind,
    "copy": lambda d: None,
}


# ---------------------------------------------------------------------------------------------
# BVH variants (text level).

AXES = {"X": 0, "Y": 1, "Z": 2}


def rot(axis, deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    i = AXES[axis]
    m = np.eye(3)
    a, b = [k for k in range(3) if k != i]
    m[a, a], m[a, b], m[b, a], m[b, b] = c, -s, s, c
    if i == 1:  # Ry has the sine signs swapped
        m[a, b], m[b, a] = s, -s
    return m


def euler_matrix(order, angles):
    m = np.eye(3)
    for ax, a in zip(order, angles):
        m = m @ rot(ax, a)
    return m


def euler_angles(order, m):
    """Angles (degrees) of m = R_order[0] R_order[1] R_order[2] (three distinct axes)."""
    i, j, k = (AXES[c] for c in order)
    sign = 1.0 if (j - i) % 3 == 1 else -1.0
    b = math.asin(max(-1.0, min(1.0, sign * m[i, k])))
    a = math.atan2(-sign * m[j, k], m[k, k])
    c = math.atan2(-sign * m[i, j], m[i, i])
    return [math.degrees(a), math.degrees(b), math.degrees(c)]


class Bvh:
    def __init__(self, path):
        text = open(path).read().replace("\r\n", "\n")
        head, motion = text.split("MOTION", 1)
        self.head = head.split("\n")
        lines = [l for l in motion.split("\n") if l.strip()]
        self.frames_line, self.time_line = lines[0], lines[1]
        self.frames = [list(map(float, l.split())) for l in lines[2:]]
        self.channels = []  # per joint: (line index, names)
        for li, l in enumerate(self.head):
            w = l.split()
            if w and w[0] == "CHANNELS":
                self.channels.append((li, w[2:]))

    def text(self, head=None, frames=None, sep=" "):
        head = self.head if head is None else head
        frames = self.frames if frames is None else frames
        out = "\n".join(head) + "MOTION\n" + self.frames_line + "\n" + self.time_line + "\n"
        out += "".join(sep.join("%.6f" % x for x in f) + "\n" for f in frames)
        return out


def b_order(b):
    new_orders = {"ZXY": "XYZ", "ZYX": "YXZ", "XYZ": "ZXY", "YXZ": "ZYX", "XZY": "YZX", "YZX": "XZY"}
    head = list(b.head)
    frames = [list(f) for f in b.frames]
    col = 0
    for li, names in b.channels:
        rots = [n for n in names if n.endswith("rotation")]
        order = "".join(n[0] for n in rots)
        new = new_orders[order]
        pos = [n for n in names if n.endswith("position")]
        new_names = pos + [c + "rotation" for c in new]  # positions first, then the new order
        rcols = [col + names.index(n) for n in rots]
        pcols = [col + names.index(n) for n in pos]
        for f in frames:
            vals = [f[c] for c in pcols]
            m = euler_matrix(order, [f[c] for c in rcols])
            ang = euler_angles(new, m)
            assert np.allclose(euler_matrix(new, ang), m, atol=1e-9)
            f[col:col + len(names)] = vals + ang
        indent = head[li][:len(head[li]) - len(head[li].lstrip())]
        head[li] = "%sCHANNELS %d %s" % (indent, len(names), " ".join(new_names))
        col += len(names)
    return b.text(head, frames)


def b_metres(b, unit=0.056444):
    """Every length x unit (CMU's inches/0.45 to metres) and a root OFFSET (0.1, 0.2, 0.3) m."""
    head = list(b.head)
    first = True
    for li, l in enumerate(head):
        w = l.split()
        if w and w[0] == "OFFSET":
            v = [float(x) * unit for x in w[1:]]
            if first:
                v = [0.1, 0.2, 0.3]
                first = False
            indent = l[:len(l) - len(l.lstrip())]
            head[li] = indent + "OFFSET " + " ".join("%.6f" % x for x in v)
    frames = [list(f) for f in b.frames]
    col = 0
    for li, names in b.channels:
        for k, n in enumerate(names):
            if n.endswith("position"):
                for f in frames:
                    f[col + k] *= unit
        col += len(names)
    return b.text(head, frames)


def b_six_channels(b):
    head = list(b.head)
    frames = [list(f) for f in b.frames]
    offsets = []
    joint_offset = None
    for li, l in enumerate(head):
        w = l.split()
        if w and w[0] == "OFFSET":
            joint_offset = [float(x) for x in w[1:]]
        if w and w[0] == "CHANNELS":
            offsets.append(joint_offset)
    col = 0
    out = [[] for _ in frames]
    for (li, names), off in zip(b.channels, offsets):
        if len(names) == 3:
            indent = head[li][:len(head[li]) - len(head[li].lstrip())]
            head[li] = indent + "CHANNELS 6 Xposition Yposition Zposition " + " ".join(names)
            for o, f in zip(out, frames):
                o.extend(off + f[col:col + 3])
        else:
            for o, f in zip(out, frames):
                o.extend(f[col:col + len(names)])
        col += len(names)
    return b.text(head, out)


def b_truncated(b):
    t = b.text()
    cut = t.rfind("\n", 0, len(t) - 1)
    return t[:cut + 1 + (len(t) - cut) // 2]


def b_tabs(b):
    head = [l.replace("    ", "\t").replace("  ", "\t") for l in b.head]
    t = b.text(head, sep="\t").replace(b.time_line, b.time_line.replace("Frame Time: ", "Frame Time:\t"))
    return t.replace("\n", "\r\n")


BVH_VARIANTS = {"bvh_order": b_order, "bvh_metres": b_metres, "bvh_six_channels": b_six_channels,
                "bvh_truncated": b_truncated, "bvh_tabs": b_tabs}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out_dir")
    ap.add_argument("--source", default=os.path.join(ROOT, "samples/assets/cesium-man/CesiumMan.glb"))
    ap.add_argument("--bvh", default=os.path.join(ROOT, "samples/assets/mocap-cmu-bvh/131_01.bvh"))
    ap.add_argument("--only", default="")
    ap.add_argument("--prefix", default="")
    args = ap.parse_args()
    os.makedirs(args.out_dir, exist_ok=True)
    only = set(filter(None, args.only.split(",")))
    base = args.prefix or os.path.splitext(os.path.basename(args.source))[0]
    for name, fn in GLTF_VARIANTS.items():
        if only and name not in only:
            continue
        doc = Doc(args.source)
        fn(doc)
        print(doc.write(args.out_dir, "%s_%s" % (base, name)))
    bbase = os.path.splitext(os.path.basename(args.bvh))[0]
    for name, fn in BVH_VARIANTS.items():
        if only and name not in only:
            continue
        path = os.path.join(args.out_dir, "%s_%s.bvh" % (bbase, name))
        with open(path, "w", newline="") as f:
            f.write(fn(Bvh(args.bvh)))
        print(path)


if __name__ == "__main__":
    main()
