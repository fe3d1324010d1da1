#include "mlod/skeleton/labeling.hpp"

namespace mlod {

const char* jointLabelName(JointLabel label) noexcept {
    switch (label) {
        case JointLabel::Root: return "root";
        case JointLabel::EndEffector: return "end_effector";
        case JointLabel::Major: return "major";
        case JointLabel::Extreme: return "extreme";
        case JointLabel::Minor: return "minor";
    }
    return "unknown";
}

void computeSkeletonStats(const Skeleton& skeleton, SkeletonStats& out) {
    const uint32_t n = skeleton.jointCount();
    out.depth.assign(n, 0);
    out.children.assign(n, 0);
    out.neighbors.assign(n, 0);
    out.max_depth = 0;
    uint64_t depth_sum = 0, neighbor_sum = 0;
    for (uint32_t j = 0; j < n; ++j) {
        const int32_t p = skeleton.parents[j];
        if (p == kNoParent) continue;
        out.depth[j] = out.depth[p] + 1;  // parents come first
        ++out.children[p];
    }
    for (uint32_t j = 0; j < n; ++j) {
        out.neighbors[j] = out.children[j] + (skeleton.parents[j] == kNoParent ? 0u : 1u);
        if (out.depth[j] > out.max_depth) out.max_depth = out.depth[j];
        depth_sum += out.depth[j];
        neighbor_sum += out.neighbors[j];
    }
    out.avg_depth = n ? static_cast<float>(static_cast<double>(depth_sum) / n) : 0.0f;
    out.avg_neighbors = n ? static_cast<float>(static_cast<double>(neighbor_sum) / n) : 0.0f;
}

void labelJoints(const SkeletonStats& stats, JointLabel* out_labels) noexcept {
    const uint32_t n = static_cast<uint32_t>(stats.depth.size());
    const float hub_neighbors = 1.9f * stats.avg_neighbors;
    for (uint32_t j = 0; j < n; ++j) {
        const float depth = static_cast<float>(stats.depth[j]);
        const bool hub = static_cast<float>(stats.neighbors[j]) > hub_neighbors;
        JointLabel label = JointLabel::Minor;
        if (stats.depth[j] == 0) label = JointLabel::Root;
        else if (stats.children[j] == 0) label = JointLabel::EndEffector;
        else if (hub && depth < stats.avg_depth) label = JointLabel::Major;
        else if (hub && depth > stats.avg_depth) label = JointLabel::Extreme;
        out_labels[j] = label;
    }
}

}  // namespace mlod
