// Progressive levels of a MeshLod: triangle counts, level lookup, and level extraction.
#include <algorithm>
#include <cmath>
#include <vector>

#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {
namespace {

constexpr uint32_t kNone = 0xFFFFFFFFu;

// Triangle ids alive at progressive `level`: created at or before it, not removed by it.
std::vector<uint32_t> aliveTriangles(const MeshLod& lod, uint32_t level) {
    level = std::min(level, lod.recordCount());
    const uint32_t total = level ? lod.records[level - 1].added_first + lod.records[level - 1].added_count
                                 : lod.source_triangle_count;
    std::vector<uint8_t> alive(total, 1);
    for (uint32_t r = 0; r < level; ++r) {
        const CollapseRecord& rec = lod.records[r];
        for (uint32_t i = 0; i < rec.removed_count; ++i) alive[lod.removed_triangles[rec.removed_first + i]] = 0;
    }
    std::vector<uint32_t> ids;
    ids.reserve(lod.triangleCountAtLevel(level));
    for (uint32_t t = 0; t < total; ++t)
        if (alive[t]) ids.push_back(t);
    return ids;
}

}  // namespace

uint32_t MeshLod::triangleCountAtLevel(uint32_t level) const noexcept {
    if (triangles_at_level.empty()) return source_triangle_count;
    return triangles_at_level[std::min(level, recordCount())];
}

uint32_t MeshLod::levelForTriangleCount(uint32_t count) const noexcept {
    if (count >= source_triangle_count || triangles_at_level.empty()) return 0;
    // Strictly decreasing: the first level at or below `count`.
    const auto it = std::lower_bound(triangles_at_level.begin(), triangles_at_level.end(), count,
                                     [](uint32_t have, uint32_t want) { return have > want; });
    return std::min(static_cast<uint32_t>(it - triangles_at_level.begin()), recordCount());
}

Result MeshLod::levelForTriangleRatio(float ratio, uint32_t* out_level) const noexcept {
    if (!(ratio > 0.0f && ratio <= 1.0f)) return Result::InvalidArgument;
    const double target = std::floor(static_cast<double>(ratio) * source_triangle_count + 0.5);
    *out_level = levelForTriangleCount(static_cast<uint32_t>(target));
    return Result::Ok;
}

float MeshLod::reachableRatio() const noexcept {
    if (source_triangle_count == 0) return 1.0f;
    return static_cast<float>(triangleCountAtLevel(recordCount())) / static_cast<float>(source_triangle_count);
}

void extractLevelIndices(const MeshLod& lod, uint32_t level, Array<uint32_t>& out_indices,
                         Array<MaterialRange>& out_ranges) {
    const std::vector<uint32_t> ids = aliveTriangles(lod, level);
    const uint32_t range_count = static_cast<uint32_t>(lod.materials.size());
    out_indices.clear();
    out_indices.reserve(ids.size() * 3);
    out_ranges.clear();
    if (range_count == 0) {
        for (uint32_t t : ids) out_indices.insert(out_indices.end(), &lod.triangles[t * 3], &lod.triangles[t * 3] + 3);
        return;
    }
    // Stable counting sort by material range.
    std::vector<uint32_t> first(range_count + 1, 0);
    for (uint32_t t : ids) ++first[lod.triangle_material[t] + 1];
    for (uint32_t m = 0; m < range_count; ++m) first[m + 1] += first[m];
    out_indices.resize(ids.size() * 3);
    std::vector<uint32_t> fill(first.begin(), first.end() - 1);
    for (uint32_t t : ids) {
        const size_t at = static_cast<size_t>(fill[lod.triangle_material[t]]++) * 3;
        for (uint32_t i = 0; i < 3; ++i) out_indices[at + i] = lod.triangles[static_cast<size_t>(t) * 3 + i];
    }
    for (uint32_t m = 0; m < range_count; ++m) {
        MaterialRange r = lod.materials[m];
        r.first_triangle = first[m];
        r.triangle_count = first[m + 1] - first[m];
        out_ranges.push_back(r);
    }
}

void extractLevelMesh(const MeshLod& lod, uint32_t level, SkinnedMesh& out) {
    MemoryResource* res = out.positions.get_allocator().resource();
    Array<uint32_t> indices(res);
    Array<MaterialRange> ranges(res);
    extractLevelIndices(lod, level, indices, ranges);
    const SkinnedMesh& src = lod.vertices;
    std::vector<uint32_t> remap(src.vertexCount(), kNone);
    for (uint32_t i : indices) remap[i] = 0;
    uint32_t count = 0;
    for (uint32_t v = 0; v < src.vertexCount(); ++v)
        if (remap[v] != kNone) remap[v] = count++;
    out.resizeVertices(count, src.hasNormals(), src.hasUv0());
    for (uint32_t v = 0; v < src.vertexCount(); ++v) {
        const uint32_t n = remap[v];
        if (n == kNone) continue;
        out.positions[n] = src.positions[v];
        if (src.hasNormals()) out.normals[n] = src.normals[v];
        if (src.hasUv0()) out.uv0[n] = src.uv0[v];
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            out.joints[static_cast<size_t>(n) * kMaxInfluences + s] = src.joints[static_cast<size_t>(v) * kMaxInfluences + s];
            out.weights[static_cast<size_t>(n) * kMaxInfluences + s] = src.weights[static_cast<size_t>(v) * kMaxInfluences + s];
        }
    }
    out.indices.resize(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) out.indices[i] = remap[indices[i]];
    out.materials.assign(ranges.begin(), ranges.end());
    out.max_influences = src.max_influences;
}

MeshLodMemory meshLodMemory(const MeshLod& lod) noexcept {
    MeshLodMemory m;
    const SkinnedMesh& v = lod.vertices;
    const size_t per_vertex = sizeof(Vec3) + (v.hasNormals() ? sizeof(Vec3) : 0) + (v.hasUv0() ? sizeof(Vec2) : 0) +
                              kMaxInfluences * (sizeof(uint16_t) + sizeof(float));
    m.source_bytes = per_vertex * lod.source_vertex_count + sizeof(uint32_t) * 3 * lod.source_triangle_count;
    const size_t created = lod.vertexCount() - lod.source_vertex_count;
    m.new_vertex_bytes = (per_vertex + sizeof(uint32_t)) * created;  // + the welded id
    const size_t added = lod.totalTriangleCount() - lod.source_triangle_count;
    m.record_bytes = sizeof(CollapseRecord) * lod.records.size() + sizeof(RecordBounds) * lod.bounds.size() +
                     sizeof(uint32_t) * (lod.removed_triangles.size() + lod.dependencies.size()) +
                     added * (3 * sizeof(uint32_t) + sizeof(uint32_t));
    m.topology_bytes = sizeof(uint32_t) * (lod.vertex_triangle_first.size() + lod.vertex_triangles.size() +
                                           lod.record_vertex_first.size() + lod.record_vertices.size());
    return m;
}

}  // namespace mlod
