#include "mlod/motion/motion_level_error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "mlod/core/level_error_sampling.hpp"
#include "mlod/core/pose.hpp"

namespace mlod {

namespace {

// One level's velocity-change profile (core/drift_profile.hpp) from its skinned samples in time
// order: the chord velocities of each step, and at each sample the largest change from the
// step before (0 before the first step and after the last: the pose holds there).
struct ChordJumps {
    ChordJumps(uint32_t n, float start, float end, MemoryResource* r) : previous(n, r), chord(n, r), bend(start, end) {}
    void add(const Vec3* positions, float t) {
        const uint32_t n = static_cast<uint32_t>(chord.size());
        if (samples > 0 && t > previous_time) {
            const float inv = 1.0f / (t - previous_time);
            double jump = 0.0;
            for (uint32_t i = 0; i < n; ++i) {
                const Vec3 c = (positions[i] - previous[i]) * inv;
                jump = std::max(jump, static_cast<double>(glm::length(c - (samples > 1 ? chord[i] : Vec3(0.0f)))));
                chord[i] = c;
            }
            bend.addJump(previous_time, previous_time, jump);
            ++samples;
        } else if (samples == 0) {
            samples = 1;
        }
        std::copy(positions, positions + n, previous.data());
        previous_time = t;
    }
    void finish(float* out_prefix) {
        if (samples > 1) {  // the last chords stop at the last key
            double jump = 0.0;
            for (const Vec3& c : chord) jump = std::max(jump, static_cast<double>(glm::length(c)));
            bend.addJump(previous_time, previous_time, jump);
        }
        bend.finish(out_prefix);
    }
    Array<Vec3> previous, chord;
    VelocityChangeProfileBuilder bend;
    float previous_time = 0.0f;
    uint32_t samples = 0;
};

}  // namespace

Result measureMotionKeyErrors(const Asset& asset, uint32_t clip, const MotionKeys* levels, uint32_t count,
                              RotationBlend rotation, const Logger& log, LevelError* out_errors,
                              float* out_vertex_speed, float* out_drift_prefix, float* out_velocity_change_prefix) {
    const uint32_t joints = asset.skeleton.jointCount();
    const bool mesh = asset.hasMesh();
    const uint32_t points = mesh ? asset.mesh.vertexCount() : joints;
    if (clip >= asset.clips.size())
        return fail(log, Result::InvalidArgument, "motion level error: clip %u out of range (%zu clips)", clip,
                    asset.clips.size());
    const Clip& source = asset.clips[clip];
    if (count == 0 || !levels || !out_errors)
        return fail(log, Result::InvalidArgument, "motion level error: no levels to measure");
    for (uint32_t l = 0; l < count; ++l)
        if (levels[l].joint_count != joints || levels[l].keyCount() == 0)
            return fail(log, Result::InvalidArgument, "motion level error: level %u is not clip %u's", l, clip);
    if (levels[0].keyCount() != source.key_count)
        return fail(log, Result::InvalidArgument, "motion level error: level 0 is not the full clip %u", clip);
    MemoryResource* r = asset.resource;
    Array<Transform> locals(joints, r);
    Array<Mat4> model(joints, r), palette(joints, r);
    Array<Vec3> reference(points, r), previous(points, r), candidate(points, r);
    Array<LevelErrorSum> sums(count, r);
    VertexSpeed speed;
    DriftProfileBuilder drift(source.key_count ? source.keyTime(0) : 0.0f,
                              source.key_count ? source.keyTime(source.key_count - 1) : 0.0f);
    // Per level, its own velocity changes (a coarse level's keys turn its path more sharply).
    Array<ChordJumps> bends(r);
    if (out_velocity_change_prefix) {
        bends.reserve(count);
        for (uint32_t l = 0; l < count; ++l) bends.emplace_back(points, drift.start, drift.end, r);
    }
    MotionSampleOptions sample;
    sample.loop = false;
    sample.rotation = rotation;
    auto poseAt = [&](const MotionKeys& keys, float time, Vec3* positions) {
        const Result res = sampleMotion(keys, time, sample, nullptr, locals.data(), joints, log);
        if (!ok(res)) return res;
        localToModel(asset.skeleton, locals.data(), model.data());
        if (mesh) {
            skinningPalette(asset.skeleton, model.data(), palette.data());
            skinMesh(asset.mesh, palette.data(), positions, nullptr);
        } else {
            for (uint32_t j = 0; j < joints; ++j) positions[j] = Vec3(model[j][3]);
        }
        return Result::Ok;
    };
    const uint32_t samples = levelErrorSampleCount(source);
    float previous_time = 0.0f;
    for (uint32_t s = 0; s < samples; ++s) {
        const float t = levelErrorSampleTime(source, s);
        Result res = Result::Ok;
        // The velocity-change profiles take sub-steps at most half a bin long: a path that curves
        // between two samples (a slerp over a long key interval) turns at the sub-samples too, not
        // only at the samples. At most 2 * kDriftBins + 1 sub-steps per clip beyond the samples.
        if (!bends.empty() && s > 0 && drift.end > drift.start) {
            const double half_bin = 0.5 * (drift.end - drift.start) / kDriftBins;
            const uint32_t sub = static_cast<uint32_t>(std::max(1.0, std::ceil((t - previous_time) / half_bin)));
            for (uint32_t j = 1; j < sub; ++j) {
                const float ts = previous_time + (t - previous_time) * static_cast<float>(j) / static_cast<float>(sub);
                for (uint32_t l = 0; l < count; ++l) {
                    res = poseAt(levels[l], ts, candidate.data());
                    if (!ok(res)) return res;
                    bends[l].add(candidate.data(), ts);
                }
            }
        }
        res = poseAt(levels[0], t, reference.data());
        if (!ok(res)) return res;
        if (s > 0) drift.addStep(previous_time, t, speed.add(previous.data(), previous_time, reference.data(), t, points));
        if (!bends.empty()) bends[0].add(reference.data(), t);
        for (uint32_t l = 1; l < count; ++l) {
            res = poseAt(levels[l], t, candidate.data());
            if (!ok(res)) return res;
            sums[l].add(reference.data(), candidate.data(), points);
            if (!bends.empty()) bends[l].add(candidate.data(), t);
        }
        std::swap(previous, reference);
        previous_time = t;
    }
    for (uint32_t l = 0; l < count; ++l) out_errors[l] = sums[l].result();
    if (out_vertex_speed) *out_vertex_speed = static_cast<float>(speed.max_per_second);
    if (out_drift_prefix) drift.finish(out_drift_prefix);
    for (uint32_t l = 0; l < bends.size(); ++l) bends[l].finish(out_velocity_change_prefix + size_t{l} * kDriftProfileSize);
    return Result::Ok;
}

Result measureMotionLevelErrors(const Asset& asset, uint32_t clip, const ClipMotionLod& lod, RotationBlend rotation,
                                const Logger& log, MotionLevelErrors& out) {
    if (clip < asset.clips.size() && lod.tree.key_count != asset.clips[clip].key_count)
        return fail(log, Result::InvalidArgument, "motion level error: the motion LoD is not clip %u's", clip);
    out.levels.assign(lod.levels.size(), LevelError{});
    out.velocity_change.assign(lod.levels.size() * kDriftProfileSize, 0.0f);
    return measureMotionKeyErrors(asset, clip, lod.levels.data(), static_cast<uint32_t>(lod.levels.size()), rotation,
                                  log, out.levels.data(), &out.vertex_speed, out.drift_prefix,
                                  out.velocity_change.data());
}

}  // namespace mlod
