// Deformation-sensitive quadrics (Mohr & Gleicher 2003): per welded vertex and per sampled
// pose, the area-weighted plane quadrics of its incident triangles in that skinned pose.
// The cost of merging vertices into a new one is the sum, over poses, of their summed
// quadric evaluated at the new vertex's own skinned position (its Power-Skinned weights).
// Internal to the mesh module (the collapse builder's PoseQuadric cost).
//
// Layout for speed (the build evaluates tens of thousands of candidates): the sampled poses
// (all but the bind pose) sit side by side in blocks of kLanes, structure of arrays, so one
// candidate is costed in every pose of a block at once (pose_quadric_lanes.hpp); every
// vertex's skinned position in those poses is kept once (a half-edge collapse lands on an
// existing vertex: no skinning per candidate). Each pose's cost is evaluated in double and
// added in pose order, exactly as one pose at a time would: the same bits on every run and
// at any vector width.
#pragma once
#include <cstdint>
#include <vector>

#include "mesh/pose_quadric_lanes.hpp"
#include "mlod/core/model.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"

namespace mlod {

// The poses the mesh build samples: the bind pose (the skeleton's, skinned; the quadrics
// read pose 0 as the stored bind shape),
// then `pose_samples` poses spread over every clip of the asset (none when it has no clip).
// Writes pose-major skinning palettes, skeleton.jointCount() matrices per pose.
void samplePosePalettes(const Asset& asset, uint32_t pose_samples, Array<Mat4>& out_palettes);

class PoseQuadrics {
public:
    static constexpr uint32_t kLanes = kPoseLanes;

    // Accumulates the quadrics of the welded source vertices in every pose of `palettes`
    // (samplePosePalettes: pose-major, pose 0 the bind pose) and skins every source vertex
    // once per pose. Room is reserved for `node_capacity` nodes (source welded + new) and
    // `vertex_capacity` vertices.
    void init(const Asset& asset, const BindGraphMesh& bgm, const Array<Mat4>& palettes, uint32_t node_capacity,
              size_t vertex_capacity);

    uint32_t poseCount() const noexcept { return pose_count_; }
    // Quadric of new node `node` = the sum of the `n` merged nodes' quadrics.
    void addMergedNode(uint32_t node, const uint32_t* merged, uint32_t n);
    // A half-edge collapse: `into` keeps its place and takes `from`'s quadric.
    void absorb(uint32_t into, uint32_t from);
    // The next vertex (ids follow the mesh's: call once per vertex added, in order): its
    // skinned position in every pose, for later half-edge costs onto it.
    void addVertex(const Vec3& bind_position, const uint16_t* joints, const float* weights);
    // Summed quadric of the `n` nodes over every pose, at the position that `bind_position`
    // with these influences takes in each pose.
    float mergeCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position, const uint16_t* joints,
                    const float* weights) const noexcept;

