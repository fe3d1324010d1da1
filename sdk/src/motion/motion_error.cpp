#include "mlod/motion/motion_error.hpp"

#include <algorithm>
#include <vector>

#include "mlod/core/pose.hpp"

namespace mlod {
namespace {

struct KeysSource {
    const MotionKeys* keys;
    MotionSampleOptions options;
    MotionCursor cursor;
};

Result sampleKeys(void* user, float time, Transform* out, uint32_t out_count) {
    auto* s = static_cast<KeysSource*>(user);
    return sampleMotion(*s->keys, time, s->options, &s->cursor, out, out_count, Logger{});
}

}  // namespace

float assetUnitMetres(const Asset& asset) noexcept { return asset.unit_metres; }

Result measurePoseError(const Skeleton& skeleton, const MotionKeys& reference, const PoseSource& candidate,
                        const MotionErrorOptions& options, const Logger& log, MotionError& out) {
    const uint32_t joints = skeleton.jointCount();
    if (reference.joint_count != joints || reference.keyCount() == 0 || !candidate.sample)
        return fail(log, Result::InvalidArgument, "motion error: the reference does not match the skeleton's %u joints",
                    joints);
    if (!(options.virtual_vertex_distance > 0.0f) || !isFinite(options.virtual_vertex_distance))
        return fail(log, Result::InvalidArgument, "motion error: virtual vertex distance %g is not positive",
                    static_cast<double>(options.virtual_vertex_distance));

    std::vector<Transform> ref_local(joints), cand_local(joints);
    std::vector<Mat4> ref_model(joints), cand_model(joints);
    const uint32_t n = reference.keyCount();
    const uint32_t samples = 2 * n - 1;
    std::vector<float> errors;
    errors.reserve(static_cast<size_t>(samples) * joints);
    KeysSource ref{&reference, MotionSampleOptions{false, options.rotation}, {}};
    const float d = options.virtual_vertex_distance;
    const Vec4 probes[3] = {Vec4(d, 0, 0, 1), Vec4(0, d, 0, 1), Vec4(0, 0, d, 1)};
    for (uint32_t i = 0; i < samples; ++i) {
        const float u = i % 2 == 0 ? reference.positions[i / 2]
                                   : 0.5f * (reference.positions[i / 2] + reference.positions[i / 2 + 1]);
        const float time = reference.first_key_time + u / reference.sample_rate;
        Result r = sampleKeys(&ref, time, ref_local.data(), joints);
        if (ok(r)) r = candidate.sample(candidate.user, time, cand_local.data(), joints);
        if (!ok(r)) return fail(log, r, "motion error: sampling at %g s failed", static_cast<double>(time));
        localToModel(skeleton, ref_local.data(), ref_model.data());
        localToModel(skeleton, cand_local.data(), cand_model.data());
        for (uint32_t j = 0; j < joints; ++j) {
            float worst = 0.0f;
            for (const Vec4& p : probes)
                worst = std::max(worst, glm::length(Vec3(ref_model[j] * p) - Vec3(cand_model[j] * p)));
            errors.push_back(worst);
        }
    }
    double sum = 0.0;
    float worst = 0.0f;
    for (float e : errors) {
        sum += e;
        worst = std::max(worst, e);
    }
    MotionError result;
    result.samples = samples;
    result.max_error = worst;
    result.mean_error = errors.empty() ? 0.0f : static_cast<float>(sum / static_cast<double>(errors.size()));
    if (!errors.empty()) {
        const size_t rank = static_cast<size_t>(0.99 * static_cast<double>(errors.size() - 1));
        std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank), errors.end());
        result.p99_error = errors[rank];
    }
    out = result;
    return Result::Ok;
}

Result measureMotionError(const Skeleton& skeleton, const MotionKeys& reference, const MotionKeys& candidate,
                          const MotionErrorOptions& options, const Logger& log, MotionError& out) {
    if (candidate.joint_count != reference.joint_count || candidate.keyCount() == 0 ||
        candidate.sample_rate != reference.sample_rate || candidate.first_key_time != reference.first_key_time)
        return fail(log, Result::InvalidArgument, "motion error: the candidate level is not a level of the reference clip");
    KeysSource cand{&candidate, MotionSampleOptions{false, options.rotation}, {}};
    return measurePoseError(skeleton, reference, PoseSource{sampleKeys, &cand}, options, log, out);
}

}  // namespace mlod
