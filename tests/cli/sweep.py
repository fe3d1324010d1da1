"""Which bundled files an every-asset sweep visits: all of them, except in a sanitizer run
(MLOD_TEST_SANITIZED=1, set by the asan and tsan test presets), which visits the files listed in
tests/data/sanitizer_sweep.txt. The C++ suites' test::swept reads the same list."""
import os

LIST = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "sanitizer_sweep.txt")


def is_swept(path, asset_dir):
    if os.environ.get("MLOD_TEST_SANITIZED") != "1":
        return True
    with open(LIST) as f:
        subset = {line.strip() for line in f if line.strip() and not line.startswith("#")}
    return os.path.relpath(path, asset_dir).replace(os.sep, "/") in subset


def swept(files, asset_dir):
    kept = [p for p in files if is_swept(p, asset_dir)]
    if not kept:
        raise SystemExit(f"{LIST}: names none of the sweep's files")
    return kept
