"""The bindings' shared scenario (docs/bindings.md): the same hash as samples/host_c --checksum."""
import os
import shutil
import tempfile
import unittest

import numpy as np

from common import CESIUM, cesium_type, fnv1a64, library, mlod


def run_scenario(make_context):
    with make_context(max_characters=100, metric=mlod.Metric.DISTANCE) as crowd:
        ids = [crowd.spawn(position=(1.0 + 2.0 * i, 0.0, 0.0), time=i / 64.0) for i in range(100)]
        for _ in range(60):
            crowd.begin_frame(eye=(0.0, 1.5, 0.0), dt=1.0 / 64.0)
            crowd.update()
        indices = crowd.indices(ids[30])
        positions = crowd.skin(ids[30]).positions
        return fnv1a64(indices, positions), len(indices), crowd.vertex_buffer_size


class Scenario(unittest.TestCase):
    def test_hash_equals_host_c(self):
        """Type then context (the current flow), and the deprecated one-call context."""
        with open(os.environ["MLOD_SCENARIO_CHECKSUM"]) as f:
            want_hash, want_indices, want_vertices = f.read().split()
        kind = cesium_type()
        with library().load_asset(CESIUM) as asset:
            for name, make in (("for_types", lambda **o: mlod.Context.for_types([kind], **o)),
                               ("context_create", asset.create_context)):
                with self.subTest(flow=name):
                    got, indices, vertices = run_scenario(make)
                    self.assertEqual((indices, vertices), (int(want_indices), int(want_vertices)))
                    self.assertEqual("%016x" % got, want_hash)
                    self.assertLess(indices, 3 * 4672)  # character 30 (61 m) is at a reduced mesh level

    def test_missing_file(self):
        with self.assertRaises(mlod.Error) as caught:
            library().load_asset(os.path.join(os.path.dirname(CESIUM), "no-such-file.glb"))
        self.assertEqual(caught.exception.code, mlod.Result.FILE_NOT_FOUND)
        self.assertIn("no-such-file.glb", caught.exception.message)

    def test_truncated_file(self):
        tmp = tempfile.mkdtemp()
        try:
            path = os.path.join(tmp, "truncated.glb")
            with open(CESIUM, "rb") as src, open(path, "wb") as dst:
                dst.write(src.read(4096))
            with self.assertRaises(mlod.Error) as caught:
                library().load_asset(path)
            self.assertIn(caught.exception.code, (mlod.Result.INVALID_FORMAT, mlod.Result.IO))
            self.assertIn("truncated.glb", caught.exception.message)
        finally:
            shutil.rmtree(tmp)

    def test_limits_and_call_order(self):
        with self.assertRaises(mlod.Error) as caught:
            library().load_asset(CESIUM, limits={"max_joints": 5})
        self.assertEqual(caught.exception.code, mlod.Result.LIMIT_EXCEEDED)
        self.assertIn("CesiumMan.glb", caught.exception.message)
        with self.assertRaises(TypeError):
            library().load_asset(CESIUM, limits={"max_bones": 5})
        with mlod.Context.for_types([cesium_type()], max_characters=1) as crowd:
            crowd.spawn()
            with self.assertRaises(mlod.Error) as caught:
                crowd.update()  # before the first begin_frame
            self.assertEqual(caught.exception.code, mlod.Result.CALL_ORDER)
            with self.assertRaises(mlod.Error) as caught:
                crowd.spawn()  # the pool of 1 is full
            self.assertEqual(caught.exception.code, mlod.Result.LIMIT_EXCEEDED)

    def test_stale_id(self):
        with mlod.Context.for_types([cesium_type()], max_characters=2) as crowd:
            a = crowd.spawn()
            crowd.despawn(a)
            b = crowd.spawn()  # reuses the slot with a new generation
            with self.assertRaises(mlod.Error) as caught:
                crowd.lod(a)
            self.assertEqual(caught.exception.code, mlod.Result.INVALID_HANDLE)
            self.assertIn("stale", caught.exception.message)
            self.assertEqual(crowd.lod(b)["level"], (0, 0, 0))
            self.assertIsInstance(crowd.palette(b), np.ndarray)


if __name__ == "__main__":
    unittest.main()
