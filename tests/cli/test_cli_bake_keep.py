#!/usr/bin/env python3
"""`mlod bake` writes drop-in files: what the input holds besides the mesh survives (stdlib only).

For every bundled glTF asset (samples/assets/MANIFEST.json, kind gltf) baked to 3 levels:
the output's materials, textures and samplers are the input's JSON unchanged, it has as many
images and each image's bytes are the input's (embedded, data URI or external file); nodes
keep their indices and names; every level's primitives reference the input's materials
(level 0: exactly the materials the merged mesh nodes used); MSFT_screencoverage is strictly
decreasing and ends in 0, the levels' measured errors are non-decreasing; extensionsUsed
lists exactly the extensions present and extensionsRequired is part of it; `mlod info --json`
reads back the same materials, texture/image/sampler counts and clips.
A synthetic VRM 1.0 avatar (CesiumMan plus VRMC_vrm with humanoid, first-person, expression
and thumbnail references, a node, material and mesh extension and root extras) baked .vrm to
.vrm keeps its extensions with every reference right (morph binds on the rewritten mesh are
dropped and said). A .gltf with data-URI buffer and image and a base color KHR_texture_transform
(which the importer bakes into uv0): the image's bytes survive (in the BIN chunk of a GLB, as
the same data URI in a .gltf) and the applied transform leaves the material, another stays. The output never overwrites the input (same path, symlink, relative path,
a .gltf's .bin): exit 2 and the input unchanged. A file requiring an unknown extension, a
truncated file and an unwritable output exit 2 and leave no file (nor a .partial) behind.

Writes the baked files into OUT_DIR (the export validation set: gltf-validator checks them).

MODE "bundled" runs the bundled assets, "avatar" the VRM, overwrite and bad-input cases (two
ctest cases, each well under 3 s).

usage: test_cli_bake_keep.py MODE MLOD_EXE ASSET_DIR OUT_DIR TMP_DIR
"""
import base64
import json
import os
import shutil
import struct
import subprocess
import sys
import urllib.parse

EXIT_INPUT = 2
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def read_gltf(path):
    """(json, bin chunk or None) of a .glb/.vrm/.gltf."""
    data = open(path, "rb").read()
    if data[:4] == b"glTF":
        json_len = struct.unpack_from("<I", data, 12)[0]
        doc = json.loads(data[20:20 + json_len])
        at = 20 + json_len
        bin_chunk = None
        if at + 8 <= len(data):
            bin_len = struct.unpack_from("<I", data, at)[0]
            bin_chunk = data[at + 8:at + 8 + bin_len]
        return doc, bin_chunk
    return json.loads(data), None


def write_glb(path, doc, bin_chunk):
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text
    if bin_chunk:
        padded = bin_chunk + b"\0" * (-len(bin_chunk) % 4)
        body += struct.pack("<I4s", len(padded), b"BIN\0") + padded
    with open(path, "wb") as f:
        f.write(struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body)


def buffer_bytes(path, doc, bin_chunk, index):
    b = doc["buffers"][index]
    uri = b.get("uri")
    if uri is None:
        return bin_chunk
    if uri.startswith("data:"):
        return base64.b64decode(uri.split(",", 1)[1])
    return open(os.path.join(os.path.dirname(path), urllib.parse.unquote(uri)), "rb").read()


def image_bytes(path, doc, bin_chunk, image):
    if "bufferView" in image:
        v = doc["bufferViews"][image["bufferView"]]
        data = buffer_bytes(path, doc, bin_chunk, v["buffer"])
        off = v.get("byteOffset", 0)
        return data[off:off + v["byteLength"]]
    uri = image["uri"]
    if uri.startswith("data:"):
        return base64.b64decode(uri.split(",", 1)[1])
    return open(os.path.join(os.path.dirname(path), urllib.parse.unquote(uri)), "rb").read()


