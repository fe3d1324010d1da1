#!/usr/bin/env python3
"""`mlod bake`'s mesh-layer options (--step, --cost, --eligibility, --tau) and the coverage
camera (--tolerance, --width, --height: MSFT_screencoverage scales with T^2 / (W H)) (stdlib only).

Valid options reach the mesh layer: the two steps and the two cost modes give different
files at the same triangle counts; the paper's literal rule at tau 1 frees almost no
CesiumMan vertex (with the triangle step, which needs three free vertices: one level) while
the blend rule reaches every ratio; the same command twice is byte-identical.
stdout is the one summary line. Bad values (unknown mode or rule, tau <= 0, NaN, inf, text)
exit 1 with a message naming the option.

usage: test_cli_bake.py MLOD_EXE ASSET_DIR TMP_DIR
"""
import json
import os
import re
import struct
import subprocess
import sys

SUMMARY = re.compile(r"^\S+: (\d+) levels \(([^)]*)\), \d+ joints, \d+ clips\n$")


def coverage_of(path):
    with open(path, "rb") as f:
        data = f.read()
    doc = json.loads(data[20:20 + struct.unpack_from("<I", data, 12)[0]])
    top = next(n for n in doc["nodes"] if "MSFT_lod" in n.get("extensions", {}))
    return top["extras"]["MSFT_screencoverage"]


def bake(exe, src, out, *extra):
    return subprocess.run([exe, "bake", src, "-o", out, "--ratio", "0.5", "--ratio", "0.25", *extra],
                          capture_output=True, text=True, timeout=300)


def main():
    exe, assets, tmp = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(tmp, exist_ok=True)
    man = os.path.join(assets, "cesium-man/CesiumMan.glb")
    failures = []
    outputs = {}
    for label, extra in [("compactness", ["--cost", "compactness"]), ("quadric", ["--cost", "quadric"]),
                         ("quadric-again", ["--cost", "quadric"]),
                         ("literal", ["--step", "triangle", "--eligibility", "literal", "--tau", "1"]),
                         ("triangle", ["--step", "triangle"]),
                         ("blend", ["--eligibility", "blend"]), ("all", ["--eligibility", "all", "--tau", "2.5"])]:
        out = os.path.join(tmp, "bake_%s.glb" % label)
        p = bake(exe, man, out, *extra)
        m = SUMMARY.match(p.stdout)
        if p.returncode != 0 or not m:
            failures.append(f"{label}: exit {p.returncode}, stdout not one summary line: {p.stdout!r} {p.stderr}")
            continue
        with open(out, "rb") as f:
            outputs[label] = (int(m.group(1)), f.read())
    if len(outputs) == 7:
        for label in ("compactness", "quadric", "blend", "all", "triangle"):
            if outputs[label][0] != 3:
                failures.append(f"{label}: {outputs[label][0]} levels, expected 3 (full, 50%, 25%)")
        if outputs["literal"][0] != 1:
            failures.append(f"literal tau 1: {outputs['literal'][0]} levels, expected 1 (no triangle of free vertices)")
        if outputs["triangle"][1] == outputs["quadric"][1]:
            failures.append("--step triangle and the default edge step wrote identical files")
        if outputs["compactness"][1] == outputs["quadric"][1]:
            failures.append("--cost compactness and quadric wrote identical files")
        if outputs["quadric"][1] != outputs["quadric-again"][1]:
            failures.append("the same bake twice wrote different bytes")
        if outputs["all"][1] == outputs["blend"][1]:
            failures.append("--eligibility all and blend wrote identical files")

    # The coverage camera: twice the pixel tolerance is four times every coverage hint (below 1),
    # half the viewport area twice them.
    hints = {}
    for label, extra in [("default", []), ("tolerance", ["--tolerance", "2"]),
                         ("small", ["--width", "960", "--height", "1080"])]:
        out = os.path.join(tmp, "bake_cov_%s.glb" % label)
        p = bake(exe, man, out, *extra)
        if p.returncode != 0:
            failures.append(f"coverage {label}: exit {p.returncode} {p.stderr}")
            continue
        hints[label] = coverage_of(out)
    if len(hints) == 3:
        for label, factor in (("tolerance", 4.0), ("small", 2.0)):
            for d, h in zip(hints["default"][:-1], hints[label][:-1]):
                if not (abs(h - min(1.0, d * factor)) <= 1e-6 * max(1.0, h)):
                    failures.append(f"coverage {label}: {hints[label]} is not {factor} x {hints['default']}")
                    break

    bad = [("--tolerance", "0"), ("--width", "-1"), ("--height", "x"), ("--step", "vertex"), ("--step", ""), ("--cost", "fast"), ("--cost", ""), ("--eligibility", "paper"), ("--tau", "0"), ("--tau", "-1"),
           ("--tau", "nan"), ("--tau", "inf"), ("--tau", "1x")]
    for option, value in bad:
        out = os.path.join(tmp, "bake_bad.glb")
        p = bake(exe, man, out, option, value)
        if p.returncode != 1 or option not in p.stderr or p.stdout:  # a bad value is a usage error
            failures.append(f"{option} {value!r}: exit {p.returncode}, stderr {p.stderr!r}, stdout {p.stdout!r}")

    for f in failures:
        print("FAIL:", f)
    print("%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
