#!/usr/bin/env python3
"""The ABI baseline check: the built library against the stored baseline of the release.

  abi_baseline.py check  --library LIB --baseline FILE --header mlod.h
  abi_baseline.py update --library LIB --baseline FILE --header mlod.h

`check` runs libabigail's abidiff (leaf changes, opaque handle types suppressed) and fails
on anything but compatible additions (docs/abi_policy.md): added functions, and fields
appended to a struct (a size increase whose new members all start at or after the old
size). A removed or changed function, a moved, retyped or removed field, a changed typedef
fail. It also checks that the SONAME is libmlod.so.<MLOD_VERSION_MAJOR>.
`update` writes the baseline (abidw) from the library: run it when a release is cut (or
a new major starts), never to make a failing check pass."""
import argparse
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SUPPRESSIONS = os.path.join(HERE, "baseline", "opaque_handles.abignore")
ABIDW_FLAGS = ["--exported-interfaces-only", "--no-show-locs", "--no-corpus-path", "--no-comp-dir-path",
               "--type-id-style", "hash"]
SIZE = re.compile(r"^type size changed from (\d+) to (\d+) \(in bits\)$")
INSERTIONS = re.compile(r"^\d+ data member insertions?:$")
MEMBER = re.compile(r"^'.*', at offset (\d+) \(in bits\)( at .*)?$")
STRUCT = re.compile(r"^'struct (\w+)' changed:$")
SUMMARY = re.compile(r"^Removed/Changed/Added (functions|variables) summary: (\d+) Removed, (\d+) Changed")


def header_major(header):
    with open(header) as f:
        m = re.search(r"#define MLOD_VERSION_MAJOR (\d+)", f.read())
    return int(m.group(1))


def soname(library):
    out = subprocess.run(["readelf", "-d", library], capture_output=True, text=True, check=True).stdout
    m = re.search(r"\(SONAME\)\s+Library soname: \[(.*)\]", out)
    return m.group(1) if m else None


def appended_only(body):
    """Problems in abidiff's leaf-change report; [] when every change is an append."""
    problems, struct, old_size = [], None, None
    for raw in body:
        line = raw.strip()
        if not line:
            continue
        m = STRUCT.match(line)
        if m:
            struct, old_size = m.group(1), None
            continue
        if struct is None:
            problems.append(line)
            continue
        m = SIZE.match(line)
        if m:
            old_size = int(m.group(1))
            if int(m.group(2)) <= old_size:
                problems.append("%s: %s" % (struct, line))
            continue
        if INSERTIONS.match(line):
            continue
        m = MEMBER.match(line)
        if m and old_size is not None and int(m.group(1)) >= old_size:
            continue
        problems.append("%s: %s" % (struct, line))
    return problems


def check(args):
    failures = []
    want = "libmlod.so.%d" % header_major(args.header)
    have = soname(args.library)
    if have != want:
        failures.append("SONAME is %s, expected %s (the major version)" % (have, want))
    run = subprocess.run(["abidiff", "--leaf-changes-only", "--no-added-syms", "--suppressions", SUPPRESSIONS,
                          args.baseline, args.library], capture_output=True, text=True)
    report = run.stdout + run.stderr
    if run.returncode & 3:
        failures.append("abidiff could not compare (exit %d):\n%s" % (run.returncode, report))
    elif run.returncode & 8:
        failures.append("incompatible ABI change (a function or variable removed):\n" + report)
    elif run.returncode & 4:
        lines = run.stdout.splitlines()
        for line in lines:
            m = SUMMARY.match(line)
            if m and (m.group(3) != "0" or m.group(2) != "0"):
                failures.append("%s removed or changed: %s" % (m.group(1), line))
        body = [l for l in lines if not l.startswith(("Leaf changes summary", "Changed leaf types summary",
                                                      "Removed/Changed/Added"))]
        problems = appended_only(body)
        if problems:
            failures.append("ABI changes that are not appended fields:\n  " + "\n  ".join(problems) +
                            "\nabidiff's report:\n" + run.stdout)
    if failures:
        print("ABI check against %s FAILED:\n%s" % (os.path.basename(args.baseline), "\n".join(failures)))
        print("If the break is intended, it needs a new major version (docs/abi_policy.md).")
        return 1
    added = "compatible additions only" if run.returncode & 4 else "no changes"
    print("ABI of %s vs %s: %s; SONAME %s" % (args.library, os.path.basename(args.baseline), added, have))
    return 0


def update(args):
    subprocess.run(["abidw"] + ABIDW_FLAGS + ["--out-file", args.baseline, args.library], check=True)
    print("wrote %s from %s" % (args.baseline, args.library))
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("mode", choices=["check", "update"])
    parser.add_argument("--library", required=True)
    parser.add_argument("--baseline", required=True)
    parser.add_argument("--header", required=True)
    args = parser.parse_args()
    return check(args) if args.mode == "check" else update(args)


if __name__ == "__main__":
    sys.exit(main())
