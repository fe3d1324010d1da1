#!/usr/bin/env python3
"""Mesh fidelity table: mlod's mesh LoD (both cost modes) against gltfpack at matched
triangle counts, measured with `mlod eval` (the pose-space error, ALGORITHMS.md 6).

usage: python3 benchmarks/fidelity_table.py [--mlod PATH] [--gltfpack PATH] [--section all|cost|eligibility]
       [--frames N] [--samples N] [--per-clip]

For every bundled glTF asset with a clip, `mlod bake` writes one file per cost mode with
levels at 75%, 50% and 25% of the triangles; each level's achieved triangle count is
read from `mlod eval --json`, then gltfpack's -si ratio is searched (a few runs) until its
result is within 2% of that count (otherwise its own count is reported beside ours).
Eval uses each asset's first clip. Prints Markdown tables; the best rms_rel and max_rel
of each row group are bold (only rows within 2% of the group's triangle count compete).

The eligibility section (ALGORITHMS.md 2.2) bakes every asset once per (rule, tau) variant
at 50% and 25%, evaluates each level on EVERY clip of the asset, and prints per asset the
mean and worst over its clips, then a crowd-wide summary against the default (blend, tau 1):
wins per (asset, clip, ratio) case and geometric-mean error ratios. --frames / --samples
are passed to its evals (fewer poses for a quicker run); --per-clip adds every clip's rms_rel.
"""
import argparse
import json
import math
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
RATIOS = [0.75, 0.50, 0.25]
# The mesh modes the cost section compares: (label, bake options). The first is the default
# (the edge step), which gltfpack is matched against; the paper's triangle step under both orders.
MODES = [("edge", ["--step", "edge"]), ("triangle/quadric", ["--step", "triangle", "--cost", "quadric"]),
         ("triangle/compactness", ["--step", "triangle", "--cost", "compactness"])]
DEFAULT_MODE = MODES[0]
ELIGIBILITY_RATIOS = [0.50, 0.25]
# The literal rule at tau 1 frees almost nothing on real assets; larger tau shows it at equal counts.
# Blend-zone tau below 1 locks only the weakest-bound part of each blend zone.
# "all" (no skeleton lock) is the baseline both rules must beat to be worth their locks.
ELIGIBILITY_VARIANTS = [("literal", 1.0), ("literal", 2.0), ("literal", 4.0), ("blend", 1.0), ("blend", 0.75),
                        ("blend", 0.5), ("all", 1.0)]
# Does locking pay off when the cost itself is blind to deformation (the paper's mode)?
COMPACTNESS_ELIGIBILITY_VARIANTS = [("literal", 4.0), ("blend", 1.0), ("blend", 0.5), ("all", 1.0)]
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
    target = int(math.floor(ratio * counts[0] + 0.5))  # as levelForTriangleRatio rounds (Python's round() is half-even)
    for i, n in enumerate(counts):
        if n <= target:
            return i
    return len(counts) - 1


def evaluate(tools, original, candidate, mesh=None, clip=None, frames=None, samples=None):
    cmd = [tools.mlod, "eval", original, candidate, "--json"]
    if mesh is not None:
        cmd += ["--mesh", str(mesh)]
    if clip is not None:
        cmd += ["--clip", clip]
    if frames is not None:
        cmd += ["--frames", str(frames)]
    if samples is not None:
        cmd += ["--samples", str(samples)]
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
        for mode, options in MODES:
            out = os.path.join(work, "%s_%s.glb" % (name, mode.replace("/", "_")))
            counts = bake(tools, asset, out, RATIOS, options)
            per_mode[mode] = (out, counts)
        source = per_mode[DEFAULT_MODE[0]][1][0]
        compared_at = set()  # gltfpack counts already given an extra group (its floor repeats)
        for ratio in RATIOS:
            rows = []
            reference = None
            for mode, _ in reversed(MODES):
                out, counts = per_mode[mode]
                level = level_for_ratio(counts, ratio)
                cells = [name, "%d%%" % round(ratio * 100), mode]
                if level == 0:
                    rows.append({"cells": cells, "triangles": source, "note": "not reduced"})
                    continue
                e = evaluate(tools, asset, out, level)
                rows.append({"cells": cells, "triangles": e["candidate_triangles"],
                             "rms_rel": e["rms_rel"], "max_rel": e["max_rel"]})
            # gltfpack matches our default mode's count (the edge level, listed last), else another mode's.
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
            # gltfpack stopped above our count (its floor; it may have removed a few triangles
            # only): compare at ITS count too.
            if gp_count > (1 + MATCH_TOLERANCE) * reference and gp_count < source and gp_count not in compared_at:
                compared_at.add(gp_count)
                out = os.path.join(work, "%s_default_at_gltfpack_%d.glb" % (name, round(ratio * 100)))
                counts = bake(tools, asset, out, [gp_count / source], DEFAULT_MODE[1])
                q = evaluate(tools, asset, out, len(counts) - 1)
                cells = [name, "%d%%" % round(ratio * 100)]
                groups.append([
                    {"cells": cells + ["%s at gltfpack's count" % DEFAULT_MODE[0]], "triangles": q["candidate_triangles"],
                     "reference": gp_count, "rms_rel": q["rms_rel"], "max_rel": q["max_rel"]},
                    dict(rows[-1], reference=gp_count)])
        note = rest_span_note(tools, asset)
        if note:
            notes.append("%s: %s" % (name, note))
    print_table("mlod (%s) vs gltfpack at the same triangle count" % ", ".join(m for m, _ in MODES),
                ["asset", "target", "mode"], groups)
    for note in notes:
        print("\n- %s" % note)


