"""The per-layer APIs: skeleton, mesh (levels, records apply/undo, shared levels), motion."""
import ctypes
import unittest

import numpy as np

from common import CESIUM, library, mlod


class Layers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.asset = library().load_asset(CESIUM)

    @classmethod
    def tearDownClass(cls):
        cls.asset.close()

    def test_asset_queries(self):
        a = self.asset
        self.assertEqual(a.info["triangle_count"], 4672)
        self.assertTrue(a.info["flags"] & mlod.AssetFlags.HAS_NORMALS)
        parents = a.joint_parents()
        self.assertEqual(parents[0], -1)
        self.assertTrue(all(parents[j] < j for j in range(a.joint_count)))
        self.assertEqual(a.find_joint(a.joint_name(3)), 3)
        self.assertEqual(a.mesh_indices().max(), a.vertex_count - 1)
        self.assertTrue(np.allclose(a.mesh_weights().sum(axis=1), 1.0, atol=1e-5))
        self.assertEqual(a.clip_keys(0).shape[1:], (a.joint_count, 10))
        with self.assertRaises(mlod.Error) as caught:
            a.find_clip("no such clip")
        self.assertEqual(caught.exception.code, mlod.Result.NOT_FOUND)

    def test_asset_from_host_arrays(self):
        a = self.asset
        clip = {"name": "walk", "keys": a.clip_keys(0), "sample_rate": a.clip_info(0)["sample_rate"],
                "first_key_time": a.clip_info(0)["first_key_time"], "duration": a.clip_info(0)["duration"]}
        with library().create_asset(a.joint_parents(), a.bind_pose(), joint_names=[a.joint_name(j) for j in
                                    range(a.joint_count)], inverse_bind_matrices=a.inverse_bind_matrices(),
                                    positions=a.mesh_positions(), normals=a.mesh_normals(), uv0=a.mesh_uv0(),
                                    joints=a.mesh_joints(), weights=a.mesh_weights(),
                                    indices=a.mesh_indices().reshape(-1, 3), clips=[clip]) as copy:
            self.assertEqual(copy.info["triangle_count"], 4672)
            self.assertEqual(copy.find_clip("walk"), 0)
            self.assertEqual(copy.joint_name(3), a.joint_name(3))
            self.assertTrue((copy.mesh_positions() == a.mesh_positions()).all())
            self.assertTrue((copy.mesh_indices() == a.mesh_indices()).all())
        bad_parents = a.joint_parents().copy()
        bad_parents[1] = 5  # a parent after its child
        with self.assertRaises(mlod.Error) as caught:
            library().create_asset(bad_parents, a.bind_pose())
        self.assertEqual(caught.exception.code, mlod.Result.INVALID_DATA)
        self.assertIn("host data", caught.exception.message)
        with self.assertRaisesRegex(ValueError, "bind_pose: shape"):
            library().create_asset(a.joint_parents(), a.bind_pose()[:3])
        with self.assertRaisesRegex(ValueError, "weights: shape"):
            library().create_asset(a.joint_parents(), a.bind_pose(), positions=a.mesh_positions(),
                                   joints=a.mesh_joints(), weights=a.mesh_weights()[:10], indices=a.mesh_indices())

    def test_skeleton_layer(self):
        with self.asset.create_skeleton_lod() as lod, lod.create_reduced() as reduced:
            labels = lod.labels()
            self.assertEqual(labels[0], mlod.Label.ROOT)
            self.assertGreater(lod.level_count(), 1)
            full = reduced.evaluate_palette(0, 0.5)
            reduced.extract(mlod.ALL_CLIPS, 1.0)
            joints = reduced.joints()
            kept = set(joints["kept_joints"].tolist())
            # t = 1 is the coarsest level: roots and hubs always stay (the default measured order may drop the rest).
            hubs = (mlod.Label.ROOT, mlod.Label.MAJOR, mlod.Label.EXTREME)
            self.assertTrue({j for j in range(len(labels)) if labels[j] in hubs} <= kept)
            self.assertLess(len(kept), len(labels))
            coarse = reduced.evaluate_palette(0, 0.5)
            self.assertTrue(np.isfinite(coarse).all())
            self.assertFalse((coarse == full).all())
            with self.assertRaises(mlod.Error) as caught:
                reduced.extract(0, 1.5)
            self.assertEqual(caught.exception.code, mlod.Result.INVALID_ARGUMENT)

    def test_skeleton_hold_and_order_options(self):
        # The paper's bind freeze: a removed joint's palette entry is its kept ancestor's, bit for
        # bit (docs/skeleton_lod.md); the default clip-mean hold keeps the clip's bend instead.
        def coarse(hold, order):
            with self.asset.create_skeleton_lod(hold=hold, order=order) as lod, lod.create_reduced() as reduced:
                reduced.extract(0, 1.0)
                return reduced.joints()["remap"], reduced.evaluate_palette(0, 0.5)
        remap, paper = coarse(mlod.SkeletonHold.BIND, mlod.SkeletonOrder.ENERGY)
        removed = [j for j in range(len(remap)) if remap[j] != j]
        self.assertTrue(removed)
        for j in removed:
            self.assertTrue((paper[j] == paper[remap[j]]).all(), j)
        remap, mean = coarse(mlod.SkeletonHold.CLIP_MEAN, mlod.SkeletonOrder.MEASURED)
        self.assertTrue(any(not (mean[j] == mean[remap[j]]).all() for j in range(len(remap)) if remap[j] != j))
        with self.asset.create_skeleton_lod() as lod:
            levels = [lod.level_info(0, level) for level in range(lod.level_count(0))]
            self.assertEqual((levels[0]["max_error_m"], levels[0]["kept_count"]), (0.0, len(remap)))
            for finer, coarser in zip(levels, levels[1:]):
                self.assertLess(coarser["kept_count"], finer["kept_count"])
                self.assertGreaterEqual(coarser["max_error_m"], finer["max_error_m"])
                self.assertGreaterEqual(coarser["max_error_m"], coarser["rms_error_m"])
            with self.assertRaises(mlod.Error) as caught:
                lod.level_info(0, len(levels))
            self.assertEqual(caught.exception.code, mlod.Result.NOT_FOUND)
        with self.assertRaises(mlod.Error) as caught:
            self.asset.create_skeleton_lod(hold=99)
        self.assertEqual(caught.exception.code, mlod.Result.INVALID_ARGUMENT)
        self.assertIn("hold", caught.exception.message)

    def test_mesh_layer_records_apply_undo(self):
        with self.asset.create_mesh_lod(mlod.MeshOptions(shared_level_count=4)) as lod, lod.create_state() as state:
            source = state.indices().copy()
            self.assertEqual(len(source), 3 * 4672)
            state.set_triangle_ratio(0.5)
            self.assertLessEqual(state.triangle_count, 2336)
            state.set_level(0)
            self.assertTrue((state.indices() == source).all())
            # record 0 has no parents: apply then undo restores the source exactly
            self.assertTrue(state.record_status(0) & mlod.RecordStatus.CAN_APPLY)
            state.apply(0)
            self.assertTrue(state.record_status(0) & mlod.RecordStatus.APPLIED)
            self.assertEqual(state.level()["applied_count"], 1)
            state.undo(0)
            self.assertTrue((state.indices() == source).all())
            child = next(r for r in range(1, lod.record_count) if lod.record(r)["parent_count"] > 0)
            parents, _ = lod.record_dependencies(child)
            with self.assertRaises(mlod.Error) as caught:
                state.apply(child)  # a parent is not applied
            self.assertIn(str(parents[0]), caught.exception.message)
            self.assertEqual(lod.shared_level_count(), 4)
            self.assertTrue((lod.shared_level_indices(0) == source).all())
            self.assertEqual(lod.shared_level_for_ratio(1.0), 0)
            self.assertEqual(lod.shared_level(0)["max_error_m"], 0.0)
            self.assertGreater(lod.shared_level(3)["max_error_m"], 0.0)
            self.assertEqual(lod.positions().shape, (lod.vertex_count, 3))
            state.set_view_dependent(2000, eye=(0.0, 1.0, 5.0))
            self.assertLessEqual(state.triangle_count, 2000 + 8)
            self.assertEqual(len(state.active_vertices()), state.level()["vertex_count"])

    def test_motion_layer(self):
        with self.asset.create_motion_lod(0) as lod:
            self.assertGreater(lod.level_count, 1)
            keys = [lod.level_info(level)["key_count"] for level in range(lod.level_count)]
            self.assertEqual(keys, sorted(keys, reverse=True))
            self.assertEqual(lod.level_for_alpha(0.0), 0)
            cursor = ctypes.c_uint32(0)
            a = lod.sample(lod.level_count - 1, 0.4, cursor=cursor)
            b = lod.sample(lod.level_count - 1, 0.4)
            self.assertTrue((a == b).all())  # the cursor never changes the result
            with self.assertRaises(mlod.Error):
                lod.sample(lod.level_count, 0.0)
        with self.assertRaises(mlod.Error) as caught:
            self.asset.create_motion_lod(7)
        self.assertEqual(caught.exception.code, mlod.Result.NOT_FOUND)


if __name__ == "__main__":
    unittest.main()
