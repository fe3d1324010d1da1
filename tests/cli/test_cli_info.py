#!/usr/bin/env python3
"""`mlod info --json` against samples/assets/MANIFEST.json (stdlib only).

Every bundled glTF/GLB must report the manifest's joints, vertices, triangles and clips
(keys and duration within 1e-3, names where the file has them); every BVH its joints and
one clip with one key per frame. Bad inputs (missing path, a directory, an empty file, each
file of tests/data/bad) must exit 2 with a message on stderr naming the file.

usage: test_cli_info.py MLOD_EXE ASSET_DIR BAD_DIR TMP_DIR
"""
import json
import os
import subprocess
import sys

EXIT_INPUT = 2
BAD_SUFFIXES = (".gltf", ".glb", ".bvh")


class Report:
    def __init__(self):
        self.passed = 0
        self.failures = []

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)


def run_info(exe, path):
    return subprocess.run([exe, "info", path, "--json"], capture_output=True, text=True, timeout=120)


def check_gltf(report, exe, path, entry, got):
    name = entry["path"]
    for key in ("joints", "vertices", "triangles"):
        report.check(got.get(key) == entry[key], f"{name}: {key} is {got.get(key)}, manifest says {entry[key]}")
    clips, expected = got.get("clips", []), entry["clips"]
    report.check(len(clips) == len(expected), f"{name}: {len(clips)} clips, manifest says {len(expected)}")
    for i, (c, e) in enumerate(zip(clips, expected)):
        label = f"{name}: clip {i} ({e['name'] or 'unnamed'})"
        if e["name"] is not None:
            report.check(c.get("name") == e["name"], f"{label}: named {c.get('name')!r}")
        report.check(c.get("keys") == e["keys"], f"{label}: {c.get('keys')} keys, manifest says {e['keys']}")
        duration = c.get("duration", -1.0)
        report.check(abs(duration - e["duration_s"]) <= 1e-3,
                     f"{label}: duration {duration}, manifest says {e['duration_s']}")


def check_bvh(report, exe, path, entry, got):
    name = entry["path"]
    report.check(got.get("joints") == entry["joints"], f"{name}: joints is {got.get('joints')}, manifest says {entry['joints']}")
    clips = got.get("clips", [])
    report.check(len(clips) == 1, f"{name}: {len(clips)} clips, a BVH holds one")
    if clips:
        report.check(clips[0].get("keys") == entry["frames"],
                     f"{name}: {clips[0].get('keys')} keys, manifest says {entry['frames']} frames")
    report.check(got.get("vertices") == 0 and got.get("triangles") == 0, f"{name}: a BVH has no mesh")


def check_assets(report, exe, asset_dir):
    manifest = json.load(open(os.path.join(asset_dir, "MANIFEST.json")))
    checked = 0
    for entry in manifest["files"]:
        if entry["kind"] not in ("gltf", "bvh"):
            continue
        path = os.path.join(asset_dir, entry["path"])
        r = run_info(exe, path)
        report.check(r.returncode == 0, f"{entry['path']}: exit {r.returncode}, stderr: {r.stderr.strip()}")
        if r.returncode != 0:
            continue
        try:
            got = json.loads(r.stdout)
        except json.JSONDecodeError as e:
            report.check(False, f"{entry['path']}: --json output is not JSON ({e}): {r.stdout[:200]}")
            continue
        (check_gltf if entry["kind"] == "gltf" else check_bvh)(report, exe, path, entry, got)
        checked += 1
    report.check(checked >= 10, f"only {checked} assets were checked")
    return checked


def check_bad_input(report, exe, path, label):
    r = run_info(exe, path)
    report.check(r.returncode == EXIT_INPUT, f"{label}: exit {r.returncode}, expected {EXIT_INPUT}")
    report.check(path in r.stderr, f"{label}: stderr does not name {path}: {r.stderr.strip()!r}")
    report.check(r.stdout.strip() == "", f"{label}: printed output for a failed load: {r.stdout[:200]!r}")


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    exe, asset_dir, bad_dir, tmp_dir = sys.argv[1:]
    os.makedirs(tmp_dir, exist_ok=True)
    report = Report()
    checked = check_assets(report, exe, asset_dir)

    empty = os.path.join(tmp_dir, "empty.glb")
    open(empty, "wb").close()
    check_bad_input(report, exe, os.path.join(tmp_dir, "does-not-exist.glb"), "missing path")
    check_bad_input(report, exe, asset_dir, "a directory")
    check_bad_input(report, exe, empty, "an empty file")
    bad_files = sorted(f for f in os.listdir(bad_dir) if f.endswith(BAD_SUFFIXES)) if os.path.isdir(bad_dir) else []
    for f in bad_files:
        check_bad_input(report, exe, os.path.join(bad_dir, f), f"tests/data/bad/{f}")

    for failure in report.failures:
        print("FAIL", failure)
    print(f"{checked} assets and {3 + len(bad_files)} bad inputs: "
          f"{report.passed} passed, {len(report.failures)} failed")
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
