// The derived, immutable topology a per-character MeshLodState reads: which triangles use
// each vertex, and which vertices each record may take out of use. With it a state holds
// one bit per record, triangle and vertex and nothing else (docs/mesh_lod.md).

#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {

namespace {

// Appends the vertices of triangles `from` (ids, count) that no triangle of `other` uses, in
// the order first met. Per vertex stamps (a fresh `stamp` per call) mark the vertices of
// `other` and those already appended: linear in the records' corners, not quadratic.
void appendOnlyIn(const MeshLod& lod, const uint32_t* from, uint32_t from_count, const uint32_t* other,
                  uint32_t other_count, uint32_t stamp, uint32_t* in_other, uint32_t* appended,
                  Array<uint32_t>& out) {
    for (uint32_t j = 0; j < other_count; ++j)
        for (uint32_t k = 0; k < 3; ++k) in_other[lod.triangles[static_cast<size_t>(other[j]) * 3 + k]] = stamp;
    for (uint32_t i = 0; i < from_count; ++i)
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t v = lod.triangles[static_cast<size_t>(from[i]) * 3 + k];
            if (in_other[v] == stamp || appended[v] == stamp) continue;
            appended[v] = stamp;
            out.push_back(v);
        }
}

}  // namespace

void indexMeshLodTopology(MeshLod& lod) {
    MemoryResource* r = lod.triangles.get_allocator().resource();
    const uint32_t nv = lod.vertexCount();
    const uint32_t nt = lod.totalTriangleCount();
    // Vertex -> triangles: a counting sort of the corners by vertex (triangle ids ascend within one).
    lod.vertex_triangle_first.assign(static_cast<size_t>(nv) + 1, 0);
    for (uint32_t v : lod.triangles) ++lod.vertex_triangle_first[v + 1];
    for (uint32_t v = 0; v < nv; ++v) lod.vertex_triangle_first[v + 1] += lod.vertex_triangle_first[v];
    lod.vertex_triangles.resize(lod.triangles.size());
    Array<uint32_t> cursor(lod.vertex_triangle_first.begin(), lod.vertex_triangle_first.end() - 1, r);
    size_t repeated = 0;
    for (uint32_t t = 0; t < nt; ++t)
        for (uint32_t k = 0; k < 3; ++k) {
            const uint32_t v = lod.triangles[static_cast<size_t>(t) * 3 + k];
            // A triangle with a repeated vertex (a degenerate source one) is listed once.
            const bool again = (k > 0 && lod.triangles[static_cast<size_t>(t) * 3 + k - 1] == v) ||
                               (k == 2 && lod.triangles[static_cast<size_t>(t) * 3] == v);
            repeated += again;
            if (!again) lod.vertex_triangles[cursor[v]++] = t;
        }
    // Repeated corners left slots unused: close the gaps (each list keeps its order). Without
    // any (the common case) every list already ends where the next begins.
    if (repeated) {
        uint32_t at = 0;
        for (uint32_t v = 0; v < nv; ++v) {
            const uint32_t first = lod.vertex_triangle_first[v];
            lod.vertex_triangle_first[v] = at;
            for (uint32_t i = first; i < cursor[v]; ++i) lod.vertex_triangles[at++] = lod.vertex_triangles[i];
        }
        lod.vertex_triangle_first[nv] = at;
        lod.vertex_triangles.resize(at);
    }

    const uint32_t nr = lod.recordCount();
    lod.record_vertex_first.assign(2 * static_cast<size_t>(nr) + 1, 0);
    lod.record_vertices.clear();
    Array<uint32_t> added(r);
    Array<uint32_t> in_other(nv, 0, r), appended(nv, 0, r);
    uint32_t stamp = 0;
    for (uint32_t i = 0; i < nr; ++i) {
        const CollapseRecord& rec = lod.records[i];
        added.resize(rec.added_count);
        for (uint32_t k = 0; k < rec.added_count; ++k) added[k] = rec.added_first + k;
        const uint32_t* removed = lod.removed_triangles.data() + rec.removed_first;
        appendOnlyIn(lod, removed, rec.removed_count, added.data(), rec.added_count, ++stamp, in_other.data(),
                     appended.data(), lod.record_vertices);
        lod.record_vertex_first[2 * static_cast<size_t>(i) + 1] = static_cast<uint32_t>(lod.record_vertices.size());
        appendOnlyIn(lod, added.data(), rec.added_count, removed, rec.removed_count, ++stamp, in_other.data(),
                     appended.data(), lod.record_vertices);
        lod.record_vertex_first[2 * static_cast<size_t>(i) + 2] = static_cast<uint32_t>(lod.record_vertices.size());
    }
}

}  // namespace mlod
