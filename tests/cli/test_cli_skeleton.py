#!/usr/bin/env python3
"""`mlod skeleton --json` on every bundled asset and BVH file (stdlib only).

For each file and a sweep of thresholds in the paper's mode (--hold bind --order energy): the
JSON has the documented shape, `kept` counts the kept joints, every kept joint's parent is a
kept joint (null only for a root), a dropped joint's parent is the kept joint carrying it,
hubs and end effectors are always kept, minor joints only drop as the threshold rises, t=0
keeps every joint and t=1 keeps exactly the non-minor ones. In the default mode: the levels'
max_error_m / rms_error_m rise with the level from 0. Bad values and unknown clips exit 2.

usage: test_cli_skeleton.py MLOD_EXE ASSET_DIR
"""
import json
import os
import subprocess
import sys

from sweep import swept

LABELS = {"root", "end_effector", "major", "extreme", "minor"}
# Each run builds the layer anew (measured level errors over every clip): four points of the sweep.
THRESHOLDS = ["0", "0.25", "0.6", "1"]


def run(exe, *args):
    return subprocess.run([exe, "skeleton", *args], capture_output=True, text=True, timeout=120)


def main():
    exe, asset_dir = sys.argv[1], sys.argv[2]
    files = sorted(os.path.join(d, f) for d, _, fs in os.walk(asset_dir) for f in fs
                   if f.endswith((".glb", ".gltf", ".bvh")))
    files = swept(files, asset_dir)
    passed, failures = 0, []

    def check(ok, what):
        nonlocal passed
        if ok:
            passed += 1
        else:
            failures.append(what)

    for path in files:
        name = os.path.relpath(path, asset_dir)
        previous_kept = None
        for t in THRESHOLDS:
            r = run(exe, path, "--threshold", t, "--json", "--hold", "bind", "--order", "energy")
            check(r.returncode == 0, f"{name} t={t}: exit {r.returncode}: {r.stderr.strip()}")
            if r.returncode != 0:
                break
            doc = json.loads(r.stdout)
            joints = doc["joints"]
            check(doc["total"] == len(joints), f"{name} t={t}: total {doc['total']} != {len(joints)} joints")
            kept = {j["name"] for j in joints if j["kept"]}
            check(doc["kept"] == len(kept), f"{name} t={t}: kept {doc['kept']} != {len(kept)}")
            # Measured level errors (issue 10): zero at level 0, non-decreasing, this level's among them.
            levels = doc["levels"]
            check(levels[0]["max_error_m"] == 0 and levels[0]["kept"] == len(joints), f"{name}: level 0 not exact")
            check(all(b["max_error_m"] >= a["max_error_m"] and b["kept"] <= a["kept"] for a, b in zip(levels, levels[1:])),
                  f"{name}: level errors fall or kept counts grow with the level")
            check(levels[doc["level"]]["max_error_m"] == doc["max_error_m"], f"{name} t={t}: level error mismatch")
            for j in joints:
                check(j["label"] in LABELS, f"{name}: label {j['label']!r}")
                if j["label"] != "minor":
                    check(j["kept"], f"{name} t={t}: non-minor {j['name']} dropped")
                check(j["parent"] is None or j["parent"] in kept,
                      f"{name} t={t}: parent {j['parent']} of {j['name']} is not kept")
                check((j["parent"] is None) == (j["label"] == "root"),
                      f"{name} t={t}: {j['name']} ({j['label']}) has parent {j['parent']!r}")
                if j["kept"]:
                    check(j["parent"] is not None or j["label"] == "root" or j["label"] != "minor",
                          f"{name} t={t}: kept minor {j['name']} has no parent")
            if t == "0":
                check(len(kept) == len(joints), f"{name}: t=0 keeps {len(kept)} of {len(joints)}")
            if t == "1":
                non_minor = {j["name"] for j in joints if j["label"] != "minor"}
                check(kept == non_minor, f"{name}: t=1 keeps {len(kept)}, non-minor {len(non_minor)}")
            if previous_kept is not None:
                check(kept <= previous_kept, f"{name} t={t}: kept set grew")
            previous_kept = kept

        r = run(exe, path, "--json")  # the default mode: measured errors per level
        check(r.returncode == 0, f"{name} default mode: exit {r.returncode}: {r.stderr.strip()}")
        if r.returncode == 0:
            doc = json.loads(r.stdout)
            levels = doc["levels"]
            check(doc["hold"] == "fit" and doc["order"] == "measured", f"{name}: default mode {doc['hold']}/{doc['order']}")
            check(levels[0]["max_error_m"] == 0 and levels[0]["rms_error_m"] == 0 and levels[0]["kept"] == doc["total"],
                  f"{name}: level 0 {levels[0]}")
            for a, b in zip(levels, levels[1:]):
                check(b["kept"] < a["kept"] and b["max_error_m"] >= a["max_error_m"] and b["rms_error_m"] >= a["rms_error_m"],
                      f"{name}: levels {a} -> {b}")
            roots = [j for j in doc["joints"] if j["parent"] is None]
            check(all(j["kept"] and j["label"] == "root" for j in roots), f"{name}: a null parent that is not a kept root")

    some = os.path.join(asset_dir, "rigged-figure", "RiggedFigure.glb")  # small: a clip check builds the layer
    # The curve hold (a step curve per quarter of the clip): named in the JSON, levels as measured.
    r = run(exe, some, "--hold", "curve", "--json")
    check(r.returncode == 0, f"--hold curve: exit {r.returncode}: {r.stderr.strip()}")
    if r.returncode == 0:
        doc = json.loads(r.stdout)
        check(doc["hold"] == "curve", f"--hold curve reports {doc['hold']!r}")
        check(doc["levels"][0]["rms_error_m"] == 0 and len(doc["levels"]) > 1, f"--hold curve levels {doc['levels'][:2]}")
    # A bad value is a usage error (1); a clip the file lacks is bad input (2).
    for bad, code in ((["--threshold", "1.5"], 1), (["--threshold", "-0.1"], 1), (["--threshold", "nan"], 1),
                      (["--clip", "NoSuchClip"], 2), (["--hold", "frozen"], 1), (["--order", "random"], 1)):
        r = run(exe, some, *bad)
        check(r.returncode == code and r.stderr.strip() != "",
              f"{' '.join(bad)}: exit {r.returncode} (expected {code}), stderr {r.stderr!r}")
    r = run(exe, some, "--clip", "NoSuchClip")
    check("NoSuchClip" in r.stderr, "an unknown clip is named in the message")

    for f in failures:
        print("FAIL:", f)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
