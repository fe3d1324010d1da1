// Small hand-made skinned meshes and the invariant checks the mesh LoD tests share.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mlod/core/model.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"

namespace mlod::test {

// Every step kind with the costs it takes: the edge step (the default) and the paper's
// triangle step under both orders.
struct StepMode {
    CollapseStep step;
    CollapseCost cost;
    const char* name;
};
constexpr StepMode kStepModes[] = {{CollapseStep::Edge, CollapseCost::PoseQuadric, "edge/quadric"},
                                   {CollapseStep::Triangle, CollapseCost::Compactness, "triangle/compact"},
                                   {CollapseStep::Triangle, CollapseCost::PoseQuadric, "triangle/quadric"}};
inline uint32_t trianglesPerStep(CollapseStep step) { return step == CollapseStep::Edge ? 2 : 4; }

// The state's active triangle / vertex ids, ascending (the order writeIndices uses).
inline std::vector<uint32_t> activeTriangles(const MeshLodState& s) {
    std::vector<uint32_t> out(s.triangleCount());
    out.resize(s.writeActiveTriangles(out.data()));
    return out;
}
inline std::vector<uint32_t> activeVertices(const MeshLodState& s) {
    std::vector<uint32_t> out(s.vertexCount());
    out.resize(s.writeActiveVertices(out.data()));
    return out;
}

// Two joints (root at y = 0, child at y = 0); weights blend from joint 0 (y = -1) to joint 1
// (y = +1) over |y| < blend, rigid outside. A clip "bend" rotates the child about Z.
inline void setupTwoJointRig(Asset& a) {
    a.skeleton.addJoint("root", kNoParent, Transform{}, Mat4(1.0f));
    a.skeleton.addJoint("child", 0, Transform{}, Mat4(1.0f));
    Clip clip(a.resource);
    clip.name = "bend";
    clip.key_count = 5;
    clip.sample_rate = 4.0f;
    clip.duration = 1.0f;
    for (uint32_t k = 0; k < 5; ++k) {
        Transform root, child;
        child.rotation = glm::angleAxis(0.3f * static_cast<float>(k), Vec3(0, 0, 1));
        clip.keys.push_back(root);
        clip.keys.push_back(child);
    }
    a.clips.push_back(std::move(clip));
}

inline void setBlendWeights(SkinnedMesh& m, uint32_t v, float y, float blend) {
    const float t = blend > 0.0f ? std::clamp((y + blend) / (2.0f * blend), 0.0f, 1.0f) : (y > 0.0f ? 1.0f : 0.0f);
    const size_t b = static_cast<size_t>(v) * kMaxInfluences;
    const bool child_first = t >= 0.5f;
    m.joints[b] = child_first ? 1 : 0;
    m.weights[b] = child_first ? t : 1.0f - t;
    m.joints[b + 1] = child_first ? 0 : 1;
    m.weights[b + 1] = child_first ? 1.0f - t : t;
    if (m.weights[b + 1] == 0.0f) m.joints[b + 1] = 0;
}

// Unit icosphere, `levels` midpoint subdivisions (20 * 4^levels triangles), closed, no seams.
inline void makeIcosphere(Asset& a, uint32_t levels, float blend = 0.4f) {
    const float t = (1.0f + std::sqrt(5.0f)) / 2.0f;
    std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (Vec3& v : p) v = glm::normalize(v);
    std::vector<uint32_t> f = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                               11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                               3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
    for (uint32_t l = 0; l < levels; ++l) {
        std::map<std::pair<uint32_t, uint32_t>, uint32_t> mid;
        auto midpoint = [&](uint32_t i, uint32_t j) {
            const auto key = std::make_pair(std::min(i, j), std::max(i, j));
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            p.push_back(glm::normalize(p[i] + p[j]));
            mid[key] = static_cast<uint32_t>(p.size() - 1);
            return static_cast<uint32_t>(p.size() - 1);
        };
        std::vector<uint32_t> g;
        for (size_t k = 0; k < f.size(); k += 3) {
            const uint32_t x = f[k], y = f[k + 1], z = f[k + 2];
            const uint32_t xy = midpoint(x, y), yz = midpoint(y, z), zx = midpoint(z, x);
            g.insert(g.end(), {x, xy, zx, y, yz, xy, z, zx, yz, xy, yz, zx});
        }
        f.swap(g);
    }
    setupTwoJointRig(a);
    SkinnedMesh& m = a.mesh;
    m.resizeVertices(static_cast<uint32_t>(p.size()), true, true);
    for (uint32_t v = 0; v < p.size(); ++v) {
        m.positions[v] = p[v];
        m.normals[v] = p[v];
        m.uv0[v] = Vec2(p[v].x * 0.5f + 0.5f, p[v].y * 0.5f + 0.5f);
        setBlendWeights(m, v, p[v].y, blend);
    }
    m.indices.assign(f.begin(), f.end());
    normalizeInfluences(m, 2, "icosphere", Logger{}, nullptr);
}

// An n x n quad grid in the XY plane (open: boundary edges all around).
inline void makeGrid(Asset& a, uint32_t n, float blend = 0.4f) {
    setupTwoJointRig(a);
    SkinnedMesh& m = a.mesh;
    m.resizeVertices((n + 1) * (n + 1), true, true);
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            const uint32_t v = j * (n + 1) + i;
            const float x = 2.0f * i / n - 1.0f, y = 2.0f * j / n - 1.0f;
            m.positions[v] = Vec3(x, y, 0.05f * std::sin(3.0f * x + 2.0f * y));
            m.normals[v] = Vec3(0, 0, 1);
            m.uv0[v] = Vec2(static_cast<float>(i) / n, static_cast<float>(j) / n);
            setBlendWeights(m, v, y, blend);
        }
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t v = j * (n + 1) + i;
            m.indices.insert(m.indices.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
        }
    normalizeInfluences(m, 2, "grid", Logger{}, nullptr);
}

