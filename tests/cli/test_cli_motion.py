#!/usr/bin/env python3
"""`mlod motion` on bundled clips and on bad input (stdlib only).

Each report must hold the standard levels (first = every key at zero error, last = two keys),
key counts falling, mean <= p99 <= max, max never falling down to 10% of the keys; several
clips without --clip give an array. Bad input: unknown clip (exit 2, names it), a file
without clips (exit 2), a missing file (exit 2), a bad --cost (exit 1).

usage: test_cli_motion.py MLOD_EXE ASSET_DIR
"""
import json
import os
import subprocess
import sys


def run(exe, *args):
    return subprocess.run([exe, "motion", *args], capture_output=True, text=True, timeout=300)


def check_report(failures, label, r, source_keys=None):
    levels = r.get("levels", [])
    if not levels:
        failures.append(f"{label}: no levels")
        return
    if source_keys is not None and r.get("source_keys") != source_keys:
        failures.append(f"{label}: source_keys {r.get('source_keys')}, expected {source_keys}")
    first, last = levels[0], levels[-1]
    if first["keys"] != r["source_keys"] or first["max_error"] != 0:
        failures.append(f"{label}: level 0 is not every key at zero error: {first}")
    if r["source_keys"] > 2 and last["keys"] != 2:
        failures.append(f"{label}: coarsest level has {last['keys']} keys, expected 2")
    for a, b in zip(levels, levels[1:]):
        if b["keys"] >= a["keys"]:
            failures.append(f"{label}: key counts do not fall: {a['keys']} then {b['keys']}")
        if b["keys"] > 2 and b["max_error"] < a["max_error"]:
            failures.append(f"{label}: max error falls from {a['max_error']} to {b['max_error']}")
    for lv in levels:
        if not (lv["mean_error"] <= lv["p99_error"] + 1e-12 <= lv["max_error"] + 2e-12):
            failures.append(f"{label}: mean <= p99 <= max broken: {lv}")
        # The skinned error (issue 10): metres, zero at level 0, rms <= max.
        if not (0 <= lv["rms_error_m"] <= lv["max_error_m"] + 1e-12):
            failures.append(f"{label}: rms_error_m <= max_error_m broken: {lv}")
    if first["max_error_m"] != 0 or (r["source_keys"] > 2 and last["max_error_m"] <= 0):
        failures.append(f"{label}: skinned error not zero at full detail or not measured at two keys: {first}, {last}")


def main():
    exe, assets = sys.argv[1], sys.argv[2]
    failures = []
    fox = os.path.join(assets, "fox/Fox.glb")

    p = run(exe, fox, "--clip", "Walk", "--json")
    if p.returncode != 0:
        failures.append(f"Fox Walk: exit {p.returncode}: {p.stderr}")
    else:
        r = json.loads(p.stdout)
        if r.get("clip") != "Walk" or abs(r.get("duration", 0) - 0.7083) > 1e-3:
            failures.append(f"Fox Walk: clip/duration {r.get('clip')} {r.get('duration')}")
        check_report(failures, "Fox Walk", r, 18)

    p = run(exe, fox, "--json")
    reports = json.loads(p.stdout) if p.returncode == 0 else None
    if not isinstance(reports, list) or [r["clip"] for r in reports] != ["Survey", "Walk", "Run"]:
        failures.append(f"Fox (all clips): expected an array of Survey, Walk, Run; exit {p.returncode}")
    else:
        for r in reports:
            check_report(failures, f"Fox {r['clip']}", r)

    p = run(exe, os.path.join(assets, "mocap-cmu-bvh/131_01.bvh"), "--json")
    if p.returncode != 0:
        failures.append(f"131_01.bvh: exit {p.returncode}: {p.stderr}")
    else:
        r = json.loads(p.stdout)
        if abs(r.get("unit_m", 0) - 0.056444) > 1e-6:
            failures.append(f"131_01.bvh: unit_m {r.get('unit_m')}")
        check_report(failures, "131_01.bvh", r, 994)

    p = run(exe, fox, "--clip", "Nope")
    if p.returncode != 2 or "Nope" not in p.stderr:
        failures.append(f"unknown clip: exit {p.returncode}, stderr {p.stderr!r}")
    p = run(exe, os.path.join(assets, "male-base-mesh/male_base_mesh.glb"))
    if p.returncode != 2 or "no animation clips" not in p.stderr:
        failures.append(f"no clips: exit {p.returncode}, stderr {p.stderr!r}")
    p = run(exe, os.path.join(assets, "does-not-exist.glb"))
    if p.returncode != 2 or "does-not-exist.glb" not in p.stderr:
        failures.append(f"missing file: exit {p.returncode}, stderr {p.stderr!r}")
    p = run(exe, fox, "--cost", "fastest")
    if p.returncode != 1 or "--cost" not in p.stderr:
        failures.append(f"bad --cost: exit {p.returncode}, stderr {p.stderr!r}")

    for f in failures:
        print("FAIL:", f)
    print(f"{'FAILED' if failures else 'ok'}: mlod motion ({len(failures)} failures)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
