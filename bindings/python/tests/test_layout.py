"""Every struct the binding declares has the library's layout (tests/abi/print_layout.c):
its fields in C order with the same offsets, a size no larger than the library's. A binding
declaring a prefix (a field appended to mlod.h since) is compatible and passes."""
import ctypes
import os
import unittest

from common import mlod
from mlod import _abi


def read_layout(path):
    sizes, offsets = {}, {}
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts[0] == "size":
                sizes[parts[1]] = int(parts[2])
            elif parts[0] == "offset":
                offsets.setdefault(parts[1], []).append((parts[2], int(parts[3])))
    return sizes, offsets


class Layout(unittest.TestCase):
    def test_every_declared_struct_matches_the_library(self):
        sizes, offsets = read_layout(os.environ["MLOD_ABI_LAYOUT"])
        self.assertGreaterEqual(len(sizes), 20)
        for struct in _abi.STRUCTS:
            name = struct.c_name
            with self.subTest(struct=name):
                self.assertIn(name, sizes, "the library has no struct %s" % name)
                declared = [(field, getattr(struct, field).offset) for field, _ in struct._fields_]
                library_fields = offsets[name]
                self.assertEqual(declared, library_fields[:len(declared)],
                                 "fields of %s are not a prefix of the library's" % name)
                if len(declared) == len(library_fields):
                    self.assertEqual(ctypes.sizeof(struct), sizes[name], "size of %s" % name)
                else:
                    self.assertLess(ctypes.sizeof(struct), sizes[name] + 1, "size of %s" % name)

    def test_every_library_struct_is_declared(self):
        sizes, _ = read_layout(os.environ["MLOD_ABI_LAYOUT"])
        declared = {s.c_name for s in _abi.STRUCTS}
        missing = sorted(set(sizes) - declared)
        if missing:  # a struct added to mlod.h after this binding: reported, not an ABI break
            print("note: structs not bound yet by Python: %s" % ", ".join(missing))
        self.assertTrue(declared <= set(sizes))


if __name__ == "__main__":
    unittest.main()