// Checks the invariants of the state's current mesh; returns "" or the first violation.
// `non_manifold_edges`: edges already in more than two triangles in the source (must not grow).
inline std::string checkMeshInvariants(const MeshLod& lod, const MeshLodState& state, uint32_t boundary_edges,
                                       uint32_t non_manifold_edges = 0) {
    const uint32_t n = state.triangleCount();
    std::vector<uint32_t> idx(static_cast<size_t>(n) * 3);
    size_t written = 0;
    if (!ok(state.writeIndices(idx.data(), idx.size(), &written)) || written != idx.size()) return "writeIndices failed";
    const std::vector<uint32_t> active = activeTriangles(state), vertices = activeVertices(state);
    if (active.size() != n || vertices.size() != state.vertexCount()) return "active counts disagree with the bits";
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> edges;
    for (uint32_t t = 0; t < n; ++t) {
        const uint32_t* k = &idx[t * 3];
        // Created triangles must have area; the source's own degenerate ones are the input's business.
        const bool created = active[t] >= lod.source_triangle_count;
        const Vec3 a = lod.vertices.positions[k[0]], b = lod.vertices.positions[k[1]], c = lod.vertices.positions[k[2]];
        if (created && glm::length(glm::cross(b - a, c - a)) == 0.0f) return "zero-area triangle " + std::to_string(t);
        const uint32_t w[3] = {lod.welded_of_vertex[k[0]], lod.welded_of_vertex[k[1]], lod.welded_of_vertex[k[2]]};
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) {
            if (created) return "degenerate triangle";
            continue;  // a degenerate source triangle has no real edges
        }
        for (uint32_t i = 0; i < 3; ++i) ++edges[{std::min(w[i], w[(i + 1) % 3]), std::max(w[i], w[(i + 1) % 3])}];
    }
    uint32_t crowded = 0;
    for (const auto& e : edges) crowded += e.second > 2;
    if (crowded > non_manifold_edges) return "edges in more than two triangles: " + std::to_string(crowded);
    const uint32_t boundary = countBoundaryEdges(idx.data(), n, lod.welded_of_vertex.data());
    if (boundary > boundary_edges)
        return "boundary edges grew: " + std::to_string(boundary) + " > " + std::to_string(boundary_edges);
    // The used vertices are exactly those the index buffer references.
    std::vector<uint8_t> referenced(lod.vertexCount(), 0);
    for (uint32_t v : idx) referenced[v] = 1;
    for (uint32_t v : vertices) referenced[v] |= 2;
    for (uint32_t v = 0; v < lod.vertexCount(); ++v)
        if (referenced[v] == 1 || referenced[v] == 2)
            return "vertex " + std::to_string(v) + (referenced[v] == 1 ? " is used but not active" : " is active but unused");
    for (uint32_t v : vertices) {
        double sum = 0.0;
        uint32_t used = 0;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = lod.vertices.weights[static_cast<size_t>(v) * kMaxInfluences + s];
            sum += w;
            used += w > 0.0f;
        }
        if (std::fabs(sum - 1.0) > 1e-6) return "weights of vertex " + std::to_string(v) + " sum to " + std::to_string(sum);
        if (v >= lod.source_vertex_count && used > lod.options.max_influences)
            return "vertex " + std::to_string(v) + " has " + std::to_string(used) + " influences";
    }
    return "";
}

}  // namespace mlod::test
