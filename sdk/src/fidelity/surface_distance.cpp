#include "mlod/fidelity/surface_distance.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {

double DirectedDistance::rms() const noexcept {
    return samples > 0 ? std::sqrt(sum_squared / samples) : 0.0;
}

DirectedDistance directedDistance(const Array<Vec3>& samples, const TriangleBvh& target) noexcept {
    DirectedDistance d;
    uint32_t hint = 0;  // consecutive samples lie on the same or neighbouring triangles
    for (const Vec3& p : samples) {
        const TriangleBvh::Nearest n = target.nearest(p, hint);
        hint = n.triangle;
        const double dist = std::sqrt(static_cast<double>(n.distance_squared));
        d.sum_squared += dist * dist;
        d.max = std::max(d.max, dist);
    }
    d.samples = static_cast<uint32_t>(samples.size());
    return d;
}

double vertexMaxDistance(const PosedMesh& mesh, const TriangleBvh& target, Array<uint8_t>& seen) noexcept {
    seen.assign(mesh.vertex_count, 0);
    float worst = 0.0f;
    uint32_t hint = 0;
    for (uint32_t i = 0; i < 3 * mesh.triangle_count; ++i) {
        const uint32_t v = mesh.indices[i];
        if (seen[v]) continue;
        seen[v] = 1;
        const TriangleBvh::Nearest n = target.nearest(mesh.positions[v], hint);
        hint = n.triangle;
        worst = std::max(worst, n.distance_squared);
    }
    return std::sqrt(static_cast<double>(worst));
}

SurfaceDistance combineDirections(const DirectedDistance& a_to_b, const DirectedDistance& b_to_a) noexcept {
    SurfaceDistance s;
    s.a_to_b = a_to_b;
    s.b_to_a = b_to_a;
    const uint64_t n = static_cast<uint64_t>(a_to_b.samples) + b_to_a.samples;
    // Addition and max commute, so the result is the same with the directions swapped.
    s.rms = n > 0 ? std::sqrt((a_to_b.sum_squared + b_to_a.sum_squared) / static_cast<double>(n)) : 0.0;
    s.max = std::max(a_to_b.max, b_to_a.max);
    return s;
}

Result symmetricDistance(const PosedMesh& a, const PosedMesh& b, const SamplingOptions& options, const Logger& log,
                         SurfaceDistanceScratch& scratch, SurfaceDistance& out) {
    Result r = validatePosedMesh(a, "a", log);
    if (!ok(r)) return r;
    if (!ok(r = validatePosedMesh(b, "b", log))) return r;
    sampleSurface(a, options, scratch.samples_a);
    sampleSurface(b, options, scratch.samples_b);
    scratch.bvh_a.build(a);
    scratch.bvh_b.build(b);
    DirectedDistance a_to_b = directedDistance(scratch.samples_a, scratch.bvh_b);
    DirectedDistance b_to_a = directedDistance(scratch.samples_b, scratch.bvh_a);
    if (options.vertices_in_max) {
        a_to_b.max = std::max(a_to_b.max, vertexMaxDistance(a, scratch.bvh_b, scratch.seen));
        b_to_a.max = std::max(b_to_a.max, vertexMaxDistance(b, scratch.bvh_a, scratch.seen));
    }
    out = combineDirections(a_to_b, b_to_a);
    return Result::Ok;
}

Result symmetricDistance(const PosedMesh& a, const PosedMesh& b, const SamplingOptions& options, const Logger& log,
                         SurfaceDistance& out) {
    SurfaceDistanceScratch scratch;
    return symmetricDistance(a, b, options, log, scratch, out);
}

}  // namespace mlod