def extensions_present(v, found):
    if isinstance(v, dict):
        for key, value in v.items():
            if key == "extras":
                continue
            if key == "extensions" and isinstance(value, dict):
                found.update(value.keys())
            extensions_present(value, found)
    elif isinstance(v, list):
        for e in v:
            extensions_present(e, found)
    return found


def lod_nodes(doc):
    """The level nodes, finest first: the node with MSFT_lod, then its ids."""
    for i, n in enumerate(doc["nodes"]):
        lod = n.get("extensions", {}).get("MSFT_lod")
        if lod is not None:
            return [i] + lod["ids"]
    return [i for i, n in enumerate(doc["nodes"]) if n.get("name") == "lod0"]


def bake(exe, src, out, *extra, cwd=None):
    return subprocess.run([exe, "bake", src, "-o", out, "--ratio", "0.5", "--ratio", "0.25", *extra],
                          capture_output=True, text=True, timeout=120, cwd=cwd)


def info(exe, path):
    p = subprocess.run([exe, "info", path, "--json"], capture_output=True, text=True, timeout=120)
    return json.loads(p.stdout) if p.returncode == 0 else None


def check_kept(exe, label, src, out):
    """Everything the brief asks to keep, for one baked file."""
    a, a_bin = read_gltf(src)
    b, b_bin = read_gltf(out)
    for key in ("materials", "textures", "samplers"):
        check(a.get(key, []) == b.get(key, []), f"{label}: {key} differ from the input's")
    check(len(a.get("images", [])) == len(b.get("images", [])), f"{label}: image count differs")
    for i, (ia, ib) in enumerate(zip(a.get("images", []), b.get("images", []))):
        check(image_bytes(src, a, a_bin, ia) == image_bytes(out, b, b_bin, ib), f"{label}: image {i} bytes differ")
        check(ia.get("mimeType") == ib.get("mimeType") and ia.get("name") == ib.get("name"),
              f"{label}: image {i} mimeType/name differ")
    levels = lod_nodes(b)
    check(len(b["nodes"]) == len(a["nodes"]) + len(levels), f"{label}: {len(b['nodes'])} nodes, expected "
          f"{len(a['nodes'])} kept + {len(levels)} levels")
    for i, n in enumerate(a["nodes"]):
        check(b["nodes"][i].get("name") == n.get("name"), f"{label}: node {i} renamed or moved")
    # Level 0 uses exactly the materials of the input's skinned or joint-attached mesh nodes.
    used = set()
    for n in a["nodes"]:
        if "mesh" in n:
            for p in a["meshes"][n["mesh"]]["primitives"]:
                used.add(p.get("material", -1))
    for li, node in enumerate(levels):
        mats = {p.get("material", -1) for p in b["meshes"][b["nodes"][node]["mesh"]]["primitives"]}
        check(all(m == -1 or m < len(b.get("materials", [])) for m in mats), f"{label}: level {li} names a missing material")
        if li == 0:
            check(mats == used, f"{label}: level 0 materials {sorted(mats)}, the input's mesh nodes use {sorted(used)}")
        else:
            check(mats <= used and mats, f"{label}: level {li} materials {sorted(mats)} not among {sorted(used)}")
    top = b["nodes"][levels[0]]
    if len(levels) > 1:
        cov = top.get("extras", {}).get("MSFT_screencoverage", [])
        check(len(cov) == len(levels) and cov[-1] == 0 and all(0 <= c <= 1 for c in cov) and
              all(x > y for x, y in zip(cov, cov[1:])), f"{label}: MSFT_screencoverage {cov} is not decreasing to 0")
        errors = [b["nodes"][n].get("extras", {}).get("mlod_max_error_m") for n in levels]
        check(all(e is not None for e in errors) and errors[0] == 0 and
              all(x <= y for x, y in zip(errors, errors[1:])), f"{label}: level errors {errors} not measured/ordered")
    used_ext = set(b.get("extensionsUsed", []))
    present = extensions_present(b, set())
    check(used_ext == present, f"{label}: extensionsUsed {sorted(used_ext)} but the file holds {sorted(present)}")
    check(set(b.get("extensionsRequired", [])) <= used_ext, f"{label}: extensionsRequired not within extensionsUsed")
    check(len(b.get("animations", [])) == len(a.get("animations", [])), f"{label}: animation count differs")
    ia, ib = info(exe, src), info(exe, out)
    check(ib is not None, f"{label}: mlod info cannot read the output")
    if ia and ib:
        for key in ("materials", "textures", "images", "samplers", "joints"):
            check(ia[key] == ib[key], f"{label}: mlod info {key}: {ib[key]!r}, the input {ia[key]!r}")
        check([(c["name"], c["keys"]) for c in ia["clips"]] == [(c["name"], c["keys"]) for c in ib["clips"]],
              f"{label}: mlod info clips differ")
        check(len(ia["materials"]) == len(a.get("materials", [])), f"{label}: mlod info lists {len(ia['materials'])} "
              f"materials, the file has {len(a.get('materials', []))}")
    return a, b


