#!/usr/bin/env python3
"""The command lines of `mlod` and `mlod_host_c` (issue 14; stdlib only).

Exit codes as docs/getting_started.md says: 0 ok (also for --help, usage on stdout), 1 any
command-line problem (an unknown or repeated option, a missing or malformed value, a value
out of range), 2 an input that cannot be used. Also: files are read by content (a GLB named
.vrm), --unit sets the BVH unit, and mlod_host_c --compare prints each build warning once.

usage: test_cli_options.py mlod MLOD_EXE ASSET_DIR TMP_DIR
       test_cli_options.py host HOST_EXE ASSET_DIR
"""
import json
import os
import shutil
import subprocess
import sys

from sweep import is_swept

OK, USAGE, INPUT = 0, 1, 2
failures = []


def run(*args):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=300)


def expect(label, p, code, stderr_has=None, stdout_has=None):
    if p.returncode != code:
        failures.append(f"{label}: exit {p.returncode}, expected {code}; stderr {p.stderr.strip()[:300]!r}")
    if stderr_has and stderr_has not in p.stderr:
        failures.append(f"{label}: stderr lacks {stderr_has!r}: {p.stderr.strip()[:300]!r}")
    if stdout_has and stdout_has not in p.stdout:
        failures.append(f"{label}: stdout lacks {stdout_has!r}: {p.stdout.strip()[:300]!r}")


def check_mlod(exe, assets, tmp):
    fox = os.path.join(assets, "fox", "Fox.glb")
    bvh = os.path.join(assets, "mocap-cmu-bvh", "131_01.bvh")
    p = run(exe, "--help")
    expect("mlod --help", p, OK, stdout_has="usage: mlod")
    expect("mlod (no command)", run(exe), USAGE, stderr_has="usage: mlod")
    expect("mlod nope", run(exe, "nope"), USAGE, stderr_has="unknown command")
    # Every command `mlod --help` lists (new ones included) follows the same rules.
    commands = [line.split()[1] for line in p.stdout.splitlines() if line.startswith("  mlod ")]
    if not {"info", "skeleton", "eval", "bake", "motion"} <= set(commands):
        failures.append(f"mlod --help lists {commands}")
    for command in commands:
        expect(f"{command} --help", run(exe, command, "--help"), OK, stdout_has=f"usage: mlod {command}")
        expect(f"{command} -h", run(exe, command, fox, "-h"), OK, stdout_has=f"usage: mlod {command}")
        expect(f"{command} --bogus", run(exe, command, fox, "--bogus"), USAGE, stderr_has="'--bogus'")
    expect("info --jsn", run(exe, "info", fox, "--jsn"), USAGE, stderr_has="'--jsn'")
    expect("info --json twice", run(exe, "info", fox, "--json", "--json"), USAGE, stderr_has="--json given twice")
    expect("skeleton --threshold twice", run(exe, "skeleton", fox, "--threshold", "0.2", "--threshold", "0.9"),
           USAGE, stderr_has="--threshold given twice")
    expect("motion --clip twice", run(exe, "motion", fox, "--clip", "Walk", "--clip", "Run"), USAGE,
           stderr_has="--clip given twice")
    expect("skeleton --clip (no value)", run(exe, "skeleton", fox, "--clip"), USAGE, stderr_has="needs a value")
    for value in ("1.5", "-0.1", "nan", "x"):
        expect(f"skeleton --threshold {value}", run(exe, "skeleton", fox, "--threshold", value), USAGE,
               stderr_has="--threshold")
    expect("motion --cost fast", run(exe, "motion", fox, "--cost", "fast"), USAGE, stderr_has="--cost")
    expect("eval --frames -3", run(exe, "eval", fox, fox, "--frames", "-3"), USAGE, stderr_has="--frames")
    expect("info --unit furlong", run(exe, "info", bvh, "--unit", "furlong"), USAGE, stderr_has="--unit")
    expect("info --unit -1", run(exe, "info", bvh, "--unit", "-1"), USAGE, stderr_has="--unit")
    expect("info two files", run(exe, "info", fox, fox), USAGE, stderr_has="usage: mlod info")
    # Bad input, not a bad command line: 2.
    expect("info missing file", run(exe, "info", os.path.join(tmp, "none.glb")), INPUT, stderr_has="none.glb")
    expect("skeleton unknown clip", run(exe, "skeleton", fox, "--clip", "NoSuchClip"), INPUT,
           stderr_has="NoSuchClip")
    # By content: the same GLB named .vrm, and a BVH named .txt.
    os.makedirs(tmp, exist_ok=True)
    vrm = os.path.join(tmp, "Fox.vrm")
    shutil.copyfile(fox, vrm)
    p = run(exe, "info", vrm, "--json")
    expect("info Fox.vrm", p, OK)
    if p.returncode == 0 and json.loads(p.stdout).get("joints") != 24:
        failures.append(f"info Fox.vrm: {p.stdout[:200]}")
    txt = os.path.join(tmp, "take.txt")
    shutil.copyfile(bvh, txt)
    expect("info take.txt", run(exe, "info", txt), OK, stdout_has="joints:     31")
    # --unit: the default is CMU's, names and numbers are accepted, errors scale with it.
    units = {}
    for unit in (None, "cm", "0.01", "m"):
        args = ["info", bvh, "--json"] + (["--unit", unit] if unit else [])
        p = run(exe, *args)
        expect(f"info --unit {unit}", p, OK)
        if p.returncode == 0:
            units[unit] = json.loads(p.stdout)["unit_m"]
    if abs(units.get(None, 0) - 0.056444) > 1e-6 or abs(units.get("cm", 0) - 0.01) > 1e-9 or \
            units.get("cm") != units.get("0.01") or units.get("m") != 1.0:
        failures.append(f"--unit: unit_m per option {units}")
    p = run(exe, "motion", bvh, "--unit", "cm", "--json")
    expect("motion --unit cm", p, OK)
    if p.returncode == 0 and abs(json.loads(p.stdout)["virtual_vertex_distance"] - 3.0) > 1e-4:
        failures.append("motion --unit cm: the 3 cm virtual vertices are not 3 file units")