def asset_clips(tools, asset):
    """The asset's clip names in file order ("" for an unnamed clip)."""
    return [c["name"] for c in json.loads(run([tools.mlod, "info", asset, "--json"]))["clips"]]


def clip_option(clips, index):
    """eval's --clip for clip `index`; an unnamed clip is reachable only as the default (first) clip."""
    if clips[index]:
        return clips[index]
    if index == 0:
        return None
    raise RuntimeError("clip %d is unnamed and not the first: eval cannot select it" % index)


def clip_label(name):
    return name if name else "(unnamed)"


def geomean(values):
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else None


def variant_label(variant):
    return "%s, tau %g" % variant


def eligibility_cases(tools, work, cost, variants, assets, eval_options):
    """Bakes each asset once per variant, then evaluates each variant's level for each ratio on
    every clip. Returns one dict per (asset, ratio): triangles and per-clip errors per variant,
    and which variants compete (those at the reference count: the target, or when no variant
    reaches it, the lowest count any variant reached)."""
    cases = []
    for name, rel in assets:
        asset = os.path.join(ROOT, "samples", "assets", rel)
        clips = asset_clips(tools, asset)
        if not clips:
            continue
        baked = {}
        for rule, tau in variants:
            out = os.path.join(work, "%s_elig_%s_%s_%g.glb" % (name, cost or "default", rule, tau))
            extra = ["--eligibility", rule, "--tau", "%g" % tau] + (["--cost", cost] if cost else [])
            baked[(rule, tau)] = (out, bake(tools, asset, out, ELIGIBILITY_RATIOS, extra))
        source = baked[variants[0]][1][0]
        for ratio in ELIGIBILITY_RATIOS:
            target = round(ratio * source)
            case = {"asset": name, "ratio": ratio, "target": target, "clips": clips, "triangles": {},
                    "errors": {}}
            for variant in variants:
                out, counts = baked[variant]
                level = level_for_ratio(counts, ratio)
                case["triangles"][variant] = counts[level]
                if level == 0:
                    case["errors"][variant] = None  # not reduced: nothing to measure
                    continue
                errors = []
                for i in range(len(clips)):
                    e = evaluate(tools, asset, out, level, clip_option(clips, i), **eval_options)
                    errors.append((e["rms_rel"], e["max_rel"]))
                case["errors"][variant] = errors
            reduced = [v for v in variants if case["errors"][v] is not None]
            near = lambda n, ref: abs(n - ref) <= MATCH_TOLERANCE * ref
            if any(near(case["triangles"][v], target) for v in reduced):
                reference = target
            else:
                reference = min((case["triangles"][v] for v in reduced), default=None)
            case["reference"] = reference
            case["competing"] = [v for v in reduced if near(case["triangles"][v], reference)]
            cases.append(case)
            sys.stderr.write("fidelity_table: eligibility %s %d%% done\n" % (name, round(ratio * 100)))
    return cases


