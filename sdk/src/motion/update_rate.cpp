#include "mlod/motion/update_rate.hpp"

#include <algorithm>
#include <cmath>

#include "motion/interpolate.hpp"

namespace mlod {

float updateIntervalFrames(float alpha, const UpdateRateOptions& options) noexcept {
    if (std::isnan(alpha)) alpha = 0.0f;
    alpha = std::clamp(alpha, 0.0f, 1.0f);
    const float k_max = std::max(1.0f, isFinite(options.max_interval_frames) ? options.max_interval_frames : 1.0f);
    return 1.0f + alpha * (k_max - 1.0f);
}

Result sampleUpdateRate(const MotionKeys& keys, float time, float frame_dt, float alpha,
                        const UpdateRateOptions& options, const MotionSampleOptions& sample_options,
                        UpdateRateState& state, Transform* pose_cache, uint32_t cache_count, Transform* out,
                        uint32_t out_count, const Logger& log) noexcept {
    const uint32_t joints = keys.joint_count;
    if (!isFinite(time)) return fail(log, Result::InvalidArgument, "update-rate sample: time %f is not finite", time);
    if (!(frame_dt > 0.0f) || !isFinite(frame_dt))
        return fail(log, Result::InvalidArgument, "update-rate sample: frame step %f is not positive", frame_dt);
    if (!pose_cache || cache_count < 2 * joints)
        return fail(log, Result::InvalidArgument, "update-rate sample: the pose cache holds %u transforms, needs %u",
                    pose_cache ? cache_count : 0u, 2 * joints);
    const float k = updateIntervalFrames(alpha, options);
    if (k <= 1.0f) {  // full rate: exactly the direct sample
        state.valid = 0;
        return sampleMotion(keys, time, sample_options, &state.cursor, out, out_count, log);
    }
    if (!out || out_count < joints)
        return fail(log, Result::InvalidArgument, "update-rate sample: output holds %u transforms, the level has %u joints",
                    out ? out_count : 0u, joints);
    const float interval = k * frame_dt;
    Transform* half[2] = {pose_cache, pose_cache + joints};
    Result r = Result::Ok;
    const bool stale = !state.valid || time < state.time_a || time > state.time_b + interval;
    if (stale) {
        state.newer = 1;
        state.time_a = time;
        state.time_b = time + interval;
        r = sampleMotion(keys, state.time_a, sample_options, &state.cursor, half[0], joints, log);
        if (ok(r)) r = sampleMotion(keys, state.time_b, sample_options, &state.cursor, half[1], joints, log);
    } else if (time > state.time_b) {  // the blend reached the newer pose: it becomes the older
        state.newer ^= 1u;
        state.time_a = state.time_b;
        state.time_b = state.time_a + interval;
        r = sampleMotion(keys, state.time_b, sample_options, &state.cursor, half[state.newer], joints, log);
    }
    if (!ok(r)) {
        state.valid = 0;
        return r;
    }
    state.valid = 1;
    const float f = std::clamp((time - state.time_a) / (state.time_b - state.time_a), 0.0f, 1.0f);
    const Transform* older = half[state.newer ^ 1u];
    if (f == 0.0f) std::copy(older, older + joints, out);  // at a sample time: that sample, exactly
    else motion_detail::blendRows(older, half[state.newer], f, joints, options.blend == RotationBlend::Nlerp, out);
    return Result::Ok;
}

}  // namespace mlod
