"""Misuse of output arrays raises before the library is called; nothing is written past a buffer."""
import unittest

import numpy as np

from common import CESIUM, cesium_type, library, mlod


class Outputs(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.crowd = mlod.Context.for_types([cesium_type()], max_characters=4, flags=mlod.SampleFlags.SKIN_UNIT_NORMALS)
        cls.id = cls.crowd.spawn(position=(3.0, 0.0, 0.0))
        cls.crowd.begin_frame(eye=(0.0, 1.5, 0.0), dt=0.1)
        cls.crowd.update()

    @classmethod
    def tearDownClass(cls):
        cls.crowd.close()

    def test_too_small_array_raises_and_is_untouched(self):
        small = np.full((10, 3), 7.0, dtype=np.float32)
        expected = r"positions: shape \(10, 3\), expected \(%d, 3\)" % self.crowd.vertex_buffer_size
        with self.assertRaisesRegex(ValueError, expected):
            self.crowd.skin(self.id, positions=small)
        self.assertTrue((small == 7.0).all())

    def test_wrong_dtype_raises(self):
        with self.assertRaisesRegex(TypeError, "positions: dtype float64, expected float32"):
            self.crowd.skin(self.id, positions=np.zeros((self.crowd.vertex_buffer_size, 3)))

    def test_fortran_order_raises(self):
        f = np.zeros((self.crowd.vertex_buffer_size, 3), dtype=np.float32, order="F")
        with self.assertRaisesRegex(ValueError, "not C-contiguous"):
            self.crowd.skin(self.id, positions=f)
        strided = np.zeros((self.crowd.vertex_buffer_size, 6), dtype=np.float32)[:, :3]
        with self.assertRaisesRegex(ValueError, "not C-contiguous"):
            self.crowd.skin(self.id, positions=strided)

    def test_read_only_and_non_arrays_raise(self):
        ro = np.zeros((self.crowd.joint_count, 4, 4), dtype=np.float32)
        ro.flags.writeable = False
        with self.assertRaisesRegex(ValueError, "read-only"):
            self.crowd.palette(self.id, out=ro)
        with self.assertRaisesRegex(TypeError, "expected a numpy.ndarray, got list"):
            self.crowd.palette(self.id, out=[0.0] * 16)
        with self.assertRaisesRegex(ValueError, "normals: shape"):
            self.crowd.skin(self.id, normals=np.zeros((3, 3), np.float32))

    def test_given_outputs_are_filled_in_place(self):
        positions = np.zeros((self.crowd.vertex_buffer_size, 3), dtype=np.float32)
        normals = np.zeros_like(positions)
        result = self.crowd.skin(self.id, positions=positions, normals=normals)
        self.assertIs(result.positions, positions)
        self.assertIs(result.normals, normals)
        used = np.unique(self.crowd.indices(self.id))
        self.assertTrue(np.allclose(np.linalg.norm(normals[used], axis=1), 1.0, atol=1e-3))
        self.assertGreater(np.ptp(positions[used], axis=0).max(), 1.0)  # a posed 1.5 m character, not zeros
        palette = np.zeros((self.crowd.joint_count, 4, 4), dtype=np.float32)
        self.assertIs(self.crowd.palette(self.id, out=palette), palette)
        self.assertTrue(np.allclose(palette[:, 3, 3], 1.0))

    def test_uint16_indices_match_uint32(self):
        wide = self.crowd.indices(self.id)
        narrow = self.crowd.indices(self.id, out=np.zeros(self.crowd.info["max_index_count"], np.uint16))
        self.assertEqual(narrow.dtype, np.uint16)
        self.assertTrue((wide == narrow).all())

    def test_closed_objects_raise(self):
        with library().load_asset(CESIUM) as asset:
            crowd = asset.create_context(max_characters=1)
        self.assertTrue(crowd.closed)  # the asset closed its context first
        with self.assertRaisesRegex(ValueError, "Context is closed"):
            crowd.spawn()
        with self.assertRaisesRegex(ValueError, "Asset is closed"):
            asset.create_context()
        asset.close()  # twice is fine


if __name__ == "__main__":
    unittest.main()
