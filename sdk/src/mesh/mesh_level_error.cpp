// The measured error of a progressive mesh level: skinned displacement of every welded
// source vertex to the vertex standing for it at that level.
#include "mlod/mesh/mesh_level_error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mlod {
namespace {

Vec3 skinnedPosition(const SkinnedMesh& v, uint32_t vertex, const Mat4* palette) noexcept {
    const Vec3& p = v.positions[vertex];
    if (!palette) return p;  // the bind pose: positions as stored
    const Vec4 x(p, 1.0f);
    Vec4 acc(0.0f);
    const size_t base = static_cast<size_t>(vertex) * kMaxInfluences;
    for (uint32_t s = 0; s < kMaxInfluences && v.weights[base + s] > 0.0f; ++s)
        acc += (palette[v.joints[base + s]] * x) * v.weights[base + s];
    return Vec3(acc);
}

}  // namespace

LevelError measureMeshLevelError(const MeshLod& lod, uint32_t level) {
    LevelError e;
    level = std::min(level, lod.recordCount());
    const uint32_t node_count = static_cast<uint32_t>(lod.node_successor.size());
    if (level == 0 || node_count == 0 || lod.source_vertex_count == 0) return e;
    // First vertex of each node: a node's wedges share position and weights.
    std::vector<uint32_t> node_vertex(node_count, kNoRecord);
    for (uint32_t i = lod.vertexCount(); i-- > 0;) node_vertex[lod.welded_of_vertex[i]] = i;
    // The node standing for each node at `level`, found once per node (memoized along chains).
    std::vector<uint32_t> stand_in(node_count, kNoRecord);
    std::vector<uint32_t> chain;
    const auto standIn = [&](uint32_t n) {
        chain.clear();
        while (stand_in[n] == kNoRecord && lod.node_merge_record[n] < level) {
            chain.push_back(n);
            n = lod.node_successor[n];
        }
        const uint32_t root = stand_in[n] == kNoRecord ? n : stand_in[n];
        stand_in[n] = root;
        for (const uint32_t c : chain) stand_in[c] = root;
        return root;
    };
    double sum = 0.0;
    size_t samples = 0;
    float max_d2 = 0.0f;
    const uint32_t source_nodes = lod.welded_of_vertex.empty() ? 0
        : *std::max_element(lod.welded_of_vertex.begin(), lod.welded_of_vertex.begin() + lod.source_vertex_count) + 1;
    for (uint32_t n = 0; n < source_nodes; ++n) {
        const uint32_t at = standIn(n);
        samples += lod.pose_count;
        if (at == n) continue;  // still at full detail: no displacement in any pose
        const uint32_t from = node_vertex[n], to = node_vertex[at];
        for (uint32_t p = 0; p < lod.pose_count; ++p) {
            const Mat4* palette = lod.pose_palettes.empty() ? nullptr  // pose 0 too: the bind pose skinned
                                                            : &lod.pose_palettes[static_cast<size_t>(p) * lod.pose_joint_count];
            const Vec3 d = skinnedPosition(lod.vertices, to, palette) - skinnedPosition(lod.vertices, from, palette);
            const float d2 = glm::dot(d, d);
            sum += d2;
            max_d2 = std::max(max_d2, d2);
        }
    }
    e.max_m = std::sqrt(max_d2);
    e.rms_m = samples ? static_cast<float>(std::sqrt(sum / static_cast<double>(samples))) : 0.0f;
    return e;
}

}  // namespace mlod
