#include "mlod/motion/motion_tree.hpp"

#include "motion/frame_distance.hpp"
#include "motion/key_reduction.hpp"

namespace mlod {

Result buildMotionTree(const Skeleton& skeleton, const Clip& clip, const MotionTreeOptions& options,
                       const Logger& log, MotionTree& out) {
    const uint32_t joints = skeleton.jointCount();
    if (clip.key_count == 0)
        return fail(log, Result::InvalidArgument, "motion tree of clip '%s': the clip has no keys", clip.name.c_str());
    if (clip.keys.size() != static_cast<size_t>(clip.key_count) * joints)
        return fail(log, Result::InvalidArgument, "motion tree of clip '%s': %zu keys do not match %u keys x %u joints",
                    clip.name.c_str(), clip.keys.size(), clip.key_count, joints);
    const Result checked = motion_detail::validateMergeOptions(options, clip, "motion tree", log);
    if (!ok(checked)) return checked;
    MemoryResource* r = out.removal_order.get_allocator().resource();
    motion_detail::FrameDistance distance(r);
    const Result built = distance.build(skeleton, clip, log);
    if (!ok(built)) return built;
    if (options.cost == MergeCost::ModelSpace)
        distance.buildModelPoints(skeleton, clip, motion_detail::mergePointDistance(options, skeleton));
    Array<motion_detail::Removal> removals(r);
    motion_detail::reduceKeys(distance, false, options.cost, r, removals);

    out.key_count = clip.key_count;
    out.joint_count = joints;
    out.removal_order.resize(removals.size());
    out.removal_cost.resize(removals.size());
    out.removed_at.assign(clip.key_count, kKeyNeverRemoved);
    for (size_t s = 0; s < removals.size(); ++s) {
        out.removal_order[s] = removals[s].key;
        out.removal_cost[s] = removals[s].cost;
        out.removed_at[removals[s].key] = static_cast<uint32_t>(s) + 1u;
    }
    return Result::Ok;
}

}  // namespace mlod
