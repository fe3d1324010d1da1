#!/usr/bin/env python3
"""`mlod cook` (stdlib only): the cache file of a bundled asset reports, through `mlod info`
and `mlod lod`, what the glTF reports (same joints, counts, clips; every level, error and
distance identical), is byte-identical when cooked twice, is told by content whatever its
name, and carries the build options given. Refusals: -o naming the input (exit 1, input
untouched), an input that is already a cache file or has no mesh (exit 2), bad option values
(exit 1), a truncated or corrupt cache file in `mlod info`/`mlod lod` (exit 2, message naming
the file).

With HOST_EXE (samples/host_c registers it): only the sample host's part: a cooked type runs
in mlod_host_c alone and mixed with glTF types, with the same LoD table as its glTF.

usage: test_cli_cook.py MLOD_EXE ASSET_DIR TMP_DIR [HOST_EXE]
"""
import json
import os
import shutil
import subprocess
import sys

EXIT_USAGE, EXIT_INPUT = 1, 2
# Quick to build; CesiumMan's build is the largest here (the other assets' round trips are
# checked in tests/offline).
ASSETS = ["rigged-figure/RiggedFigure.glb", "rigged-simple/RiggedSimple.glb", "simple-skin/SimpleSkin.gltf",
          "cesium-man/CesiumMan.glb", "male-base-mesh/male_base_mesh.glb"]


class Report:
    def __init__(self):
        self.passed = 0
        self.failures = []

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)


def run(exe, *args):
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)


def json_of(report, exe, *args):
    r = run(exe, *args)
    report.check(r.returncode == 0, f"mlod {' '.join(args)} exited {r.returncode}: {r.stderr.strip()}")
    try:
        return json.loads(r.stdout) if r.returncode == 0 else {}
    except json.JSONDecodeError as e:
        report.failures.append(f"mlod {' '.join(args)}: bad JSON ({e})")
        return {}


def check_host(report, exe, host, assets, tmp):
    figure = os.path.join(assets, ASSETS[0])
    fox = os.path.join(assets, "fox", "Fox.glb")
    cooked = os.path.join(tmp, "figure.mlod")
    r = run(exe, "cook", figure, "-o", cooked)
    report.check(r.returncode == 0, f"cook for the host: {r.stderr.strip()}")
    table = lambda out: [l for l in out.splitlines() if " ms" not in l and "/s" not in l and "time" not in l]
    base = ["--characters", "24", "--frames", "6"]
    from_gltf = run(host, figure, fox, *base)
    from_cache = run(host, cooked, fox, *base)
    report.check(from_gltf.returncode == 0 and from_cache.returncode == 0,
                 f"host runs: {from_gltf.returncode} {from_cache.returncode} {from_cache.stderr.strip()}")
    report.check("2 character types" in from_cache.stdout, "host: a mixed crowd of a cooked and a glTF type")
    report.check(table(from_gltf.stdout) == table(from_cache.stdout), "host: the cooked type's LoD table differs")
    r = run(host, cooked, "--checksum", os.path.join(tmp, "sum.txt"))
    report.check(r.returncode == EXIT_INPUT and "figure.mlod" in r.stderr, f"host --checksum of a cache file: {r.returncode}")
    truncated = os.path.join(tmp, "truncated.mlod")
    with open(cooked, "rb") as f, open(truncated, "wb") as g:
        g.write(f.read()[:1000])
    r = run(host, truncated)
    report.check(r.returncode == EXIT_INPUT and "truncated.mlod" in r.stderr, f"host of a truncated file: {r.returncode}")


