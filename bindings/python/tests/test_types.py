"""Character types: built once, shared by contexts; mixed crowds; lifetimes; cache files."""
import os
import tempfile
import unittest

import numpy as np

from common import CESIUM, cesium_type, library, mlod


class Types(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.asset = library().load_asset(CESIUM)
        cls.fine = cesium_type()  # shared by the run: never closed here
        cls.coarse = cls.asset.create_character_type(level_counts=(2, 2, 2))

    @classmethod
    def tearDownClass(cls):
        cls.asset.close()

    def test_type_info_and_vertex_buffer(self):
        self.assertEqual(self.fine.joint_count, 19)
        fine_levels = self.fine.info["level_count"]
        self.assertTrue(all(n >= 4 for n in fine_levels))  # the defaults: many levels per layer
        self.assertEqual(self.coarse.info["level_count"], (2, 2, 2))
        errors = [self.fine.level_error(mlod.Layer.MESH, 0, level)["max_error_m"]
                  for level in range(fine_levels[mlod.Layer.MESH])]
        self.assertEqual(errors[0], 0.0)
        self.assertEqual(errors, sorted(errors))
        self.assertGreater(errors[-1], 0.0)
        vb = self.fine.vertex_buffer()
        self.assertEqual(vb["positions"].shape, (self.fine.vertex_buffer_size, 3))
        self.assertTrue(np.allclose(vb["weights"].sum(axis=1), 1.0, atol=1e-5))

    def test_baked_palettes_are_reported(self):
        # Types bake their clips' palettes by default: the type, its motion levels and its
        # characters say so; a type built without them reports none.
        self.assertGreater(self.fine.info["baked_palette_bytes"], 0)
        motion = self.fine.level_error(mlod.Layer.MOTION, 0, 0)
        self.assertGreater(motion["baked_bytes"], 0)
        self.assertGreaterEqual(motion["baked_max_error_m"], motion["baked_rms_error_m"])
        self.assertEqual(self.fine.level_error(mlod.Layer.MESH, 0, 1)["baked_bytes"], 0)
        def baked_at_40m(character_type):
            # At 40 m the default controller keeps CesiumMan's skeleton whole and poses it from
            # the baked samples when the type has them (their error is far below a pixel there).
            with mlod.Context.for_types([character_type], max_characters=1) as crowd:
                c = crowd.spawn(position=(40.0, 0.0, 0.0))
                crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1)
                crowd.update()
                return crowd.lod(c)["baked"]
        self.assertEqual(baked_at_40m(self.fine), 1)
        with self.asset.create_character_type(level_counts=(2, 2, 2), baked_palettes=False) as plain:
            self.assertEqual(plain.info["baked_palette_bytes"], 0)
            self.assertEqual(plain.level_error(mlod.Layer.MOTION, 0, 0)["baked_bytes"], 0)
            self.assertEqual(baked_at_40m(plain), 0)

    def test_cache_file_round_trip(self):
        data = self.coarse.to_bytes()
        self.assertEqual(data[:8], b"MLODTYPE")
        with mlod.load_character_type(data=data, library=library()) as loaded:
            self.assertEqual(loaded.info, self.coarse.info)
            self.assertEqual(loaded.to_bytes(), data)
            for name, array in loaded.vertex_buffer().items():
                self.assertTrue((array == self.coarse.vertex_buffer()[name]).all(), name)
            with tempfile.TemporaryDirectory() as tmp:
                path = os.path.join(tmp, "cesium.mlod")
                loaded.save(path)
                with mlod.load_character_type(path, library=library()) as from_file:
                    self.assertEqual(from_file.to_bytes(), data)
            far = {"metric": mlod.Metric.DISTANCE}
            with mlod.Context.for_types([self.coarse, loaded], max_characters=2, **far) as crowd:
                a = crowd.spawn(position=(20.0, 0.0, 0.0), type=0)
                b = crowd.spawn(position=(20.0, 0.0, 0.0), type=1)
                crowd.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1)
                crowd.update()
                self.assertTrue((crowd.palette(a) == crowd.palette(b)).all())
                self.assertTrue((crowd.indices(a) == crowd.indices(b)).all())

    def test_corrupt_cache_files_are_refused(self):
        data = bytearray(self.coarse.to_bytes())
        for forged, code in ((data[: len(data) // 3], mlod.Result.INVALID_FORMAT),
                             (data[:8] + bytes([data[8] + 1]) + data[9:], mlod.Result.VERSION_MISMATCH),
                             (b"glTF" + data[4:], mlod.Result.INVALID_FORMAT)):
            with self.assertRaises(mlod.Error) as caught:
                mlod.load_character_type(data=bytes(forged), library=library())
            self.assertEqual(caught.exception.code, code)
            self.assertIn("memory", str(caught.exception))
        with self.assertRaises(ValueError):
            mlod.load_character_type(library=library())

    def test_contexts_share_a_type_and_mix_types(self):
        far = {"metric": mlod.Metric.DISTANCE}
        with mlod.Context.for_types([self.fine, self.coarse], max_characters=4, **far) as crowd, \
                mlod.Context.for_types([self.fine], max_characters=2, **far) as other:
            self.assertEqual(crowd.info["type_count"], 2)
            a = crowd.spawn(position=(200.0, 0.0, 0.0), type=0)
            b = crowd.spawn(position=(200.0, 0.0, 0.0), type=1)
            c = other.spawn(position=(200.0, 0.0, 0.0))
            for ctx in (crowd, other):
                ctx.begin_frame(eye=(0.0, 0.0, 0.0), dt=0.1)
                ctx.update()
            coarsest = tuple(n - 1 for n in self.fine.info["level_count"])
            self.assertEqual(crowd.lod(a)["level"], coarsest)  # the type's coarsest levels
            self.assertEqual(crowd.lod(b)["level"], (1, 1, 1))  # coarsest of 2
            self.assertEqual(crowd.get(b)["type"], 1)
            self.assertTrue((crowd.palette(a) == other.palette(c)).all())
            self.assertTrue((crowd.indices(a) == other.indices(c)).all())
            with self.assertRaises(mlod.Error) as caught:
                crowd.spawn(type=2)
            self.assertEqual(caught.exception.code, mlod.Result.INVALID_ARGUMENT)
        with self.assertRaises(TypeError):
            mlod.Context.for_types([self.asset])
        with self.assertRaises(mlod.Error):  # build fields belong to the type
            mlod.Context.for_types([self.fine], metric=mlod.Metric.DISTANCE, ranges=[(10, 5), (5, 80), (10, 100)])

    def test_closing_a_type_closes_its_contexts_first(self):
        data = self.fine.to_bytes()  # loaded types: no build, the same lifetime rules
        kind = mlod.load_character_type(data=data, library=library())
        other = mlod.load_character_type(data=data, library=library())
        crowd = mlod.Context.for_types([kind, other], max_characters=1)
        other.close()
        self.assertTrue(crowd.closed)
        self.assertFalse(kind.closed)
        kind.close()


if __name__ == "__main__":
    unittest.main()
