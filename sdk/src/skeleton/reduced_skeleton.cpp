#include "mlod/skeleton/reduced_skeleton.hpp"

namespace mlod {

void ReducedSkeleton::resize(uint32_t joints) {
    joint_count = joints;
    kept_count = 0;
    level = 0;
    kept.assign(joints, 0);
    kept_parent.assign(joints, kNoParent);
    kept_fold.assign(joints, -1);
    removed.assign(joints, 0);
    remap.assign(joints, 0);
    compact.assign(joints, 0);
}

void extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, uint32_t level,
                            ReducedSkeleton& out) noexcept {
    const uint32_t n = graph.jointCount();
    const uint32_t removed_count = order.removedCount(level);
    const uint32_t* rank = order.dropRanks();
    const int32_t* parents = graph.parents();
    const uint32_t* depth = graph.stats().depth.data();
    uint16_t* remap = out.remap.data();
    uint16_t* compact = out.compact.data();
    uint32_t kept_count = 0, gone = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = parents[j];
        if (rank[j] >= removed_count) {  // kNever for non-MINOR joints
            remap[j] = static_cast<uint16_t>(j);
            compact[j] = static_cast<uint16_t>(kept_count);
            out.kept[kept_count] = static_cast<uint16_t>(j);
            if (p == kNoParent) {
                out.kept_parent[kept_count] = kNoParent;
                out.kept_fold[kept_count] = -1;
            } else {
                const uint32_t a = remap[p];  // nearest kept ancestor (parents come first)
                const uint32_t hops = depth[j] - depth[a];
                out.kept_parent[kept_count] = compact[a];
                out.kept_fold[kept_count] = hops == 1 ? -1 : static_cast<int32_t>(graph.edgeIndex(j, hops));
            }
            ++kept_count;
        } else {  // removed joints are MINOR, never roots
            remap[j] = remap[p];
            compact[j] = compact[p];
            out.removed[gone++] = static_cast<uint16_t>(j);
        }
    }
    out.kept_count = kept_count;
    out.level = level;
}

Result extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, float threshold,
                              ReducedSkeleton& out, const Logger& log) noexcept {
    if (!(threshold >= 0.0f && threshold <= 1.0f))  // also rejects NaN
        return fail(log, Result::InvalidArgument, "skeleton threshold %g is outside [0, 1]",
                    static_cast<double>(threshold));
    if (out.joint_count != graph.jointCount() || out.remap.size() != graph.jointCount())
        return fail(log, Result::InvalidArgument,
                    "reduced skeleton storage is sized for %u joints, the skeleton has %u (call resize)",
                    out.joint_count, graph.jointCount());
    extractReducedSkeleton(graph, order, order.levelFor(threshold), out);
    return Result::Ok;
}

}  // namespace mlod
