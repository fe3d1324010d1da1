#!/usr/bin/env python3
"""The export list of libmlod, checked four ways (stdlib only):
nm -D --defined-only of the shared library == capi/mlod.sym globals == capi/mlod.def
EXPORTS == the MLOD_API functions declared in mlod.h, and every export starts with mlod_."""
import argparse
import re
import subprocess
import sys


def sym_file(path):
    text = re.sub(r"/\*.*?\*/", "", open(path).read(), flags=re.S)
    text = re.sub(r"#[^\n]*", "", text)
    nodes = re.findall(r"([A-Za-z_][A-Za-z0-9_.]*)\s*\{", text)
    names = []
    for block in re.findall(r"global:(.*?)local:", text, flags=re.S):
        names += [n.strip() for n in block.split(";") if n.strip()]
    if not re.search(r"local:\s*\*\s*;", text):
        sys.exit(f"{path}: the version script must end its node with 'local: *;'")
    return set(nodes), names


def def_file(path):
    names, in_exports = [], False
    for line in open(path):
        line = line.split(";")[0].strip()
        if not line:
            continue
        if line.upper() == "EXPORTS":
            in_exports = True
        elif in_exports:
            names.append(line.split()[0])
    return names


def header(path):
    text = re.sub(r"/\*.*?\*/", "", open(path).read(), flags=re.S)
    # Experimental functions are declared but deliberately not exported (abi_policy.md).
    text = re.sub(r"#if(?:def)?\s+\(?\s*(?:defined\s*\(\s*)?MLOD_EXPERIMENTAL.*?#endif", "", text, flags=re.S)
    return re.findall(r"MLOD_API\s[^;{]*?MLOD_CALL\s+(mlod_\w+)\s*\(", text)


def exported(nm, library, version_nodes):
    out = subprocess.run([nm, "-D", "--defined-only", library], check=True, capture_output=True, text=True).stdout
    names = []
    for line in out.splitlines():
        parts = line.split()
        if len(parts) < 2:
            continue
        name = parts[-1].split("@")[0]
        if parts[-2] == "A" and name in version_nodes:
            continue  # the version node itself (MLOD_0)
        names.append(name)
    return names


def diff(label_a, a, label_b, b):
    problems = []
    for name in sorted(set(a) - set(b)):
        problems.append(f"  {name}: in {label_a}, not in {label_b}")
    for name in sorted(set(b) - set(a)):
        problems.append(f"  {name}: in {label_b}, not in {label_a}")
    return problems


def main():
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--nm", default="nm")
    p.add_argument("--library", required=True)
    p.add_argument("--sym", required=True)
    p.add_argument("--def", dest="def_path", required=True)
    p.add_argument("--header", required=True)
    a = p.parse_args()

    nodes, sym = sym_file(a.sym)
    defs = def_file(a.def_path)
    decls = header(a.header)
    lib = exported(a.nm, a.library, nodes)
    problems = []
    for label, names in (("mlod.sym", sym), ("mlod.def", defs), ("mlod.h", decls), ("the library", lib)):
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            problems.append(f"  {label} lists {', '.join(dupes)} more than once")
    problems += [f"  {n}: exported but does not start with mlod_" for n in lib if not n.startswith("mlod_")]
    problems += diff("the library (nm -D)", lib, "mlod.sym", sym)
    problems += diff("mlod.def", defs, "mlod.sym", sym)
    problems += diff("mlod.h", decls, "mlod.sym", sym)
    if set(sym) == set(defs) and sym != defs:
        problems.append("  mlod.sym and mlod.def list the exports in different orders (keep them append-only, in step)")
    if problems:
        print("export list mismatch:\n" + "\n".join(problems))
        return 1
    print(f"{len(lib)} exports, all mlod_, equal to mlod.sym, mlod.def and mlod.h")
    return 0


if __name__ == "__main__":
    sys.exit(main())