def check_host(exe, assets):
    fox = os.path.join(assets, "fox", "Fox.glb")
    wizard = os.path.join(assets, "quaternius-wizard", "Wizard.glb")
    expect("host --help", run(exe, "--help"), OK, stdout_has="usage: mlod_host_c")
    expect("host (no asset)", run(exe), USAGE, stderr_has="usage: mlod_host_c")
    expect("host --bogus", run(exe, fox, "--bogus"), USAGE, stderr_has="--bogus")
    expect("host --frames twice", run(exe, fox, "--frames", "2", "--frames", "3"), USAGE, stderr_has="twice")
    expect("host --frames (no value)", run(exe, fox, "--frames"), USAGE, stderr_has="--frames")
    expect("host --characters 0", run(exe, fox, "--characters", "0"), USAGE, stderr_has="--characters")
    expect("host missing file", run(exe, "/no/such/file.glb"), INPUT, stderr_has="file.glb")
    # --compare builds the asset twice: its warnings are printed once. The Wizard is the bundled
    # asset that warns; a sanitizer run leaves it out (it took 200 s there) and runs --compare in
    # "host_c: short crowd run".
    if not is_swept(wizard, assets):
        return
    p = run(exe, wizard, "--characters", "8", "--frames", "2", "--compare", "--quiet")
    expect("host --compare", p, OK)
    lines = [l for l in p.stderr.splitlines() if "non-manifold" in l]
    if len(lines) != 1:
        failures.append(f"host --compare: {len(lines)} non-manifold warnings, expected 1: {lines}")


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "mlod":
        check_mlod(sys.argv[2], sys.argv[3], sys.argv[4])
    elif len(sys.argv) == 4 and sys.argv[1] == "host":
        check_host(sys.argv[2], sys.argv[3])
    else:
        print(__doc__)
        return 2
    for f in failures:
        print("FAIL:", f)
    print(f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
