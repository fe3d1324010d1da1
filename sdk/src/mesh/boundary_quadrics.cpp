#include "mesh/boundary_quadrics.hpp"

#include <cmath>

namespace mlod {

void addBoundaryQuadrics(const SkinnedMesh& mesh, const BindGraphMesh& bgm, PoseQuadrics& quadrics) {
    const uint32_t poses = quadrics.poseCount();
    for (uint32_t t = 0; t < bgm.triangleCount(); ++t) {
        const uint32_t* w = &bgm.welded_indices[static_cast<size_t>(t) * 3];
        if (w[0] == w[1] || w[1] == w[2] || w[2] == w[0]) continue;
        for (uint32_t i = 0; i < 3; ++i) {
            const uint32_t a = w[i], b = w[(i + 1) % 3];
            if (!(bgm.vertex_flags[a] & bgm.vertex_flags[b] & kVertexBoundary)) continue;
            uint32_t holding = 0;  // triangles of a's fan that hold b
            for (uint32_t f = bgm.fan_first[a]; f < bgm.fan_first[a + 1]; ++f) {
                const uint32_t* k = &bgm.welded_indices[static_cast<size_t>(bgm.fan[f]) * 3];
                holding += (k[0] == b) | (k[1] == b) | (k[2] == b);
            }
            if (holding != 1) continue;
            const uint32_t* v = &mesh.indices[static_cast<size_t>(t) * 3];
            for (uint32_t p = 0; p < poses; ++p) {
                // The corners as init skinned them (the lane loops): no skinning here.
                const Vec3 p0 = quadrics.sourcePosition(v[i], mesh.positions[v[i]], p);
                const Vec3 p1 = quadrics.sourcePosition(v[(i + 1) % 3], mesh.positions[v[(i + 1) % 3]], p);
                const Vec3 p2 = quadrics.sourcePosition(v[(i + 2) % 3], mesh.positions[v[(i + 2) % 3]], p);
                const Vec3 e = p1 - p0;
                const float length2 = glm::dot(e, e);
                if (!(length2 > 0.0f)) continue;
                // The altitude from the edge towards the opposite corner: in the triangle's plane,
                // perpendicular to the edge.
                Vec3 n = (p2 - p0) - e * (glm::dot(p2 - p0, e) / length2);
                const float len = glm::length(n);
                if (!(len > 0.0f)) continue;
                n /= len;
                const float d = -glm::dot(n, p0);
                quadrics.addPlane(a, p, n, d, kBoundaryWeight * length2);
                quadrics.addPlane(b, p, n, d, kBoundaryWeight * length2);
            }
        }
    }
}

}  // namespace mlod
