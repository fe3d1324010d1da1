#include "mlod/motion/motion_sampler.hpp"

#include <algorithm>

#include "motion/interpolate.hpp"
#include "motion/timeline.hpp"

namespace mlod {

namespace {

// Where `time` falls on a level: key row `row`, and the fraction f toward row + 1 (0 on a
// key, before the first key or past the last). Both samplers below read it.
struct LevelSample {
    uint32_t row = 0;
    float f = 0.0f;
};

LevelSample locate(const MotionKeys& keys, float time, bool loop, MotionCursor* cursor) noexcept {
    const uint32_t count = keys.keyCount();
    const float u = motion_detail::keyPosition(time, keys.first_key_time, keys.sample_rate, keys.duration, loop);
    uint32_t local_hint = 0;
    uint32_t& hint = cursor ? cursor->segment : local_hint;
    const float* pos = keys.positions.data();
    switch (motion_detail::findSegment(pos, count, u, hint)) {
        case motion_detail::SegmentKind::First:
            return LevelSample{0, 0.0f};
        case motion_detail::SegmentKind::Last:
            return LevelSample{count - 1, 0.0f};
        case motion_detail::SegmentKind::Between:
            break;
    }
    return LevelSample{hint, (u - pos[hint]) / (pos[hint + 1] - pos[hint])};
}

}  // namespace

Result sampleMotion(const MotionKeys& keys, float time, const MotionSampleOptions& options, MotionCursor* cursor,
                    Transform* out, uint32_t out_count, const Logger& log) noexcept {
    if (!isFinite(time)) return fail(log, Result::InvalidArgument, "motion sample: time %f is not a finite number", time);
    const uint32_t count = keys.keyCount();
    const uint32_t joints = keys.joint_count;
    if (count == 0 || keys.keys.size() != static_cast<size_t>(count) * joints)
        return fail(log, Result::InvalidArgument, "motion sample: the level holds no keys");
    if (!out || out_count < joints)
        return fail(log, Result::InvalidArgument, "motion sample: output holds %u transforms, the level has %u joints",
                    out ? out_count : 0u, joints);
    const LevelSample at = locate(keys, time, options.loop, cursor);
    if (at.f == 0.0f) {
        std::copy(keys.row(at.row), keys.row(at.row) + joints, out);
        return Result::Ok;
    }
    motion_detail::blendRows(keys.row(at.row), keys.row(at.row + 1), at.f, joints,
                             options.rotation == RotationBlend::Nlerp, out);
    return Result::Ok;
}

void sampleMotionJoints(const MotionKeys& keys, float time, const MotionSampleOptions& options, MotionCursor* cursor,
                        const uint16_t* joints, uint32_t joint_list_count, Transform* out_locals) noexcept {
    const LevelSample at = locate(keys, time, options.loop, cursor);
    const Transform* a = keys.row(at.row);
    if (at.f == 0.0f) {
        for (uint32_t i = 0; i < joint_list_count; ++i) out_locals[joints[i]] = a[joints[i]];
        return;
    }
    const Transform* b = keys.row(at.row + 1);
    const bool nlerp = options.rotation == RotationBlend::Nlerp;
    for (uint32_t i = 0; i < joint_list_count; ++i) {
        const uint32_t j = joints[i];
        motion_detail::blendOne(a[j], b[j], at.f, nlerp, out_locals[j]);
    }
}

}  // namespace mlod