def print_eligibility_assets(cases, variants, title):
    print("\n### %s\n" % title)
    print("| asset (clips) | target | eligibility | triangles | rms_rel mean | rms_rel worst | max_rel mean "
          "| max_rel worst | best rms_rel on |")
    print("|---|---|---|---|---|---|---|---|---|")
    notes = []
    for case in cases:
        competing = case["competing"]
        stats = {}
        for v in variants:
            errors = case["errors"][v]
            if errors is not None:
                rms = [e[0] for e in errors]
                mx = [e[1] for e in errors]
                stats[v] = (sum(rms) / len(rms), max(rms), sum(mx) / len(mx), max(mx))
        best = [min((stats[v][k] for v in competing), default=None) for k in range(4)]
        clips = len(case["clips"])
        wins = {v: 0 for v in variants}
        for i in range(clips):
            low = min((case["errors"][v][i][0] for v in competing), default=None)
            for v in competing:
                if case["errors"][v][i][0] == low:
                    wins[v] += 1
        if case["reference"] is None:  # nothing to compare: one row instead of one per variant
            print("| %s (%d) | %d%% | every variant | %d (≠ %d) | not reduced | not reduced | not reduced "
                  "| not reduced | - |" % (case["asset"], clips, round(case["ratio"] * 100),
                                           case["triangles"][variants[0]], case["target"]))
            notes.append("%s %d%%: no variant reduces the mesh" % (case["asset"], round(case["ratio"] * 100)))
            continue
        for v in variants:
            tri = str(case["triangles"][v])
            if abs(case["triangles"][v] - case["target"]) > MATCH_TOLERANCE * case["target"]:
                tri += " (≠ %d)" % case["target"]
            cells = ["%s (%d)" % (case["asset"], clips), "%d%%" % round(case["ratio"] * 100), variant_label(v), tri]
            if v not in stats:
                cells += ["not reduced"] * 4 + ["-"]
            else:
                for k in range(4):
                    text = fmt(stats[v][k])
                    if len(competing) > 1 and v in competing and stats[v][k] == best[k]:
                        text = "**%s**" % text
                    cells.append(text)
                cells.append("%d/%d" % (wins[v], clips) if v in competing else "(other count)")
            print("| " + " | ".join(cells) + " |")
        if case["reference"] != case["target"]:
            notes.append("%s %d%%: no variant reaches %d triangles; compared at the lowest count reached, %d" %
                         (case["asset"], round(case["ratio"] * 100), case["target"], case["reference"]))
    print("\nMean and worst over the asset's clips. Bold: lowest of the group among the variants at the "
          "reference count (the target, else the lowest count reached). \"best rms_rel on\": clips where the "
          "variant has the lowest rms_rel of those (ties count for each).")
    if notes:
        print()
    for note in notes:
        print("- %s" % note)
    sys.stdout.flush()


def print_eligibility_summary(cases, variants, baseline, title):
    """Crowd-wide: every (asset, clip, ratio) where some variant reduced the mesh is one case."""
    groups = [("50%", [c for c in cases if c["ratio"] == 0.50]), ("25%", [c for c in cases if c["ratio"] == 0.25]),
              ("all", cases)]
    counted = [c for c in cases if c["competing"]]
    total = sum(len(c["clips"]) for c in counted)
    print("\n### %s\n" % title)
    print("%d cases: (asset, clip, ratio) with %s at 50%% and 25%% of the triangles, where some variant reduces "
          "the mesh; a variant competes in a case when it is at the reference count." %
          (total, ", ".join("%s %d clip(s)" % (c["asset"], len(c["clips"])) for c in counted
                            if c["ratio"] == ELIGIBILITY_RATIOS[0])))
    print("\n| eligibility | at reference count | lowest rms_rel (ties) | sole lowest | "
          "rms_rel ratio to %s: geomean 50%% · 25%% · all (n) | max_rel ratio, geomean all | rms_rel ratio, range | "
          "rms_rel ratio, geomean per asset |" % variant_label(baseline))
    print("|---|---|---|---|---|---|---|---|")
    for v in variants:
        at_ref = sum(len(c["clips"]) for c in counted if v in c["competing"])
        ties = sole = 0
        for c in counted:
            for i in range(len(c["clips"])):
                rms = {u: c["errors"][u][i][0] for u in c["competing"]}
                low = min(rms.values())
                best = [u for u in rms if rms[u] == low]
                if v in best:
                    ties += 1
                    sole += len(best) == 1
        ratio_texts = []
        rms_all = max_all = None
        for label, group in groups:
            rms_ratios, max_ratios = [], []
            for c in group:
                if v not in c["competing"] or baseline not in c["competing"]:
                    continue
                for (r, m), (rb, mb) in zip(c["errors"][v], c["errors"][baseline]):
                    if r > 0 and rb > 0:
                        rms_ratios.append(r / rb)
                    if m > 0 and mb > 0:
                        max_ratios.append(m / mb)
            g = geomean(rms_ratios)
            ratio_texts.append("n/a" if g is None else "%.3f" % g)
            if label == "all":
                rms_all, max_all = rms_ratios, max_ratios
        per_asset = []
        for name in sorted(set(c["asset"] for c in counted)):
            ratios = []
            for c in counted:
                if c["asset"] == name and v in c["competing"] and baseline in c["competing"]:
                    ratios += [r / rb for (r, _), (rb, _) in zip(c["errors"][v], c["errors"][baseline])
                               if r > 0 and rb > 0]
            if ratios:
                per_asset.append(geomean(ratios))
        g_max = geomean(max_all)
        span = "%.3f - %.3f" % (min(rms_all), max(rms_all)) if rms_all else "n/a"
        g_asset = geomean(per_asset)
        print("| %s | %d/%d | %d | %d | %s (%d) | %s | %s | %s (%d assets) |" %
              (variant_label(v), at_ref, total, ties, sole, " · ".join(ratio_texts), len(rms_all),
               "n/a" if g_max is None else "%.3f" % g_max, span, "n/a" if g_asset is None else "%.3f" % g_asset,
               len(per_asset)))
    print("\nRatios below 1 are lower error than %s. Geomeans and ranges are over the cases where both the "
          "variant and %s are at the reference count; the per-asset column weighs each asset once "
          "(Robot and Wizard have most of the clips)." % ((variant_label(baseline),) * 2))
    sys.stdout.flush()


