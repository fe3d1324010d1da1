#include "mlod/motion/track_keys.hpp"

#include "motion/frame_distance.hpp"
#include "motion/interpolate.hpp"
#include "motion/key_reduction.hpp"
#include "motion/timeline.hpp"

namespace mlod {

Result buildTrackKeyTree(const Skeleton& skeleton, const Clip& clip, const MotionTreeOptions& options,
                         const Logger& log, TrackKeyTree& out) {
    const uint32_t joints = skeleton.jointCount();
    if (clip.key_count == 0 || clip.keys.size() != static_cast<size_t>(clip.key_count) * joints)
        return fail(log, Result::InvalidArgument, "track keys of clip '%s': the clip has no keys or does not match %u joints",
                    clip.name.c_str(), joints);
    const Result checked = motion_detail::validateMergeOptions(options, clip, "track keys", log);
    if (!ok(checked)) return checked;
    MemoryResource* r = out.removal_key.get_allocator().resource();
    motion_detail::FrameDistance distance(r);
    const Result built = distance.build(skeleton, clip, log);
    if (!ok(built)) return built;
    if (options.cost == MergeCost::ModelSpace)
        distance.buildLocalPoints(skeleton, clip, motion_detail::mergePointDistance(options, skeleton));
    Array<motion_detail::Removal> removals(r);
    motion_detail::reduceKeys(distance, true, options.cost, r, removals);
    out.key_count = clip.key_count;
    out.joint_count = joints;
    out.removal_joint.resize(removals.size());
    out.removal_key.resize(removals.size());
    out.removal_cost.resize(removals.size());
    for (size_t s = 0; s < removals.size(); ++s) {
        out.removal_joint[s] = removals[s].track;
        out.removal_key[s] = removals[s].key;
        out.removal_cost[s] = removals[s].cost;
    }
    return Result::Ok;
}

Result buildTrackKeys(const TrackKeyTree& tree, const Clip& clip, uint32_t removals, const Logger& log,
                      TrackKeys& out) {
    const uint32_t n = tree.key_count, joints = tree.joint_count;
    if (n != clip.key_count || clip.keys.size() != static_cast<size_t>(n) * joints)
        return fail(log, Result::InvalidArgument, "track keys of clip '%s': the clip is not the one the tree was built from",
                    clip.name.c_str());
    if (removals > tree.removalCount())
        return fail(log, Result::InvalidArgument, "track keys of clip '%s': %u removals is out of range (0..%u)",
                    clip.name.c_str(), removals, tree.removalCount());
    Array<uint8_t> removed(static_cast<size_t>(n) * joints, 0, out.positions.get_allocator().resource());
    for (uint32_t s = 0; s < removals; ++s)
        removed[static_cast<size_t>(tree.removal_joint[s]) * n + tree.removal_key[s]] = 1;
    out.joint_count = joints;
    out.first_key_time = clip.first_key_time;
    out.sample_rate = clip.sample_rate;
    out.duration = clip.duration;
    out.track_begin.assign(joints + 1, 0);
    out.positions.clear();
    out.keys.clear();
    out.positions.reserve(static_cast<size_t>(n) * joints - removals);
    out.keys.reserve(static_cast<size_t>(n) * joints - removals);
    for (uint32_t j = 0; j < joints; ++j) {
        out.track_begin[j] = static_cast<uint32_t>(out.positions.size());
        for (uint32_t k = 0; k < n; ++k) {
            if (removed[static_cast<size_t>(j) * n + k]) continue;
            out.positions.push_back(static_cast<float>(k));
            out.keys.push_back(clip.key(k, j, joints));
        }
    }
    out.track_begin[joints] = static_cast<uint32_t>(out.positions.size());
    return Result::Ok;
}

Result sampleTrackKeys(const TrackKeys& keys, float time, const MotionSampleOptions& options, uint32_t* cursors,
                       Transform* out, uint32_t out_count, const Logger& log) noexcept {
    if (!isFinite(time)) return fail(log, Result::InvalidArgument, "track sample: time %f is not a finite number", time);
    const uint32_t joints = keys.joint_count;
    if (keys.track_begin.size() != joints + 1 || keys.positions.empty())
        return fail(log, Result::InvalidArgument, "track sample: the keys are empty");
    if (!out || out_count < joints)
        return fail(log, Result::InvalidArgument, "track sample: output holds %u transforms, the keys have %u joints",
                    out ? out_count : 0u, joints);
    const float u = motion_detail::keyPosition(time, keys.first_key_time, keys.sample_rate, keys.duration, options.loop);
    const bool nlerp = options.rotation == RotationBlend::Nlerp;
    for (uint32_t j = 0; j < joints; ++j) {
        const uint32_t begin = keys.track_begin[j];
        const uint32_t count = keys.track_begin[j + 1] - begin;
        const float* pos = keys.positions.data() + begin;
        const Transform* key = keys.keys.data() + begin;
        uint32_t local_hint = 0;
        uint32_t& hint = cursors ? cursors[j] : local_hint;
        switch (motion_detail::findSegment(pos, count, u, hint)) {
            case motion_detail::SegmentKind::First: out[j] = key[0]; continue;
            case motion_detail::SegmentKind::Last: out[j] = key[count - 1]; continue;
            case motion_detail::SegmentKind::Between: break;
        }
        const float f = (u - pos[hint]) / (pos[hint + 1] - pos[hint]);
        if (f == 0.0f) out[j] = key[hint];
        else motion_detail::blendOne(key[hint], key[hint + 1], f, nlerp, out[j]);
    }
    return Result::Ok;
}

}  // namespace mlod
