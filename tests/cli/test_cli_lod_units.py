#!/usr/bin/env python3
"""`mlod lod` does not depend on the units a rig is stored in (stdlib only).

A bundled character with every length times 128 (a centimetre-class rig; a power of two, so
every float product scales exactly) and times 1/128 must report the same levels, every error
times the scale and every 'from' distance times the scale (the default radius is the
character's own). Before, the motion tree's 3 cm points and the 1-unit default radius were
absolute: a centimetre rig chose other keys and other distances.

usage: test_cli_lod_units.py MLOD_EXE ASSET_DIR TMP_DIR
"""
import array
import json
import os
import struct
import subprocess
import sys

COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}


def read_glb(path):
    with open(path, "rb") as f:
        data = f.read()
    json_len = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + json_len])
    bin_len = struct.unpack_from("<I", data, 20 + json_len)[0]
    return doc, bytearray(data[28 + json_len:28 + json_len + bin_len])


def write_glb(path, doc, blob):
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    blob = bytes(blob) + b"\0" * (-len(blob) % 4)
    out = struct.pack("<III", 0x46546C67, 2, 28 + len(text) + len(blob))
    out += struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    with open(path, "wb") as f:
        f.write(out)


def scale_floats(doc, blob, accessor, s, components=None):
    """Multiplies the chosen components of a float accessor by s, in place."""
    a = doc["accessors"][accessor]
    assert a["componentType"] == 5126 and "sparse" not in a
    n = COMPONENTS[a["type"]]
    view = doc["bufferViews"][a["bufferView"]]
    stride = view.get("byteStride", 4 * n)
    base = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    for i in range(a["count"]):
        row = array.array("f", blob[base + i * stride:base + i * stride + 4 * n])
        for c in (components if components is not None else range(n)):
            row[c] *= s
        blob[base + i * stride:base + i * stride + 4 * n] = row.tobytes()
    for key in ("min", "max"):  # s > 0: the bounds scale with the values
        if key in a:
            a[key] = [v * s if components is None or c in components else v for c, v in enumerate(a[key])]


def scaled_copy(src, dst, s):
    """Every length of the file times s: positions, node translations, inverse-bind
    translations and translation keys (rotations and scales are unitless)."""
    doc, blob = read_glb(src)
    done = set()

    def once(acc, components=None):
        if acc not in done:
            done.add(acc)
            scale_floats(doc, blob, acc, s, components)
    for node in doc["nodes"]:
        if "translation" in node:
            node["translation"] = [v * s for v in node["translation"]]
        if "matrix" in node:
            node["matrix"] = [v * s if 12 <= i < 15 else v for i, v in enumerate(node["matrix"])]
    for mesh in doc["meshes"]:
        for p in mesh["primitives"]:
            once(p["attributes"]["POSITION"])
    for skin in doc.get("skins", []):
        if "inverseBindMatrices" in skin:
            once(skin["inverseBindMatrices"], [12, 13, 14])
    for anim in doc.get("animations", []):
        for ch in anim["channels"]:
            if ch["target"]["path"] == "translation":
                once(anim["samplers"][ch["sampler"]]["output"])
    write_glb(dst, doc, blob)


def lod(exe, path):
    r = subprocess.run([exe, "lod", path, "--json"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise SystemExit(f"{path}: exit {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def close(a, b, rel=1e-5):
    if a is None or b is None:
        return a is None and b is None
    return abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-30


def main():
    exe, assets, tmp = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(tmp, exist_ok=True)
    failures = []
    src = os.path.join(assets, "rigged-simple", "RiggedSimple.glb")
    ref = lod(exe, src)
    for s in (128.0, 1.0 / 128.0):
        dst = os.path.join(tmp, f"RiggedSimple_x{s:g}.glb")
        scaled_copy(src, dst, s)
        got = lod(exe, dst)
        if not close(got["radius"], ref["radius"] * s):
            failures.append(f"x{s:g}: default radius {got['radius']} vs {ref['radius']} x {s:g}")
        for cr, cg in zip(ref["clips"], got["clips"]):
            for layer in ("skeleton", "mesh", "motion"):
                a, b = cr[layer] or [], cg[layer] or []
                if len(a) != len(b):
                    failures.append(f"x{s:g} {cr['clip']} {layer}: {len(b)} levels, {len(a)} in metres")
                    continue
                for x, y in zip(a, b):
                    counts = [x.get(k) == y.get(k) for k in ("joints", "triangles", "keys")]
                    ok = all(counts) and close(y["max_error_m"], x["max_error_m"] * s) and \
                        close(y["rms_error_m"], x["rms_error_m"] * s) and \
                        close(y["from_m"], None if x["from_m"] is None else x["from_m"] * s)
                    if not ok:
                        failures.append(f"x{s:g} {cr['clip']} {layer} level {x['level']}: {y} vs {x}")
                        break
    for f in failures:
        print("FAIL:", f)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