def test_bundled(exe, assets, out_dir):
    manifest = json.load(open(os.path.join(assets, "MANIFEST.json")))
    sources = [e["path"] for e in manifest["files"] if e.get("kind") == "gltf"]
    check(len(sources) >= 8, f"only {len(sources)} bundled glTF assets in the manifest")
    textured = 0
    for rel in sources:
        src = os.path.join(assets, rel)
        stem = os.path.splitext(rel)[0].replace("/", "_").replace("-", "_")
        out = os.path.join(out_dir, f"kept_{stem}.glb")
        p = bake(exe, src, out)
        if p.returncode != 0:
            failures.append(f"{rel}: bake exit {p.returncode}: {p.stderr}")
            continue
        a, _ = check_kept(exe, rel, src, out)
        textured += bool(a.get("images"))
    check(textured >= 3, f"only {textured} bundled assets have images: the image checks test little")
    # One .gltf output too: its images travel in the .bin beside it.
    src = os.path.join(assets, "cesium-man/CesiumMan.glb")
    out = os.path.join(out_dir, "kept_cesium_man.gltf")
    p = bake(exe, src, out)
    check(p.returncode == 0, f"CesiumMan to .gltf: exit {p.returncode}: {p.stderr}")
    if p.returncode == 0:
        check_kept(exe, "CesiumMan.gltf", src, out)


