// Deformation-sensitive quadrics (Mohr & Gleicher 2003): per welded vertex and per sampled
// pose, the area-weighted plane quadrics of its incident triangles in that skinned pose.
// The cost of merging vertices into a new one is the sum, over poses, of their summed
// quadric evaluated at the new vertex's own skinned position (its Power-Skinned weights).
// Internal to the mesh module (the collapse builder's PoseQuadric cost).
#pragma once
#include <cstdint>
#include <vector>

#include "mlod/core/model.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"

namespace mlod {

// The poses the mesh build samples: the bind pose (identity palette: positions as stored),
// then `pose_samples` poses spread over every clip of the asset (none when it has no clip).
// Writes pose-major skinning palettes, skeleton.jointCount() matrices per pose.
void samplePosePalettes(const Asset& asset, uint32_t pose_samples, Array<Mat4>& out_palettes);

class PoseQuadrics {
public:
    // Accumulates the quadrics of the welded source vertices in every pose of `palettes`
    // (samplePosePalettes: pose-major, pose 0 the bind pose). Room is reserved for
    // `node_capacity` vertices (source welded + new).
    void init(const Asset& asset, const BindGraphMesh& bgm, const Array<Mat4>& palettes, uint32_t node_capacity);

    uint32_t poseCount() const noexcept { return pose_count_; }
    // Quadric of new node `node` = the sum of the `n` merged nodes' quadrics.
    void addMergedNode(uint32_t node, const uint32_t* merged, uint32_t n);
    // A half-edge collapse: `into` keeps its place and takes `from`'s quadric.
    void absorb(uint32_t into, uint32_t from);
    // Summed quadric of the `n` nodes over every pose, at the position that `bind_position`
    // with these influences takes in each pose.
    double mergeCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position, const uint16_t* joints,
                     const float* weights) const noexcept;
    // Bind-space minimizer of the nodes' summed bind-pose quadric; false when it is ill-conditioned.
    bool bindOptimum(const uint32_t* nodes, uint32_t n, Vec3* out) const noexcept;
    // Area around `node` in the bind pose (normalized units: the model's diagonal is 1).
    float bindArea(uint32_t node) const noexcept {
        const float* q = quadric(node, 0);
        return q[0] + q[3] + q[5];  // trace of sum(area * n n^T) = sum(area)
    }

private:
    static constexpr uint32_t kTerms = 10;  // a11 a12 a13 a22 a23 a33 b1 b2 b3 c
    float* quadric(uint32_t node, uint32_t pose) noexcept {
        return &quadrics_[(static_cast<size_t>(node) * pose_count_ + pose) * kTerms];
    }
    const float* quadric(uint32_t node, uint32_t pose) const noexcept {
        return &quadrics_[(static_cast<size_t>(node) * pose_count_ + pose) * kTerms];
    }
    uint32_t pose_count_ = 0;
    uint32_t joint_count_ = 0;
    Vec3 center_{0.0f};
    float inv_scale_ = 1.0f;
    const Mat4* palettes_ = nullptr;  // pose-major, joint_count_ each; pose 0 is the bind pose
    std::vector<float> quadrics_;
};

}  // namespace mlod
