#!/usr/bin/env python3
"""`mlod lod` on every bundled asset and on bad input (stdlib only).

Every file listed in MANIFEST.json as glTF (and every bundled .bvh) must give a report whose
layers start at level 0 with zero error, rms at most max, whose
'from' distances rise with the level where given, and whose levels get used from farther
away at a smaller tolerance. Bad input: a missing file (exit 2), a non-positive --tolerance
or --fov >= 180 (exit 1), an unknown clip (exit 2).

usage: test_cli_lod.py MLOD_EXE ASSET_DIR
"""
import glob
import json
import os
import subprocess
import sys

from sweep import swept


def run(exe, *args):
    return subprocess.run([exe, "lod", *args], capture_output=True, text=True, timeout=600)


def check(failures, label, report):
    clips = report.get("clips", [])
    if not clips:
        failures.append(f"{label}: no clips")
    for c in clips:
        baked = c.get("baked")
        if baked is not None and not (baked["samples"] >= 1 and baked["bytes"] > 0 and
                                      0 <= baked["rms_error_m"] <= baked["max_error_m"] + 1e-12):
            failures.append(f"{label}: baked level {baked}")
        layers = [c[name] for name in ("skeleton", "mesh", "motion")]
        if not any(layers):
            failures.append(f"{label}: no layer has levels")
        for name, levels in zip(("skeleton", "mesh", "motion"), layers):
            if not levels:
                continue
            # Level 0 is exact; it is used from the start unless a coarser level is exact too (then that one is).
            exact_coarser = any(lv["max_error_m"] == 0 and lv["from_m"] is not None for lv in levels[1:])
            if levels[0]["max_error_m"] != 0 or (levels[0]["from_m"] is None and not exact_coarser):
                failures.append(f"{label} {name}: level 0 is not exact or not used: {levels[0]}")
            last_from = -1.0
            for lv in levels:
                if not 0 <= lv["rms_error_m"] <= lv["max_error_m"] + 1e-12:
                    failures.append(f"{label} {name}: rms > max: {lv}")
                if lv["from_m"] is not None:
                    if lv["from_m"] < last_from:
                        failures.append(f"{label} {name}: level {lv['level']} used nearer than a finer one")
                    last_from = lv["from_m"]



def main():
    exe, assets = sys.argv[1], sys.argv[2]
    with open(os.path.join(assets, "MANIFEST.json")) as f:
        manifest = json.load(f)
    files = [os.path.join(assets, e["path"]) for e in manifest["files"] if e.get("kind") == "gltf"]
    files += sorted(glob.glob(os.path.join(assets, "**", "*.bvh"), recursive=True))
    files = swept(files, assets)
    failures = []
    for path in files:
        r = run(exe, path, "--json")
        if r.returncode != 0:
            failures.append(f"{path}: exit {r.returncode}: {r.stderr.strip()}")
            continue
        report = json.loads(r.stdout)
        check(failures, os.path.basename(path), report)
    # Text output works too, for a character and a BVH clip (it prints what the JSON holds; each
    # run rebuilds every layer, so not every file twice).
    for path in (os.path.join(assets, "rigged-figure", "RiggedFigure.glb"), files[-1]):
        t = run(exe, path)
        if t.returncode != 0 or "level" not in t.stdout:
            failures.append(f"{path}: text output failed: {t.stderr.strip()}")
    # A smaller tolerance uses each level from farther away.
    cesium = os.path.join(assets, "cesium-man", "CesiumMan.glb")
    fine = json.loads(run(exe, cesium, "--json", "--tolerance", "0.5").stdout)
    coarse = json.loads(run(exe, cesium, "--json", "--tolerance", "4").stdout)
    for name in ("skeleton", "mesh", "motion"):
        for a, b in zip(fine["clips"][0][name], coarse["clips"][0][name]):
            if a["from_m"] is not None and b["from_m"] is not None and a["level"] > 0 and a["from_m"] < b["from_m"]:
                failures.append(f"CesiumMan {name} level {a['level']}: used nearer at 0.5 px than at 4 px")
    # Bad input.
    if run(exe, os.path.join(assets, "no-such-file.glb")).returncode != 2:
        failures.append("a missing file does not exit 2")
    for bad in (["--tolerance", "0"], ["--tolerance", "-1"], ["--fov", "180"], ["--height", "x"]):
        r = run(exe, cesium, *bad)
        if r.returncode != 1:
            failures.append(f"{bad}: exit {r.returncode}, expected 1")
    r = run(exe, os.path.join(assets, "rigged-simple", "RiggedSimple.glb"), "--clip", "nope")
    if r.returncode != 2 or "nope" not in r.stderr:
        failures.append(f"an unknown clip: exit {r.returncode}, {r.stderr.strip()}")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(files)} files, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