def test_vrm(exe, assets, out_dir, tmp):
    doc, bin_chunk = read_gltf(os.path.join(assets, "cesium-man/CesiumMan.glb"))
    names = [n.get("name") for n in doc["nodes"]]
    mesh_node = next(i for i, n in enumerate(doc["nodes"]) if "mesh" in n)
    hips, head = names.index("Skeleton_torso_joint_1"), names.index("Skeleton_neck_joint_2")
    doc["extensions"] = {"VRMC_vrm": {
        "specVersion": "1.0",
        "meta": {"name": "test", "thumbnailImage": 0},
        "humanoid": {"humanBones": {"hips": {"node": hips}, "head": {"node": head}}},
        "firstPerson": {"meshAnnotations": [{"node": mesh_node, "type": "auto"}]},
        "expressions": {"preset": {"happy": {
            "morphTargetBinds": [{"node": mesh_node, "index": 0, "weight": 1.0}],
            "materialColorBinds": [{"material": 0, "type": "color", "targetValue": [1, 0, 0, 1]}]}}},
    }}
    doc["extras"] = {"author": "mlod test"}
    doc["nodes"][head]["extensions"] = {"VRMC_node_constraint": {"specVersion": "1.0",
                                                                 "constraint": {"roll": {"source": hips}}}}
    doc["materials"][0]["extensions"] = {"VRMC_materials_mtoon": {"specVersion": "1.0",
                                                                 "shadeMultiplyTexture": {"index": 0}}}
    mesh = doc["meshes"][doc["nodes"][mesh_node]["mesh"]]
    mesh["extensions"] = {"EXT_mlod_test_mesh": {"tag": 7}}
    # A material-variant mapping stays with its primitive; another primitive extension describes
    # the replaced geometry and goes (named on stderr).
    mesh["primitives"][0]["extensions"] = {"KHR_materials_variants": {"mappings": [{"material": 0, "variants": [0]}]},
                                           "EXT_mlod_test_primitive": {"geometry": 1}}
    mesh["primitives"][0]["extras"] = {"part": "body"}
    doc["extensions"]["KHR_materials_variants"] = {"variants": [{"name": "plain"}]}
    doc["textures"][0]["extensions"] = {"EXT_mlod_test_texture": {"source": 0}}
    doc["extensionsUsed"] = ["VRMC_vrm", "VRMC_node_constraint", "VRMC_materials_mtoon", "EXT_mlod_test_mesh",
                             "KHR_materials_variants", "EXT_mlod_test_primitive", "EXT_mlod_test_texture"]
    src = os.path.join(tmp, "avatar.vrm")
    write_glb(src, doc, bin_chunk)
    out = os.path.join(out_dir, "kept_avatar.vrm")
    p = bake(exe, src, out)
    if p.returncode != 0:
        failures.append(f"VRM bake: exit {p.returncode}: {p.stderr}")
        return
    check("morph-target binds dropped" in p.stderr, f"VRM: the dropped morph binds are not said: {p.stderr}")
    p_stderr = p.stderr
    a, b = check_kept(exe, "avatar.vrm", src, out)
    out_names = [n.get("name") for n in b["nodes"]]
    vrm = b.get("extensions", {}).get("VRMC_vrm")
    check(vrm is not None, "VRM: VRMC_vrm dropped")
    if vrm:
        bones = vrm["humanoid"]["humanBones"]
        check(out_names[bones["hips"]["node"]] == "Skeleton_torso_joint_1" and
              out_names[bones["head"]["node"]] == "Skeleton_neck_joint_2", f"VRM: humanBones point elsewhere: {bones}")
        ann = vrm["firstPerson"]["meshAnnotations"]
        level0 = lod_nodes(b)[0]
        check(len(ann) == 1 and ann[0]["node"] == level0 and "mesh" in b["nodes"][level0],
              f"VRM: first-person annotation {ann} is not on level 0's node {level0}")
        happy = vrm["expressions"]["preset"]["happy"]
        check(happy["morphTargetBinds"] == [], f"VRM: a morph bind on the rewritten mesh survived: {happy}")
        check(happy["materialColorBinds"][0]["material"] == 0, "VRM: material bind changed")
        check(vrm["meta"]["thumbnailImage"] == 0 and len(b["images"]) == 1, "VRM: thumbnail image moved")
    check(b.get("extras") == {"author": "mlod test"}, "VRM: root extras lost")
    check(b["nodes"][head].get("extensions", {}).get("VRMC_node_constraint", {}).get("constraint", {})
          .get("roll", {}).get("source") == hips, "VRM: the node extension or its reference changed")
    for node in lod_nodes(b):
        mesh = b["meshes"][b["nodes"][node]["mesh"]]
        check(mesh.get("extensions", {}).get("EXT_mlod_test_mesh") == {"tag": 7},
              f"VRM: level node {node}'s mesh lost the mesh extension")
        for p in mesh["primitives"]:
            check(p.get("extensions", {}).get("KHR_materials_variants") ==
                  {"mappings": [{"material": 0, "variants": [0]}]} and p.get("extras") == {"part": "body"},
                  f"VRM: level node {node}'s primitive lost its variants mapping or extras: {p}")
            check("EXT_mlod_test_primitive" not in p.get("extensions", {}), "VRM: a geometry extension survived")
    check(b["textures"][0].get("extensions") == {"EXT_mlod_test_texture": {"source": 0}}, "VRM: texture extension lost")
    for e in ("VRMC_vrm", "VRMC_node_constraint", "VRMC_materials_mtoon", "EXT_mlod_test_mesh", "KHR_materials_variants",
              "EXT_mlod_test_texture"):
        check(e in b.get("extensionsUsed", []), f"VRM: {e} missing from extensionsUsed")
    check("EXT_mlod_test_primitive" not in b.get("extensionsUsed", []) and
          "extension EXT_mlod_test_primitive dropped: it was on a mesh primitive bake rewrites" in p_stderr,
          f"VRM: the dropped primitive extension is listed or not said: {p_stderr}")


