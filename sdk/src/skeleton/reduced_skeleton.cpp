#include "mlod/skeleton/reduced_skeleton.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {
namespace {

// Whether a removed joint's constant F_R * invBind(R) is its kept ancestor's invBind(A) to
// float precision (relative to the matrix's largest entry): then the two palette entries
// are one and merging R's weights onto A is exact.
bool sameMatrix(const Mat4& a, const Mat4& b) noexcept {
    float largest = 1.0f, diff = 0.0f;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            largest = std::max(largest, std::fabs(b[c][r]));
            diff = std::max(diff, std::fabs(a[c][r] - b[c][r]));
        }
    return diff <= 1e-5f * largest;
}

}  // namespace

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
    merge.assign(joints, 0);
    fold_matrix.assign(joints, Mat4(1.0f));
    fold_trs.assign(joints, Transform{});
    fold_similar.assign(joints, 1);
    removed_bind.assign(joints, Mat4(1.0f));
    resizeGroups();
}

void ReducedSkeleton::resizeGroups() {
    slot_compact.assign(joint_count, 0);
    slot_joint.assign(joint_count, 0);
    slot_parent.assign(joint_count, kNoParent);
    slot_depth.assign(joint_count, 0);
    kept_group.assign((static_cast<size_t>(joint_count) + 3) / 4, kGroupRoot);
}

void ReducedSkeleton::planGroups() noexcept {
    // A counting sort by depth, stable (compact index within a depth), O(kept): slot_parent
    // holds the counts until the slots are placed.
    uint16_t* const depth = slot_depth.data();
    int32_t* const first = slot_parent.data();
    uint32_t deepest = 0;
    for (uint32_t k = 0; k < kept_count; ++k) {  // parents come first in compact order
        const int32_t p = kept_parent[k];
        depth[k] = p == kNoParent ? 0 : static_cast<uint16_t>(depth[p] + 1);
        deepest = std::max<uint32_t>(deepest, depth[k]);
    }
    std::fill(first, first + deepest + 1, 0);  // depth < kept_count <= joint_count
    for (uint32_t k = 0; k < kept_count; ++k) ++first[depth[k]];
    for (uint32_t d = 0, at = 0; d <= deepest; ++d) {
        const int32_t n = first[d];
        first[d] = static_cast<int32_t>(at);
        at += static_cast<uint32_t>(n);
    }
    for (uint32_t k = 0; k < kept_count; ++k) slot_compact[first[depth[k]]++] = static_cast<uint16_t>(k);
    for (uint32_t s = 0; s < kept_count; ++s) {
        slot_joint[s] = kept[slot_compact[s]];
        slot_parent[s] = kept_parent[slot_compact[s]];
    }
    for (uint32_t s0 = 0; s0 < kept_count; s0 += 4) {
        uint8_t kind = kept_count - s0 < 4 ? kGroupRoot : kGroupPlain;  // a short last group takes the tested path
        for (uint32_t s = s0; s < s0 + 4 && s < kept_count; ++s) {
            if (kept_fold[slot_compact[s]] >= 0) kind = kGroupFold;
            else if (slot_parent[s] == kNoParent && kind == kGroupPlain) kind = kGroupRoot;
        }
        kept_group[s0 / 4] = kind;
    }
}

void extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, const HeldPose& held, uint32_t level,
                            ReducedSkeleton& out) noexcept {
    const uint32_t n = graph.jointCount();
    const uint32_t removed_count = order.removedCount(level);
    const uint32_t* rank = order.dropRanks();
    const int32_t* parents = graph.parents();
    uint16_t* remap = out.remap.data();
    uint16_t* compact = out.compact.data();
    uint32_t kept_count = 0, gone = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = parents[j];
        if (rank[j] >= removed_count) {  // kNever for joints that stay
            remap[j] = static_cast<uint16_t>(j);
            compact[j] = static_cast<uint16_t>(kept_count);
            out.merge[j] = static_cast<uint16_t>(j);
            out.kept[kept_count] = static_cast<uint16_t>(j);
            if (p == kNoParent) {
                out.kept_parent[kept_count] = kNoParent;
                out.kept_fold[kept_count] = -1;
            } else {
                out.kept_parent[kept_count] = compact[remap[p]];  // nearest kept ancestor (parents come first)
                out.kept_fold[kept_count] = remap[p] == p ? -1 : p;
            }
            ++kept_count;
            continue;
        }
        // Removed (never a root): F_j = F_p * H_j, or H_j when the parent is kept.
        remap[j] = remap[p];
        compact[j] = compact[p];
        out.removed[gone++] = static_cast<uint16_t>(j);
        if (remap[p] == p) {
            out.fold_matrix[j] = held.matrix[j];
            out.fold_trs[j] = held.trs[j];
            out.fold_similar[j] = held.similar[j];
        } else {
            out.fold_matrix[j] = out.fold_matrix[p] * held.matrix[j];
            out.fold_similar[j] = out.fold_similar[p] && held.similar[j];
            if (out.fold_similar[j]) {  // (T_p R_p s_p) (T_j R_j s_j) = (T_p + s_p R_p T_j) (R_p R_j) (s_p s_j)
                const Transform& a = out.fold_trs[p];
                const Transform& b = held.trs[j];
                Transform& c = out.fold_trs[j];
                c.translation = a.translation + a.scale.x * (a.rotation * b.translation);
                c.rotation = glm::normalize(a.rotation * b.rotation);
                c.scale = Vec3(a.scale.x * b.scale.x);
            }
        }
        out.removed_bind[j] = out.fold_matrix[j] * graph.inverseBind(j);
        const uint32_t a = remap[j];
        // A hold that varies between windows (Curve) never merges, nor anything held under a joint
        // that does not merge (by induction its fold may vary): the merge then holds in every window.
        const bool may_merge = !held.varies || (!held.varies[j] && (remap[p] == p || out.merge[p] != p));
        out.merge[j] = static_cast<uint16_t>(may_merge && sameMatrix(out.removed_bind[j], graph.inverseBind(a)) ? a : j);
    }
    out.kept_count = kept_count;
    out.level = level;
    out.planGroups();
}

Result extractReducedSkeleton(const SkeletalGraph& graph, const DropOrder& order, const HeldPose& held,
                              float threshold, ReducedSkeleton& out, const Logger& log) noexcept {
    if (!(threshold >= 0.0f && threshold <= 1.0f))  // also rejects NaN
        return fail(log, Result::InvalidArgument, "skeleton threshold %g is outside [0, 1]",
                    static_cast<double>(threshold));
    if (out.joint_count != graph.jointCount() || out.remap.size() != graph.jointCount())
        return fail(log, Result::InvalidArgument,
                    "reduced skeleton storage is sized for %u joints, the skeleton has %u (call resize)",
                    out.joint_count, graph.jointCount());
    extractReducedSkeleton(graph, order, held, order.levelFor(threshold), out);
    return Result::Ok;
}

}  // namespace mlod
