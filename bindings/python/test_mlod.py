#!/usr/bin/env python3
"""Tests of the Python binding against the real library on the bundled CesiumMan.

usage: test_mlod.py LIBMLOD SAMPLES_ASSETS_DIR
"""
import ctypes
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mlod  # noqa: E402

LIB_PATH, ASSETS = sys.argv[1], sys.argv[2]
CESIUM = os.path.join(ASSETS, "cesium-man", "CesiumMan.glb")


class Layout(unittest.TestCase):
    def test_struct_sizes_match_the_frozen_abi(self):
        if ctypes.sizeof(ctypes.c_void_p) != 8:
            self.skipTest("frozen sizes below are LP64's")
        sizes = {mlod._ContextDesc: 120, mlod._ContextInfo: 52, mlod._CharacterDesc: 44, mlod._FrameDesc: 48,
                 mlod._CharacterLod: 56, mlod._FrameStats: 72, mlod._AssetLoadDesc: 64}
        for struct, size in sizes.items():
            self.assertEqual(ctypes.sizeof(struct), size, struct.__name__)


class Crowd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.lib = mlod.Library(LIB_PATH)
        cls.asset = cls.lib.load_asset(CESIUM)

    @classmethod
    def tearDownClass(cls):
        cls.asset.close()

    def test_frames_levels_and_outputs(self):
        with self.asset.create_context(max_characters=40) as crowd:
            ids = [crowd.spawn(position=(1.0 + 4.0 * i, 0.0, 0.0), time=0.05 * i) for i in range(40)]
            for frame in range(10):
                crowd.begin_frame(eye=(0.0, 1.7, 0.0), dt=1 / 30)
                crowd.update(0, 17)
                crowd.update(17)
            lods = [crowd.lod(c) for c in ids]
            for near, far in zip(lods, lods[1:]):
                self.assertTrue(all(f >= n for n, f in zip(near["level"], far["level"])))
                self.assertLessEqual(far["triangles"], near["triangles"])
            self.assertEqual(lods[0]["triangles"], 4672)
            self.assertLess(lods[-1]["triangles"], 4672 // 2)
            self.assertEqual(int(crowd.histogram(mlod.LAYER_MESH).sum()), 40)

            palette = crowd.palette(ids[0])
            self.assertEqual(palette.shape, (crowd.joint_count, 4, 4))
            self.assertTrue(np.isfinite(palette).all())
            self.assertTrue(np.allclose(palette[:, 3, 3], 1.0))  # affine: column 3, row 3

            for c in (ids[0], ids[-1]):
                idx = crowd.indices(c)
                self.assertEqual(len(idx), 3 * crowd.lod(c)["triangles"])
                positions, normals = crowd.skin(c)
                used = np.unique(idx)
                self.assertTrue(np.isfinite(positions[used]).all())
                lengths = np.linalg.norm(normals[used], axis=1)
                self.assertTrue(np.allclose(lengths, 1.0, atol=1e-3))
                extent = positions[used].max(axis=0) - positions[used].min(axis=0)
                self.assertGreater(extent.max(), 1.0)  # a posed character about 1.5 m tall, not zeros

            stats = crowd.stats()
            self.assertEqual(stats["characters"], 40)
            self.assertLess(stats["triangles"], stats["full_triangles"])

    def test_move_keeps_time_and_ids_go_stale(self):
        with self.asset.create_context(max_characters=4) as crowd:
            a = crowd.spawn(position=(2.0, 0.0, 0.0))
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.5)
            crowd.update()
            crowd.move(a, (90.0, 0.0, 0.0))
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.0)
            crowd.update()
            self.assertGreater(crowd.lod(a)["level"][mlod.LAYER_MESH], 0)
            crowd.despawn(a)
            with self.assertRaises(mlod.Error) as caught:
                crowd.lod(a)
            self.assertEqual(caught.exception.code, -2)
            self.assertIn("stale", str(caught.exception))

    def test_bad_input_raises_with_the_message(self):
        with self.assertRaises(mlod.Error) as caught:
            self.lib.load_asset(os.path.join(ASSETS, "no-such-file.glb"))
        self.assertEqual(caught.exception.code, -5)
        self.assertIn("no-such-file.glb", str(caught.exception))
        with self.asset.create_context(max_characters=2) as crowd:
            with self.assertRaises(mlod.Error) as caught:
                crowd.spawn(clip=99)
            self.assertIn("clip 99", str(caught.exception))
            with self.assertRaises(mlod.Error):
                crowd.begin_frame(eye=(float("nan"), 0.0, 0.0), dt=0.1)
        with self.assertRaises(mlod.Error):
            self.asset.create_context(max_characters=1 << 25)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