    // The ways to merge one pair of nodes (a half-edge either way, a full-edge at a spot)
    // share its summed quadric: sumPair(a, b) adds the two once, the pair* calls read it.
    // Each gives the same bits as the per-candidate call (IEEE addition commutes).
    void sumPair(uint32_t a, uint32_t b) noexcept;
    // mergeCost of the pair at `vertex` (bind position `bind_position`), a vertex of either
    // node (a half-edge onto it), from the vertex's kept skinned positions.
    float pairCostAt(uint32_t vertex, const Vec3& bind_position) const noexcept;
    // The pair's quadric at the midpoint of vertices va and vb in every pose (bind position
    // `bind_position`, each sampled pose's position the mean of the two kept skinned ones):
    // a full-edge collapse's cost estimated without its blended influences or skinning.
    // `bind_cost` (optional): the bind pose's part alone (pairBindCostAt's value).
    float pairCostBetween(uint32_t va, uint32_t vb, const Vec3& bind_position, float* bind_cost) const noexcept;
    // The pair's bind-pose quadric alone at `bind_position`.
    float pairBindCostAt(const Vec3& bind_position) const noexcept { return static_cast<float>(pairBindCost(bind_position)); }
    // mergeCost of the pair at a new vertex with these influences.
    float pairCost(const Vec3& bind_position, const uint16_t* joints, const float* weights) const noexcept;
    // Bind-space minimizer of the pair's summed bind-pose quadric, pulled slightly towards
    // `around` (decisive only along directions the planes leave free); false without planes.
    bool pairOptimum(const Vec3& around, Vec3* out) const noexcept;
    // Model-space point in the quadrics' normalized coordinates (the model's diagonal is 1).
    Vec3 normalized(const Vec3& model) const noexcept { return (model - center_) * inv_scale_; }
    // Normalized position of source vertex `vertex` (model-space bind position `bind_position`)
    // in `pose`: the bind pose as stored, a sampled pose from the kept lane skinning (init).
    Vec3 sourcePosition(uint32_t vertex, const Vec3& bind_position, uint32_t pose) const noexcept;
    // Normalized positions of a point with these influences in every pose (poseCount() of them):
    // the bind pose as given, the sampled ones skinned as addVertex() skins them.
    void skinPoses(const Vec3& bind_position, const uint16_t* joints, const float* weights, Vec3* out) const noexcept;
    // Adds weight x the plane n.x + d = 0 (normalized coordinates, n unit) to `node` in `pose`
    // (the bind pose's terms, or its lane of a block: pose - 1 = block x kLanes + lane).
    void addPlane(uint32_t node, uint32_t pose, const Vec3& n, float d, float weight) noexcept;
    // Area around `node` in the bind pose (normalized units: the model's diagonal is 1).
    float bindArea(uint32_t node) const noexcept {
        const float* q = bind(node);
        return q[0] + q[3] + q[5];  // trace of sum(area * n n^T) = sum(area)
    }

private:
    static constexpr uint32_t kTerms = 10;      // a11 a12 a13 a22 a23 a33 b1 b2 b3 c
    static constexpr uint32_t kBindStride = 16; // the bind pose's terms, padded: blocks start on 64 bytes
    static constexpr uint32_t kBlockFloats = kTerms * kLanes;
    // Per node: the bind pose's kTerms (padded to kBindStride), then per block kTerms x kLanes.
    float* bind(uint32_t node) noexcept { return &quadrics_[static_cast<size_t>(node) * node_stride_]; }
    const float* bind(uint32_t node) const noexcept { return &quadrics_[static_cast<size_t>(node) * node_stride_]; }
    const float* block(uint32_t node, uint32_t b) const noexcept { return bind(node) + kBindStride + b * kBlockFloats; }
    float* block(uint32_t node, uint32_t b) noexcept { return bind(node) + kBindStride + b * kBlockFloats; }
    // Normalized skinned positions of `bind_position` in the sampled poses of block b: (x, y, z) x kLanes.
    void skinBlock(const Vec3& bind_position, const uint16_t* joints, const float* weights, uint32_t b,
                   float* out) const noexcept;
    double bindCost(const uint32_t* nodes, uint32_t n, const Vec3& bind_position) const noexcept;
    double pairBindCost(const Vec3& bind_position) const noexcept;
    double addLanes(double total, uint32_t b, const double* cost) const noexcept;

    const PoseLaneKernels* kernels_ = nullptr;
    uint32_t pose_count_ = 0;
    uint32_t blocks_ = 0;       // ceil((pose_count_ - 1) / kLanes); padded lanes have zero quadrics
    uint32_t node_stride_ = kBindStride;
    uint32_t joint_count_ = 0;
    Vec3 center_{0.0f};
    float inv_scale_ = 1.0f;
    // Per joint, per block: rows 0-2 of the skinning matrix (column-major m[c][r] at [r * 4 + c]) x kLanes.
    std::vector<float> lane_palettes_;
    std::vector<float> quadrics_;
    std::vector<float> vertex_lanes_;  // per vertex: blocks_ x 3 x kLanes (skinBlock)
    double pair_bind_[kTerms] = {};    // sumPair: the bind pose's terms
    std::vector<double> pair_lanes_;   // sumPair: blocks_ x kTerms x kLanes
};

}  // namespace mlod
