#!/usr/bin/env python3
"""Mesh fidelity table: mlod's mesh LoD (both cost modes) against gltfpack at matched
triangle counts, measured with `mlod eval` (the pose-space error, ALGORITHMS.md 6).

usage: python3 benchmarks/fidelity_table.py [--mlod PATH] [--gltfpack PATH] [--section all|cost|eligibility]

For every bundled glTF asset with a clip, `mlod bake` writes one file per cost mode with
levels at 75%, 50% and 25% of the triangles; each level's achieved triangle count is
read from `mlod eval --json`, then gltfpack's -si ratio is searched (a few runs) until its
result is within 2% of that count (otherwise its own count is reported beside ours).
Eval uses each asset's first clip. Prints Markdown tables; the best rms_rel and max_rel
of each row group are bold (only rows within 2% of the group's triangle count compete).
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ASSETS = [  # (name, path under samples/assets): every bundled glTF asset with a clip
    ("CesiumMan", "cesium-man/CesiumMan.glb"),
    ("RiggedFigure", "rigged-figure/RiggedFigure.glb"),
    ("RiggedSimple", "rigged-simple/RiggedSimple.glb"),
    ("Fox", "fox/Fox.glb"),
    ("SimpleSkin", "simple-skin/SimpleSkin.gltf"),
    ("RobotExpressive", "robot-expressive/RobotExpressive.glb"),
    ("Wizard", "quaternius-wizard/Wizard.glb"),
]
ELIGIBILITY_ASSETS = ["CesiumMan", "Fox", "Wizard", "RiggedFigure"]
RATIOS = [0.75, 0.50, 0.25]
ELIGIBILITY_RATIOS = [0.50, 0.25]
# The literal rule at tau 1 frees almost nothing on real assets; larger tau shows it at equal counts.
# "all" (no skeleton lock) is the baseline both rules must beat to be worth their locks.
ELIGIBILITY_VARIANTS = [("literal", 1.0), ("literal", 2.0), ("literal", 4.0), ("blend", 1.0), ("blend", 0.5),
                        ("all", 1.0)]
# Does locking pay off when the cost itself is blind to deformation (the paper's mode)?
COMPACTNESS_ELIGIBILITY_VARIANTS = [("literal", 4.0), ("blend", 1.0), ("all", 1.0)]
MATCH_TOLERANCE = 0.02
GLTFPACK_TRIES = 6


def run(cmd):
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    if proc.returncode != 0:
        raise RuntimeError("%s failed (%d): %s" % (" ".join(cmd), proc.returncode, proc.stderr.strip()))
    return proc.stdout


def bake(tools, asset_path, out_path, ratios, extra):
    """Bakes and returns the triangle count of every level in the file (level 0 = full)."""
    cmd = [tools.mlod, "bake", asset_path, "-o", out_path] + extra
    for r in ratios:
        cmd += ["--ratio", "%g" % r]
    summary = run(cmd)
    return [int(n) for n in re.findall(r"(\d+) triangles", summary)]


def level_for_ratio(counts, ratio):
    """The mesh index bake used for `ratio` (same rule as cmd_bake: first level at or below the target)."""
    target = round(ratio * counts[0])
    for i, n in enumerate(counts):
        if n <= target:
            return i
    return len(counts) - 1


def evaluate(tools, original, candidate, mesh=None):
    cmd = [tools.mlod, "eval", original, candidate, "--json"]
    if mesh is not None:
        cmd += ["--mesh", str(mesh)]
    return json.loads(run(cmd))


def triangle_count(tools, path):
    return json.loads(run([tools.mlod, "info", path, "--json"]))["triangles"]


def gltfpack_matching(tools, asset_path, out_path, source, wanted):
    """Runs gltfpack -si, adjusting the ratio until the result is within 2% of `wanted`.
    Returns (ratio, achieved) of the closest run; that run's file is left at out_path."""
    ratio = min(1.0, wanted / source)
    best = None
    tried = set()
    for _ in range(GLTFPACK_TRIES):
        key = round(ratio, 6)
        if key in tried:
            break
        tried.add(key)
        trial = out_path + ".try.glb"
        run([tools.gltfpack, "-i", asset_path, "-o", trial, "-si", "%.6f" % ratio, "-noq"])
        achieved = triangle_count(tools, trial)
        if best is None or abs(achieved - wanted) < abs(best[1] - wanted):
            best = (ratio, achieved)
            os.replace(trial, out_path)
        if abs(achieved - wanted) <= MATCH_TOLERANCE * wanted:
            break
        ratio = min(1.0, max(1e-4, ratio * wanted / max(achieved, 1)))
    return best