def test_texture_transform_and_data_uris(exe, assets, out_dir, tmp):
    """A .gltf with data-URI buffer and image, and a base color KHR_texture_transform on
    TEXCOORD_0 (the importer bakes it into uv0): the same transform goes from every texture of
    the material, another one stays (and is said); the image's bytes survive."""
    doc, bin_chunk = read_gltf(os.path.join(assets, "cesium-man/CesiumMan.glb"))
    view = doc["bufferViews"][doc["images"][0]["bufferView"]]
    jpeg = bin_chunk[view.get("byteOffset", 0):view.get("byteOffset", 0) + view["byteLength"]]
    doc["images"][0] = {"uri": "data:image/jpeg;base64," + base64.b64encode(jpeg).decode(), "name": "skin"}
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(bin_chunk).decode()
    same = {"offset": [0.25, 0.0], "scale": [0.5, 1.0]}
    material = doc["materials"][0]
    material["pbrMetallicRoughness"]["baseColorTexture"]["extensions"] = {"KHR_texture_transform": dict(same)}
    material["emissiveTexture"] = {"index": 0, "extensions": {"KHR_texture_transform": dict(same)}}
    material["occlusionTexture"] = {"index": 0, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0.5]}}}
    doc["extensionsUsed"] = ["KHR_texture_transform"]
    src = os.path.join(tmp, "transformed.gltf")
    with open(src, "w") as f:
        json.dump(doc, f)
    out = os.path.join(out_dir, "kept_transformed.glb")
    p = bake(exe, src, out)
    if p.returncode != 0:
        failures.append(f"texture transform bake: exit {p.returncode}: {p.stderr}")
        return
    b, b_bin = read_gltf(out)
    check(image_bytes(out, b, b_bin, b["images"][0]) == jpeg, "data-URI image bytes differ")
    check(b["images"][0].get("mimeType") == "image/jpeg" and "uri" not in b["images"][0] and
          b["images"][0].get("name") == "skin", f"a GLB keeps a data-URI image in its BIN chunk: {b['images'][0]}")
    out_gltf = os.path.join(out_dir, "kept_transformed.gltf")
    p = bake(exe, src, out_gltf)
    check(p.returncode == 0, f"texture transform bake to .gltf: {p.stderr}")
    if p.returncode == 0:
        c, _ = read_gltf(out_gltf)
        check(c["images"][0] == doc["images"][0], "a .gltf does not keep the data-URI image as it was")
    m = b["materials"][0]
    check("extensions" not in m["pbrMetallicRoughness"]["baseColorTexture"] and "extensions" not in m["emissiveTexture"],
          f"the transform baked into uv0 is still on the material: {m}")
    check(m["occlusionTexture"].get("extensions", {}).get("KHR_texture_transform") == {"offset": [0.5, 0.5]},
          "a different transform was not kept")
    check("another KHR_texture_transform" in p.stderr, f"the differing transform is not said: {p.stderr}")
    check(b.get("extensionsUsed") == ["KHR_texture_transform", "MSFT_lod"], f"extensionsUsed {b.get('extensionsUsed')}")