def print_eligibility_clips(cases, variants, title):
    print("\n### %s\n" % title)
    print("| asset | clip | target | " + " | ".join(variant_label(v) for v in variants) + " |")
    print("|---|---|---|" + "---|" * len(variants))
    for c in cases:
        for i, clip in enumerate(c["clips"]):
            low = min((c["errors"][v][i][0] for v in c["competing"]), default=None)
            cells = [c["asset"], clip_label(clip), "%d%%" % round(c["ratio"] * 100)]
            for v in variants:
                if c["errors"][v] is None:
                    cells.append("not reduced")
                    continue
                text = fmt(c["errors"][v][i][0])
                if v not in c["competing"]:
                    text += " (%d)" % c["triangles"][v]
                elif len(c["competing"]) > 1 and c["errors"][v][i][0] == low:
                    text = "**%s**" % text
                cells.append(text)
            print("| " + " | ".join(cells) + " |")
    print("\nrms_rel per clip; \"(N)\": the variant is at N triangles, not the reference count (not bold-eligible).")
    sys.stdout.flush()


def eligibility_section(tools, work, cost, variants, eval_options, per_clip):
    """Every bundled asset with a clip, every clip; baseline is the default (blend, tau 1)."""
    cases = eligibility_cases(tools, work, cost, variants, ASSETS, eval_options)
    which = "--cost " + cost if cost else "default cost"
    print_eligibility_assets(cases, variants, "Eligibility rule (%s), per asset over all its clips" % which)
    print_eligibility_summary(cases, variants, ("blend", 1.0), "Eligibility rule (%s), crowd-wide summary" % which)
    if per_clip:
        print_eligibility_clips(cases, variants, "Eligibility rule (%s), rms_rel per clip" % which)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mlod", default=os.path.join(ROOT, "build", "release", "sdk", "cli", "mlod"))
    parser.add_argument("--gltfpack", default="gltfpack")
    parser.add_argument("--section", choices=["all", "cost", "eligibility"], default="all")
    parser.add_argument("--frames", type=int, help="eligibility: eval --frames (poses per clip; eval's default 24)")
    parser.add_argument("--samples", type=int, help="eligibility: eval --samples (per surface per frame; default 4096)")
    parser.add_argument("--per-clip", action="store_true", help="eligibility: also print rms_rel of every clip")
    tools = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="mlod_fidelity_") as work:
        try:
            if tools.section in ("all", "cost"):
                cost_section(tools, work)
            if tools.section in ("all", "eligibility"):
                eval_options = {"frames": tools.frames, "samples": tools.samples}
                eligibility_section(tools, work, None, ELIGIBILITY_VARIANTS, eval_options, tools.per_clip)
                eligibility_section(tools, work, "compactness", COMPACTNESS_ELIGIBILITY_VARIANTS, eval_options,
                                    tools.per_clip)
        except (RuntimeError, OSError) as error:
            print("fidelity_table: %s" % error, file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
