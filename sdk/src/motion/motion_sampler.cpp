#include "mlod/motion/motion_sampler.hpp"

#include <algorithm>

#include "motion/interpolate.hpp"
#include "motion/timeline.hpp"

namespace mlod {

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

    const float u = motion_detail::keyPosition(time, keys.first_key_time, keys.sample_rate, keys.duration, options.loop);
    uint32_t local_hint = 0;
    uint32_t& hint = cursor ? cursor->segment : local_hint;
    const float* pos = keys.positions.data();
    switch (motion_detail::findSegment(pos, count, u, hint)) {
        case motion_detail::SegmentKind::First:
            std::copy(keys.row(0), keys.row(0) + joints, out);
            return Result::Ok;
        case motion_detail::SegmentKind::Last:
            std::copy(keys.row(count - 1), keys.row(count - 1) + joints, out);
            return Result::Ok;
        case motion_detail::SegmentKind::Between:
            break;
    }
    const uint32_t s = hint;
    const float f = (u - pos[s]) / (pos[s + 1] - pos[s]);
    if (f == 0.0f) {
        std::copy(keys.row(s), keys.row(s) + joints, out);
        return Result::Ok;
    }
    motion_detail::blendRows(keys.row(s), keys.row(s + 1), f, joints, options.rotation == RotationBlend::Nlerp, out);
    return Result::Ok;
}

void sampleMotionJoints(const MotionKeys& keys, float time, const MotionSampleOptions& options, MotionCursor* cursor,
                        const uint16_t* joints, uint32_t joint_list_count, Transform* out_locals) noexcept {
    const uint32_t count = keys.keyCount();
    const float u = motion_detail::keyPosition(time, keys.first_key_time, keys.sample_rate, keys.duration, options.loop);
    uint32_t local_hint = 0;
    uint32_t& hint = cursor ? cursor->segment : local_hint;
    const float* pos = keys.positions.data();
    const motion_detail::SegmentKind kind = motion_detail::findSegment(pos, count, u, hint);
    const uint32_t row = kind == motion_detail::SegmentKind::First ? 0u
                         : kind == motion_detail::SegmentKind::Last ? count - 1 : hint;
    const Transform* a = keys.row(row);
    const float f = kind == motion_detail::SegmentKind::Between ? (u - pos[row]) / (pos[row + 1] - pos[row]) : 0.0f;
    if (f == 0.0f) {
        for (uint32_t i = 0; i < joint_list_count; ++i) out_locals[joints[i]] = a[joints[i]];
        return;
    }
    const Transform* b = keys.row(row + 1);
    const bool nlerp = options.rotation == RotationBlend::Nlerp;
    for (uint32_t i = 0; i < joint_list_count; ++i) {
        const uint32_t j = joints[i];
        motion_detail::blendOne(a[j], b[j], f, nlerp, out_locals[j]);
    }
}

}  // namespace mlod