def test_refusals(exe, assets, tmp):
    src = os.path.join(tmp, "input.glb")
    shutil.copyfile(os.path.join(assets, "cesium-man/CesiumMan.glb"), src)
    before = open(src, "rb").read()
    link = os.path.join(tmp, "link.glb")
    if os.path.lexists(link):
        os.remove(link)
    os.symlink(src, link)
    os.makedirs(os.path.join(tmp, "sub"), exist_ok=True)
    for label, out, cwd in [("same path", src, None), ("symlink", link, None),
                            ("relative path", "sub/../input.glb", tmp), ("symlinked input", src, None)]:
        p = bake(exe, link if label == "symlinked input" else src, out, cwd=cwd)
        check(p.returncode == EXIT_INPUT and "overwrite" in p.stderr and not p.stdout,
              f"overwrite ({label}): exit {p.returncode}, stderr {p.stderr!r}")
    check(open(src, "rb").read() == before, "overwrite refusal: the input changed")
    # A .gltf input's .bin: ext.GLTF would write ext.bin, the input's buffer.
    gltf = os.path.join(tmp, "ext.gltf")
    p = bake(exe, src, gltf)
    check(p.returncode == 0, f"bake to .gltf: {p.stderr}")
    bin_before = open(os.path.join(tmp, "ext.bin"), "rb").read()
    p = bake(exe, gltf, os.path.join(tmp, "ext.GLTF"))
    check(p.returncode == EXIT_INPUT and "overwrite" in p.stderr, f"overwrite of the input's .bin: exit "
          f"{p.returncode}, {p.stderr!r}")
    check(open(os.path.join(tmp, "ext.bin"), "rb").read() == bin_before, "the input's .bin changed")

    def no_output(out, label):
        check(not os.path.exists(out) and not os.path.exists(out + ".partial"), f"{label}: a file was left behind")

    # An unknown required extension: its meaning cannot be kept, so no file is written.
    doc, bin_chunk = read_gltf(src)
    doc["extensionsUsed"] = ["EXT_mlod_unknown"]
    doc["extensionsRequired"] = ["EXT_mlod_unknown"]
    required = os.path.join(tmp, "required.glb")
    write_glb(required, doc, bin_chunk)
    out = os.path.join(tmp, "required_out.glb")
    p = bake(exe, required, out)
    check(p.returncode == EXIT_INPUT and "EXT_mlod_unknown" in p.stderr, f"unknown required extension: exit "
          f"{p.returncode}, {p.stderr!r}")
    no_output(out, "unknown required extension")
    truncated = os.path.join(tmp, "truncated.glb")
    with open(truncated, "wb") as f:
        f.write(before[:len(before) // 2])
    out = os.path.join(tmp, "truncated_out.glb")
    p = bake(exe, truncated, out)
    check(p.returncode == EXIT_INPUT and "truncated.glb" in p.stderr, f"truncated input: exit {p.returncode}")
    no_output(out, "truncated input")
    out = os.path.join(tmp, "no_such_dir", "out.glb")
    p = bake(exe, src, out)
    check(p.returncode == EXIT_INPUT and "out.glb" in p.stderr, f"unwritable output: exit {p.returncode}, {p.stderr!r}")
    no_output(out, "unwritable output")


def main():
    mode = sys.argv[1]
    exe, assets, out_dir, tmp = (os.path.abspath(a) for a in sys.argv[2:6])
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(tmp, exist_ok=True)
    if mode == "bundled":
        test_bundled(exe, assets, out_dir)
    elif mode == "avatar":
        test_vrm(exe, assets, out_dir, tmp)
        test_texture_transform_and_data_uris(exe, assets, out_dir, tmp)
        test_refusals(exe, assets, tmp)
    else:
        print(f"unknown mode {mode!r} (bundled or avatar)")
        return 2
    for f in failures:
        print("FAIL:", f)
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
