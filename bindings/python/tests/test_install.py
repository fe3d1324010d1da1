"""`pip install bindings/python` offline, then the installed package finds the library through
MLOD_LIBRARY, and without it says where it looked."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from common import HERE, LIBRARY_PATH


class Install(unittest.TestCase):
    def test_offline_install_and_library_lookup(self):
        tmp = tempfile.mkdtemp()
        try:
            source = os.path.dirname(HERE)
            pip = subprocess.run([sys.executable, "-m", "pip", "install", "--no-index", "--no-deps",
                                  "--no-cache-dir", "--target", tmp, source], capture_output=True, text=True)
            if pip.returncode != 0 and "No module named pip" in pip.stderr:
                self.skipTest("this Python has no pip")
            self.assertEqual(pip.returncode, 0, pip.stdout + pip.stderr)
            env = dict(os.environ, PYTHONPATH=tmp)
            env.pop("MLOD_LIBRARY", None)
            env["MLOD_LIBRARY"] = os.path.join(tmp, "nowhere", "libmlod.so.0")
            probe = "import mlod; lib = mlod.Library(); print(lib.path)"
            missing = subprocess.run([sys.executable, "-c", probe], env=env, cwd=tmp, capture_output=True, text=True)
            self.assertNotEqual(missing.returncode, 0)
            self.assertIn("LibraryNotFoundError", missing.stderr)
            self.assertIn(env["MLOD_LIBRARY"] + " (no such file)", missing.stderr)
            self.assertIn(os.path.join(tmp, "mlod", "libmlod.so.0"), missing.stderr)  # next to the package
            env["MLOD_LIBRARY"] = LIBRARY_PATH
            found = subprocess.run([sys.executable, "-c", probe], env=env, cwd=tmp, capture_output=True, text=True)
            self.assertEqual(found.returncode, 0, found.stderr)
            self.assertEqual(found.stdout.strip(), LIBRARY_PATH)
        finally:
            shutil.rmtree(tmp)

    def test_explicit_missing_path_names_it(self):
        import mlod
        with self.assertRaises(mlod.LibraryNotFoundError) as caught:
            mlod.Library("/no/such/dir/libmlod.so.0")
        self.assertIn("/no/such/dir/libmlod.so.0 (no such file)", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
