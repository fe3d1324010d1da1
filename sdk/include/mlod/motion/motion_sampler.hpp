// Run-time sampling of a motion level into caller memory: no allocation, O(1) per joint
// per frame in forward playback (the cursor remembers the segment), bit-identical to
// random access. Rotations slerp (or nlerp), translations and scales lerp.
#pragma once
#include <cstdint>

#include "mlod/motion/motion_keys.hpp"

namespace mlod {

enum class RotationBlend : uint32_t {
    // Slerp on the shortest arc, evaluated without trigonometry (Eberly's polynomial):
    // weights within 1.5e-8 of exact slerp for keys up to 90 degrees apart, 2e-5 at 180.
    Slerp = 0,
    // Normalized lerp: about half the cost; its rotation error grows with the angle between
    // the keys: 0.03 degree at 30 degrees apart, 0.27 at 60, 0.92 at 90, 8.1 at 180.
    Nlerp = 1,
};

struct MotionSampleOptions {
    bool loop = true;  // times outside [0, duration] wrap; false: they clamp to the ends
    RotationBlend rotation = RotationBlend::Slerp;
};

// Per character (and per clip): where the last sample was. Any value is safe (a stale
// cursor, or one used on another level, costs a binary search), zero is a fine start.
struct MotionCursor {
    uint32_t segment = 0;
};

// Samples every joint of `keys` at `time` seconds into out[0 .. joint_count). `cursor`
// may be null (random access). Returns InvalidArgument (logged) when time is NaN or
// infinite, `keys` is empty, or out is null or shorter than the joint count; out is
// untouched then. Before the first key (or with one key) the first key holds; past the
// last, the last. At a source key time the result is that key, bit for bit.
// Thread safety: reentrant; keys are read only. Allocation: none.
Result sampleMotion(const MotionKeys& keys, float time, const MotionSampleOptions& options, MotionCursor* cursor,
                    Transform* out, uint32_t out_count, const Logger& log) noexcept;

// The crowd run-time's variant: samples only `joints` (original joint indices, e.g. the
// kept joints of a reduced skeleton) into out_locals indexed by original joint; other
// entries are untouched. Same arithmetic as sampleMotion (bit-identical per joint).
// No validation (the context checks its levels once at build): keys must be non-empty,
// every listed joint below keys.joint_count and time finite. Allocation: none.
void sampleMotionJoints(const MotionKeys& keys, float time, const MotionSampleOptions& options, MotionCursor* cursor,
                        const uint16_t* joints, uint32_t joint_list_count, Transform* out_locals) noexcept;

}  // namespace mlod
