// Surface error of the shared mesh levels (mesh_surface_error.hpp).
#include "mlod/offline/mesh_surface_error.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/core/pose.hpp"
#include "mlod/fidelity/surface_distance.hpp"

namespace mlod {

Result measureMeshSurfaceErrors(const MeshLod& lod, const SharedMeshLevels& shared, const Logger& log,
                                Array<LevelError>& out) {
    MemoryResource* r = out.get_allocator().resource();
    const uint32_t levels = shared.levelCount();
    out.assign(levels, LevelError{});
    const uint32_t nv = lod.vertexCount();
    if (levels < 2 || nv == 0) return Result::Ok;
    Array<Vec3> positions(r);
    positions.resize(nv);
    Array<double> max_d(r), sum_sq(r);
    Array<uint64_t> count(r);
    max_d.assign(levels, 0.0);
    sum_sq.assign(levels, 0.0);
    count.assign(levels, 0);
    SamplingOptions sampling;
    sampling.samples = kMeshSurfaceSamples;
    Array<Vec3> full_samples(r), level_samples(r);
    Array<uint8_t> seen(r);
    seen.reserve(nv);  // vertexMaxDistance (noexcept) re-fills it without allocating
    TriangleBvh full_bvh, level_bvh;
    const uint32_t poses = std::max(1u, lod.pose_count);
    for (uint32_t p = 0; p < poses; ++p) {
        if (lod.pose_palettes.empty()) {  // no skeleton: positions as stored
            std::copy(lod.vertices.positions.begin(), lod.vertices.positions.begin() + nv, positions.begin());
        } else {
            skinMesh(lod.vertices, &lod.pose_palettes[static_cast<size_t>(p) * lod.pose_joint_count], positions.data(),
                     nullptr);
        }
        const PosedMesh full{positions.data(), nv, shared.levelIndices(0), shared.levelTriangleCount(0)};
        Result res = validatePosedMesh(full, "mesh level 0", log);
        if (!ok(res)) return res;
        sampleSurface(full, sampling, full_samples);
        full_bvh.build(full);
        for (uint32_t l = 1; l < levels; ++l) {
            const PosedMesh level{positions.data(), nv, shared.levelIndices(l), shared.levelTriangleCount(l)};
            if (level.triangle_count == 0) {  // nothing shown: as far off as the whole character
                Vec3 lo = positions[0], hi = positions[0];
                for (const Vec3& q : positions) lo = glm::min(lo, q), hi = glm::max(hi, q);
                max_d[l] = std::max(max_d[l], static_cast<double>(glm::length(hi - lo)));
                continue;
            }
            res = validatePosedMesh(level, "mesh level", log);
            if (!ok(res)) return res;
            sampleSurface(level, sampling, level_samples);
            level_bvh.build(level);
            DirectedDistance to_full = directedDistance(level_samples, full_bvh);
            DirectedDistance to_level = directedDistance(full_samples, level_bvh);
            to_full.max = std::max(to_full.max, vertexMaxDistance(level, full_bvh, seen));
            to_level.max = std::max(to_level.max, vertexMaxDistance(full, level_bvh, seen));
            const SurfaceDistance d = combineDirections(to_full, to_level);
            max_d[l] = std::max(max_d[l], d.max);
            sum_sq[l] += to_full.sum_squared + to_level.sum_squared;
            count[l] += static_cast<uint64_t>(to_full.samples) + to_level.samples;
        }
    }
    for (uint32_t l = 1; l < levels; ++l) {
        out[l].max_m = static_cast<float>(max_d[l]);
        out[l].rms_m = count[l] ? static_cast<float>(std::sqrt(sum_sq[l] / static_cast<double>(count[l]))) : 0.0f;
        out[l].rms_m = std::min(out[l].rms_m, out[l].max_m);
    }
    return Result::Ok;
}

}  // namespace mlod