def fmt(x):
    return "%.3e" % x


def print_table(title, columns, groups):
    """groups: list of lists of row dicts with keys cells (list), triangles, reference, rms_rel, max_rel."""
    print("\n### %s\n" % title)
    print("| " + " | ".join(columns + ["triangles", "rms_rel", "max_rel"]) + " |")
    print("|" + "---|" * (len(columns) + 3))
    for rows in groups:
        competing = [r for r in rows if r.get("rms_rel") is not None and
                     abs(r["triangles"] - r["reference"]) <= MATCH_TOLERANCE * r["reference"]]
        best_rms = min((r["rms_rel"] for r in competing), default=None)
        best_max = min((r["max_rel"] for r in competing), default=None)
        for r in rows:
            tri = str(r["triangles"])
            if abs(r["triangles"] - r["reference"]) > MATCH_TOLERANCE * r["reference"]:
                tri += " (≠ %d)" % r["reference"]
            if r.get("rms_rel") is None:
                rms = mx = r.get("note", "n/a")
            else:
                rms = fmt(r["rms_rel"])
                mx = fmt(r["max_rel"])
                if len(competing) > 1 and r in competing and r["rms_rel"] == best_rms:
                    rms = "**%s**" % rms
                if len(competing) > 1 and r in competing and r["max_rel"] == best_max:
                    mx = "**%s**" % mx
            print("| " + " | ".join(r["cells"] + [tri, rms, mx]) + " |")
    sys.stdout.flush()


def rest_span_note(tools, asset):
    """eval's note when diag (the bind shape) is not the size of the skinned character."""
    text = run([tools.mlod, "eval", asset, asset])
    match = re.search(r"skinned at rest the original spans ([0-9.e+-]+)", text)
    diag = re.search(r"diag:\s+([0-9.e+-]+)", text)
    if not match or not diag:
        return None
    factor = float(match.group(1)) / float(diag.group(1))
    return "skinned at rest it spans %.3g x diag (inverse binds scale it): divide its rel figures by %.3g " \
           "for errors relative to the character's visible size" % (factor, factor)