def main():
    exe, assets, tmp = sys.argv[1], sys.argv[2], sys.argv[3]
    shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(tmp)
    report = Report()
    if len(sys.argv) > 4:
        check_host(report, exe, sys.argv[4], assets, tmp)
        for failure in report.failures:
            print("FAIL:", failure)
        print(f"{report.passed} passed, {len(report.failures)} failed")
        return 1 if report.failures else 0
    for rel in ASSETS:
        src = os.path.join(assets, rel)
        out = os.path.join(tmp, os.path.basename(rel) + ".mlod")
        r = run(exe, "cook", src, "-o", out)
        report.check(r.returncode == 0 and os.path.exists(out), f"cook {rel}: exit {r.returncode} {r.stderr.strip()}")
        if r.returncode != 0:
            continue
        with open(out, "rb") as f:
            first = f.read()
        report.check(first[:8] == b"MLODTYPE", f"{rel}: the cache file starts with {first[:8]!r}")
        again = out + ".again"
        run(exe, "cook", src, "-o", again)
        with open(again, "rb") as f:
            report.check(f.read() == first, f"{rel}: two cooks differ")

        gltf, cached = json_of(report, exe, "info", src, "--json"), json_of(report, exe, "info", out, "--json")
        for key in ("joints", "vertices", "triangles", "unit_m"):
            report.check(cached.get(key) == gltf.get(key), f"{rel}: info {key} {cached.get(key)} vs {gltf.get(key)}")
        report.check(cached.get("source") == src, f"{rel}: info source {cached.get('source')!r}")
        # cook's summary counts the file's clips; a clip-less file's stand-in is named as such.
        said = "0 clips (the bind pose stands in)" if not gltf.get("clips") else f"{len(gltf['clips'])} clips,"
        report.check(said in r.stdout, f"{rel}: cook says {r.stdout.strip()!r}, not {said!r}")
        # The default levels (1..24 a layer); a clip-less type stands in its bind pose.
        levels = cached.get("levels") or []
        good = len(levels) == 3 and all(1 <= n <= 24 for n in levels)
        if not gltf.get("clips"):
            good = good and levels[0] == 1 and levels[2] == 1
        report.check(good and levels == gltf.get("levels", levels), f"{rel}: levels {levels}")
        if gltf.get("clips"):
            strip = lambda clips: [(c["name"], c["keys"], round(c["duration"], 6)) for c in clips]
            report.check(strip(cached.get("clips", [])) == strip(gltf["clips"]), f"{rel}: info clips differ")
            lod_gltf, lod_cached = json_of(report, exe, "lod", src, "--json"), json_of(report, exe, "lod", out, "--json")
            lod_gltf.pop("file", None)
            lod_cached.pop("file", None)
            report.check(lod_gltf == lod_cached, f"{rel}: mlod lod of the cache file differs from the glTF's")
        else:
            report.check([c.get("name") for c in cached.get("clips", [])] == ["bind pose"],
                         f"{rel}: a clip-less type has one bind-pose clip")

    figure = os.path.join(assets, ASSETS[0])
    cooked = os.path.join(tmp, "RiggedFigure.glb.mlod")
    # Told by content: a cache file under a glTF name.
    disguised = os.path.join(tmp, "disguised.glb")
    shutil.copy(cooked, disguised)
    report.check(json_of(report, exe, "info", disguised, "--json").get("joints") == 19, "a renamed cache file")
    # Build options reach the type.
    levels = os.path.join(tmp, "levels.mlod")
    r = run(exe, "cook", figure, "-o", levels, "--mesh-levels", "2", "--motion-levels", "3", "--step", "triangle")
    report.check(r.returncode == 0, f"cook with options: {r.stderr.strip()}")
    cooked_levels = json_of(report, exe, "info", levels, "--json").get("levels") or []
    report.check(cooked_levels[1:] == [2, 3] and len(cooked_levels) == 3 and cooked_levels[0] >= 1, "options: levels")
    # Refusals.
    copy = os.path.join(tmp, "input.glb")
    shutil.copy(figure, copy)
    with open(copy, "rb") as f:
        before = f.read()
    for other in (copy, os.path.join(tmp, ".", "input.glb")):
        r = run(exe, "cook", copy, "-o", other)
        report.check(r.returncode == EXIT_USAGE and "overwrite" in r.stderr, f"cook -o IN: exit {r.returncode}")
    with open(copy, "rb") as f:
        report.check(f.read() == before, "cook -o IN changed its input")
    r = run(exe, "cook", cooked, "-o", os.path.join(tmp, "twice.mlod"))
    report.check(r.returncode == EXIT_INPUT and "already an mlod cache file" in r.stderr, "cook of a cache file")
    bvh = os.path.join(assets, "mocap-cmu-bvh", "01_03.bvh")
    r = run(exe, "cook", bvh, "-o", os.path.join(tmp, "bvh.mlod"))
    report.check(r.returncode == EXIT_INPUT and "01_03.bvh" in r.stderr, f"cook of a BVH: exit {r.returncode}")
    for bad in (["--mesh-levels", "0"], ["--skeleton-levels", "256"], ["--cost", "nope"], ["--tau", "-1"]):
        r = run(exe, "cook", figure, "-o", os.path.join(tmp, "bad.mlod"), *bad)
        report.check(r.returncode == EXIT_USAGE, f"cook {' '.join(bad)}: exit {r.returncode}")
    r = run(exe, "cook", figure)
    report.check(r.returncode == EXIT_USAGE, f"cook without -o: exit {r.returncode}")
    # Corrupt cache files are refused by info and lod, naming the file.
    with open(cooked, "rb") as f:
        good = f.read()
    for name, data in (("truncated.mlod", good[: len(good) // 2]), ("flipped.mlod", good[:200] + bytes([good[200] ^ 1]) + good[201:]),
                       ("version.mlod", good[:8] + b"\x63" + good[9:])):
        path = os.path.join(tmp, name)
        with open(path, "wb") as f:
            f.write(data)
        for command in ("info", "lod"):
            r = run(exe, command, path)
            report.check(r.returncode == EXIT_INPUT and name in r.stderr,
                         f"mlod {command} {name}: exit {r.returncode}, stderr {r.stderr.strip()!r}")
    for failure in report.failures:
        print("FAIL:", failure)
    print(f"{report.passed} passed, {len(report.failures)} failed")
    return 1 if report.failures else 0


if __name__ == "__main__":
    sys.exit(main())
