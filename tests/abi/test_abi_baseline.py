#!/usr/bin/env python3
"""The baseline check's classifier on abidiff reports of each kind of change (so the check
can fail, and accepts what the ABI policy allows)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from abi_baseline import appended_only  # noqa: E402


def body(text):
    return text.strip("\n").splitlines()


class Classifier(unittest.TestCase):
    def test_appended_field_is_accepted(self):
        self.assertEqual(appended_only(body("""
'struct mlod_context_desc' changed:
  type size changed from 960 to 1024 (in bits)
  1 data member insertion:
    'float screen_error', at offset 960 (in bits) at mlod.h:1100:1
""")), [])

    def test_inserted_moved_retyped_or_shrunk_fields_are_refused(self):
        inserted = body("""
'struct t_desc' changed:
  type size changed from 96 to 128 (in bits)
  1 data member insertion:
    'unsigned int x', at offset 64 (in bits) at t.h:1:1
  there are data member changes:
    'float b' offset changed from 64 to 96 (in bits) (by +32 bits)
""")
        self.assertEqual(len(appended_only(inserted)), 3)
        retyped = body("""
'struct t_desc' changed:
  type size changed from 96 to 192 (in bits)
  there are data member changes:
    type 'float' of 't_desc::a' changed:
      type name changed from 'float' to 'double'
""")
        self.assertTrue(appended_only(retyped))
        in_tail_padding = body("""
'struct t' changed:
  type size changed from 192 to 256 (in bits)
  1 data member insertion:
    'unsigned int z', at offset 160 (in bits)
""")
        self.assertTrue(appended_only(in_tail_padding))
        shrunk = body("""
'struct t' changed:
  type size changed from 192 to 160 (in bits)
""")
        self.assertTrue(appended_only(shrunk))

    def test_changed_typedef_or_function_is_refused(self):
        self.assertTrue(appended_only(body("""
'typedef mlod_result' changed:
  underlying type 'typedef int32_t' changed
""")))
        self.assertTrue(appended_only(body("""
1 function with some sub-type change:
  [C] 'function int t_create(const t_desc*)' has some sub-type changes:
    parameter 2 of type 'int' was added
""")))


if __name__ == "__main__":
    unittest.main()