def cost_section(tools, work):
    groups = []
    notes = []
    for name, rel in ASSETS:
        asset = os.path.join(ROOT, "samples", "assets", rel)
        per_mode = {}
        for mode in ("compactness", "quadric"):
            out = os.path.join(work, "%s_%s.glb" % (name, mode))
            counts = bake(tools, asset, out, RATIOS, ["--cost", mode])
            per_mode[mode] = (out, counts)
        source = per_mode["quadric"][1][0]
        compared_at = set()  # gltfpack counts already given an extra group (its floor repeats)
        for ratio in RATIOS:
            rows = []
            reference = None
            for mode in ("compactness", "quadric"):
                out, counts = per_mode[mode]
                level = level_for_ratio(counts, ratio)
                cells = [name, "%d%%" % round(ratio * 100), mode]
                if level == 0:
                    rows.append({"cells": cells, "triangles": source, "note": "not reduced"})
                    continue
                e = evaluate(tools, asset, out, level)
                rows.append({"cells": cells, "triangles": e["candidate_triangles"],
                             "rms_rel": e["rms_rel"], "max_rel": e["max_rel"]})
            # gltfpack matches our default mode's count (the quadric level), else compactness's.
            matched = [r for r in reversed(rows) if r.get("rms_rel") is not None]
            reference = matched[0]["triangles"] if matched else round(ratio * source)
            for r in rows:
                r["reference"] = reference
            gp_out = os.path.join(work, "%s_gltfpack_%d.glb" % (name, round(ratio * 100)))
            gp_ratio, gp_count = gltfpack_matching(tools, asset, gp_out, source, reference)
            e = evaluate(tools, asset, gp_out)
            rows.append({"cells": [name, "%d%%" % round(ratio * 100), "gltfpack -si %.4f" % gp_ratio],
                         "triangles": e["candidate_triangles"], "reference": reference,
                         "rms_rel": e["rms_rel"], "max_rel": e["max_rel"]})
            groups.append(rows)
            # gltfpack stopped above our count but did reduce: compare at ITS count too.
            if gp_count > (1 + MATCH_TOLERANCE) * reference and gp_count < (1 - MATCH_TOLERANCE) * source \
                    and gp_count not in compared_at:
                compared_at.add(gp_count)
                out = os.path.join(work, "%s_quadric_at_gltfpack_%d.glb" % (name, round(ratio * 100)))
                counts = bake(tools, asset, out, [gp_count / source], ["--cost", "quadric"])
                q = evaluate(tools, asset, out, len(counts) - 1)
                cells = [name, "%d%%" % round(ratio * 100)]
                groups.append([
                    {"cells": cells + ["quadric at gltfpack's count"], "triangles": q["candidate_triangles"],
                     "reference": gp_count, "rms_rel": q["rms_rel"], "max_rel": q["max_rel"]},
                    dict(rows[-1], reference=gp_count)])
        note = rest_span_note(tools, asset)
        if note:
            notes.append("%s: %s" % (name, note))
    print_table("mlod (compactness, quadric) vs gltfpack at the same triangle count",
                ["asset", "target", "mode"], groups)
    for note in notes:
        print("\n- %s" % note)


def eligibility_section(tools, work, cost, variants):
    groups = []
    paths = dict(ASSETS)
    for name in ELIGIBILITY_ASSETS:
        asset = os.path.join(ROOT, "samples", "assets", paths[name])
        per_rule = {}
        for rule, tau in variants:
            out = os.path.join(work, "%s_elig_%s_%s_%g.glb" % (name, cost or "default", rule, tau))
            extra = ["--eligibility", rule, "--tau", "%g" % tau] + (["--cost", cost] if cost else [])
            per_rule[(rule, tau)] = (out, bake(tools, asset, out, ELIGIBILITY_RATIOS, extra))
        source = per_rule[("blend", 1.0)][1][0]
        for ratio in ELIGIBILITY_RATIOS:
            rows = []
            target = round(ratio * source)
            for rule, tau in variants:
                out, counts = per_rule[(rule, tau)]
                level = level_for_ratio(counts, ratio)
                cells = [name, "%d%%" % round(ratio * 100), "%s, tau %g" % (rule, tau)]
                if level == 0:
                    rows.append({"cells": cells, "triangles": source, "reference": target, "note": "not reduced"})
                    continue
                e = evaluate(tools, asset, out, level)
                rows.append({"cells": cells, "triangles": e["candidate_triangles"], "reference": target,
                             "rms_rel": e["rms_rel"], "max_rel": e["max_rel"]})
            groups.append(rows)
    print_table("Eligibility rule (%s), triangles against the target count" %
                ("--cost " + cost if cost else "default cost"),
                ["asset", "target", "eligibility"], groups)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mlod", default=os.path.join(ROOT, "build", "release", "sdk", "cli", "mlod"))
    parser.add_argument("--gltfpack", default="gltfpack")
    parser.add_argument("--section", choices=["all", "cost", "eligibility"], default="all")
    tools = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="mlod_fidelity_") as work:
        try:
            if tools.section in ("all", "cost"):
                cost_section(tools, work)
            if tools.section in ("all", "eligibility"):
                eligibility_section(tools, work, None, ELIGIBILITY_VARIANTS)
                eligibility_section(tools, work, "compactness", COMPACTNESS_ELIGIBILITY_VARIANTS)
        except (RuntimeError, OSError) as error:
            print("fidelity_table: %s" % error, file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
