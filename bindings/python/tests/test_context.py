"""The crowd context: levels follow distance, every desc field reaches the library."""
import math
import threading
import unittest

import numpy as np

from common import CESIUM, cesium_type, library, mlod


class Crowd(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.asset = library().load_asset(CESIUM)

    @classmethod
    def tearDownClass(cls):
        cls.asset.close()

    def test_levels_follow_distance(self):
        with mlod.Context.for_types([cesium_type()], max_characters=40, metric=mlod.Metric.DISTANCE) as crowd:
            ids = [crowd.spawn(position=(1.0 + 4.0 * i, 0.0, 0.0), time=0.05 * i) for i in range(40)]
            for _ in range(10):
                crowd.begin_frame(eye=(0.0, 1.7, 0.0), dt=1 / 30)
                crowd.update(0, 17)
                crowd.update(17)
            lods = [crowd.lod(c) for c in ids]
            for near, far in zip(lods, lods[1:]):
                self.assertTrue(all(f >= n for n, f in zip(near["level"], far["level"])))
                self.assertLessEqual(far["triangles"], near["triangles"])
            self.assertEqual(lods[0]["triangles"], 4672)
            self.assertLess(lods[-1]["triangles"], 4672 // 2)
            self.assertEqual(int(crowd.histogram(mlod.Layer.MESH).sum()), 40)
            stats = crowd.stats()
            self.assertEqual(stats["characters"], 40)
            self.assertLess(stats["triangles"], stats["full_triangles"])
            self.assertEqual(crowd.live_characters(), 40)

    def test_desc_fields_reach_the_library(self):
        with self.asset.create_context(max_characters=8, metric=mlod.Metric.DISTANCE,
                                       ranges=[(1, 2), (1, 2), (1, 2)], level_counts=(2, 3, 2),
                                       hysteresis=-1.0, max_update_interval=1,
                                       mesh=mlod.MeshOptions(max_influences=4)) as crowd:
            self.assertEqual(crowd.info["level_count"], (2, 3, 2))
            c = crowd.spawn(position=(50.0, 0.0, 0.0))
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1)
            crowd.update()
            self.assertEqual(crowd.lod(c)["level"], (1, 2, 1))  # far beyond every range: the coarsest
        with mlod.Context.for_types([cesium_type()], max_characters=2, metric=mlod.Metric.DISTANCE,
                                    full_detail_layers=0x7) as crowd:
            c = crowd.spawn(position=(500.0, 0.0, 0.0))
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1)
            crowd.update()
            self.assertEqual(crowd.lod(c)["level"], (0, 0, 0))
        with mlod.Context.for_types([cesium_type()], max_characters=2, metric=mlod.Metric.SCREEN_SIZE) as crowd:
            c = crowd.spawn(position=(500.0, 0.0, 0.0))
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1, vertical_fov=1.0, viewport_height=1080)
            crowd.update()
            self.assertGreater(crowd.lod(c)["level"][mlod.Layer.MESH], 0)
        with self.assertRaises(mlod.Error) as caught:
            self.asset.create_context(metric=mlod.Metric.DISTANCE, ranges=[(10, 5), (5, 80), (10, 100)])
        self.assertEqual(caught.exception.code, mlod.Result.INVALID_ARGUMENT)

    def test_screen_error_metric_bounds_the_projected_error(self):
        with mlod.Context.for_types([cesium_type()], max_characters=40, metric=mlod.Metric.SCREEN_ERROR,
                                    pixel_tolerance=2.0) as crowd:
            ids = [crowd.spawn(position=(1.0 + 5.0 * i, 0.0, 0.0)) for i in range(40)]
            crowd.begin_frame(eye=(0.0, 1.5, 0.0), dt=1 / 30, vertical_fov=1.0, viewport_height=1080)
            crowd.update()
            lods = [crowd.lod(c) for c in ids]
            self.assertTrue(all(lod["error_px"] <= 2.0 + 1e-3 for lod in lods))
            self.assertGreater(sum(lods[-1]["level"]), 0)  # 196 m away: coarser than full detail
            self.assertLessEqual(crowd.stats()["max_error_px"], 2.0 + 1e-3)

    def test_view_direction_bounds_off_axis_characters(self):
        # 40 degrees off the view axis a displacement shows up to 1/cos^2 = 1.7x larger: with the
        # view given the controller chooses otherwise (finer levels, or a shorter update interval)
        # and still stays within the tolerance.
        def choices(view):
            with mlod.Context.for_types([cesium_type()], max_characters=30, metric=mlod.Metric.SCREEN_ERROR) as crowd:
                a = math.radians(40.0)
                ids = [crowd.spawn(position=(d * math.sin(a), 0.0, -d * math.cos(a))) for d in range(5, 155, 5)]
                crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=1 / 30, vertical_fov=1.0, viewport_height=1080, **view)
                crowd.update()
                lods = [crowd.lod(c) for c in ids]
                self.assertTrue(all(lod["error_px"] <= 1.0 + 1e-3 for lod in lods))
                return [(lod["level"], lod["update_interval"]) for lod in lods]
        self.assertNotEqual(choices({"forward": (0.0, 0.0, -1.0), "viewport_width": 1920}), choices({}))
        with mlod.Context.for_types([cesium_type()], max_characters=2) as crowd:
            for bad in ({"forward": (0.0, 0.0, -2.0), "viewport_width": 1920}, {"viewport_width": 1920},
                        {"forward": (0.0, 0.0, -1.0)}):
                with self.assertRaises(mlod.Error) as caught:
                    crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1, vertical_fov=1.0, viewport_height=1080, **bad)
                self.assertEqual(caught.exception.code, mlod.Result.INVALID_ARGUMENT)

    def test_budget_set_and_move(self):
        with mlod.Context.for_types([cesium_type()], max_characters=10, metric=mlod.Metric.DISTANCE) as crowd:
            ids = [crowd.spawn(position=(2.0 + i, 0.0, 0.0)) for i in range(10)]
            crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1, budget=mlod.Budget.TRIANGLES, budget_limit=10000)
            crowd.update()
            self.assertLessEqual(crowd.stats()["triangles"], 10000)
            self.assertGreater(crowd.stats()["budget_demoted"], 0)
            crowd.set(ids[0], speed=2.0, flags=mlod.CharacterFlags.PAUSED)
            self.assertEqual(crowd.get(ids[0])["flags"], mlod.CharacterFlags.PAUSED)
            crowd.move(ids[1], (90.0, 0.0, 0.0))
            self.assertEqual(crowd.get(ids[1])["position"], (90.0, 0.0, 0.0))
            with self.assertRaises(TypeError):
                crowd.set(ids[0], colour=1)

    def test_threads_on_disjoint_ranges_equal_one_call(self):
        def run(threads):
            with mlod.Context.for_types([cesium_type()], max_characters=64) as crowd:
                ids = [crowd.spawn(position=(1.0 + 3.0 * i, 0.0, 0.0), time=0.1 * i) for i in range(64)]
                scratches = [crowd.new_scratch() for _ in range(threads)]
                for _ in range(5):
                    crowd.begin_frame(eye=(0.0, 1.5, 0.0), dt=1 / 30)
                    step = 64 // threads
                    workers = [threading.Thread(target=crowd.update, args=(t * step, step, scratches[t]))
                               for t in range(threads)]
                    for w in workers:
                        w.start()
                    for w in workers:
                        w.join()
                return np.stack([crowd.palette(c) for c in ids])
        self.assertTrue((run(1) == run(4)).all())


if __name__ == "__main__":
    unittest.main()
