#!/usr/bin/env python3
"""Writes the small malformed BVH files (and two valid ones) the importer tests read (tests/io/test_bvh_bad.cpp).

Each file is a copy of one tiny valid BVH with one defect. Run from anywhere:
    python3 tests/data/bad/make_bad_bvh.py
The outputs are committed; rerunning must reproduce them byte for byte.
"""
import os

HERE = os.path.dirname(os.path.abspath(__file__))

HIERARCHY = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation
\tJOINT Spine
\t{
\t\tOFFSET 0 1 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 0 1 0
\t\t}
\t}
}
"""
MOTION_HEAD = "MOTION\nFrames: 2\nFrame Time: 0.0333333\n"
FRAMES = "0 1 0 10 20 30 5 6 7\n0.5 1 0 11 21 31 6 7 8\n"
VALID = HIERARCHY + MOTION_HEAD + FRAMES

def replaced(old, new, text=VALID):
    assert old in text, old
    return text.replace(old, new, 1)

CASES = {
    # CHANNELS counts mlod does not read (4) and counts BVH cannot have (7).
    "channels_4.bvh": replaced("CHANNELS 3 Zrotation Xrotation Yrotation",
                               "CHANNELS 4 Xposition Zrotation Xrotation Yrotation"),
    "channels_7.bvh": replaced("CHANNELS 3 Zrotation Xrotation Yrotation",
                               "CHANNELS 7 Zrotation Xrotation Yrotation Xposition Yposition Zposition Wrotation"),
    "unknown_channel.bvh": replaced("CHANNELS 3 Zrotation Xrotation Yrotation",
                                    "CHANNELS 3 Zrotation Xrotation Wrotation"),
    "duplicate_channel.bvh": replaced("CHANNELS 3 Zrotation Xrotation Yrotation",
                                      "CHANNELS 3 Zrotation Xrotation Zrotation"),
    "no_channels.bvh": replaced("\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n", ""),
    "end_site_channels.bvh": replaced("\t\t\tOFFSET 0 1 0\n\t\t}", "\t\t\tOFFSET 0 1 0\n\t\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n\t\t}"),
    # Motion data that is short: a short line (frame 2, on line 20), and fewer lines than Frames.
    "short_frame_line.bvh": replaced("0.5 1 0 11 21 31 6 7 8", "0.5 1 0 11 21 31 6 7"),
    "long_frame_line.bvh": replaced("0.5 1 0 11 21 31 6 7 8", "0.5 1 0 11 21 31 6 7 8 9"),
    "too_few_frames.bvh": replaced("Frames: 2", "Frames: 3"),
    "missing_motion.bvh": HIERARCHY,
    "non_numeric_value.bvh": replaced("0.5 1 0 11 21 31 6 7 8", "0.5 1 0 11 abc 31 6 7 8"),
    "non_numeric_frames.bvh": replaced("Frames: 2", "Frames: two"),
    "frames_zero.bvh": replaced("Frames: 2", "Frames: 0"),
    "frames_negative.bvh": replaced("Frames: 2", "Frames: -5"),
    "frame_time_zero.bvh": replaced("Frame Time: 0.0333333", "Frame Time: 0"),
    # Accepted before issue 14: a clip of 3e25 s at 0.00 Hz. Refused by limits.max_clip_seconds.
    "frame_time_absurd.bvh": replaced("Frame Time: 0.0333333", "Frame Time: 1e25"),
    "frame_time_negative.bvh": replaced("Frame Time: 0.0333333", "Frame Time: -0.0333333"),
    "frame_time_nan.bvh": replaced("Frame Time: 0.0333333", "Frame Time: nan"),
    "nan_value.bvh": replaced("0.5 1 0 11 21 31 6 7 8", "0.5 1 0 11 nan 31 6 7 8"),
    "inf_value.bvh": replaced("0 1 0 10 20 30 5 6 7", "0 1 0 10 20 30 5 inf 7"),
    "nan_offset.bvh": replaced("\t\tOFFSET 0 1 0\n\t\tCHANNELS", "\t\tOFFSET 0 nan 0\n\t\tCHANNELS"),
    # Braces: one '}' too many after the root, one missing before MOTION.
    "extra_close_brace.bvh": replaced("}\nMOTION", "}\n}\nMOTION"),
    "missing_close_brace.bvh": replaced("\t}\n}\nMOTION", "\t}\nMOTION"),
    # Cut in the middle of the hierarchy (inside the OFFSET of the End Site).
    "truncated.bvh": VALID[:VALID.index("\t\t\tOFFSET 0 1 0") + len("\t\t\tOFFSET 0 1")],
    "not_bvh.bvh": "glTF\x02\x00\x00\x00 this is not a motion file\n",
}

# Valid files (written to tests/data/bvh/): the base file, and the base with CRLF line ends,
# trailing spaces and a blank line between frames, which the importer must tolerate.
GOOD = {
    "tiny.bvh": VALID,
    "tiny_crlf_trailing_spaces.bvh": (HIERARCHY + MOTION_HEAD + "0 1 0 10 20 30 5 6 7   \n\n"
                                      "0.5 1 0 11 21 31 6 7 8 \t\n").replace("\n", "\r\n"),
}

def main():
    for name, text in sorted(CASES.items()):
        with open(os.path.join(HERE, name), "w", newline="") as f:
            f.write(text)
    good_dir = os.path.join(HERE, "..", "bvh")
    os.makedirs(good_dir, exist_ok=True)
    for name, text in sorted(GOOD.items()):
        with open(os.path.join(good_dir, name), "w", newline="") as f:
            f.write(text)

if __name__ == "__main__":
    main()
