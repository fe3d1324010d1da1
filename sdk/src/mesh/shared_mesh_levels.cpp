// Precomputed progressive levels shared by every character of an asset.
#include "mlod/mesh/shared_mesh_levels.hpp"

#include <cmath>

#include "mlod/mesh/mesh_level_error.hpp"

namespace mlod {

namespace {

// Appends the level at `record_level` applied records (indices, ranges, measured error).
void appendLevel(const MeshLod& lod, uint32_t record_level, Array<uint32_t>& indices, Array<MaterialRange>& ranges,
                 SharedMeshLevels& out) {
    extractLevelIndices(lod, record_level, indices, ranges);
    out.indices.insert(out.indices.end(), indices.begin(), indices.end());
    out.level_first.push_back(static_cast<uint32_t>(out.indices.size()));
    out.record_level.push_back(record_level);
    out.errors.push_back(measureMeshLevelError(lod, record_level));
    out.ranges.insert(out.ranges.end(), ranges.begin(), ranges.end());
}

void resetLevels(const MeshLod& lod, SharedMeshLevels& out) {
    out.indices.clear();
    out.level_first.assign(1, 0);
    out.record_level.clear();
    out.ranges.clear();
    out.errors.clear();
    out.materials_per_level = static_cast<uint32_t>(lod.materials.size());
}

}  // namespace

Result buildSharedMeshLevels(const MeshLod& lod, uint32_t level_count, const Logger& log, SharedMeshLevels& out) {
    if (level_count == 0)
        return fail(log, Result::InvalidArgument, "shared mesh levels: level_count must be at least 1");
    resetLevels(lod, out);
    const float lowest = lod.reachableRatio();
    MemoryResource* res = out.indices.get_allocator().resource();
    Array<uint32_t> indices(res);
    Array<MaterialRange> ranges(res);
    for (uint32_t l = 0; l < level_count; ++l) {
        const float t = level_count > 1 ? static_cast<float>(l) / static_cast<float>(level_count - 1) : 0.0f;
        const float ratio = 1.0f + (lowest - 1.0f) * t;
        uint32_t level = lod.recordCount();
        if (l + 1 < level_count && !ok(lod.levelForTriangleRatio(ratio, &level))) level = lod.recordCount();
        appendLevel(lod, level, indices, ranges, out);
    }
    return Result::Ok;
}

Result buildSharedMeshLevelsAtRatios(const MeshLod& lod, const float* ratios, uint32_t ratio_count, const Logger& log,
                                     SharedMeshLevels& out) {
    if (ratio_count == 0 || !ratios)
        return fail(log, Result::InvalidArgument, "shared mesh levels: at least one ratio is needed");
    for (uint32_t l = 0; l < ratio_count; ++l)
        if (!(ratios[l] > 0.0f && ratios[l] <= 1.0f) || (l > 0 && !(ratios[l] < ratios[l - 1])))
            return fail(log, Result::InvalidArgument,
                        "shared mesh levels: ratio %u (%g) is not in (0, 1] below the previous one", l,
                        static_cast<double>(ratios[l]));
    resetLevels(lod, out);
    MemoryResource* res = out.indices.get_allocator().resource();
    Array<uint32_t> indices(res);
    Array<MaterialRange> ranges(res);
    for (uint32_t l = 0; l < ratio_count; ++l) {
        uint32_t level = lod.recordCount();
        if (ratios[l] > lod.reachableRatio() && !ok(lod.levelForTriangleRatio(ratios[l], &level))) level = lod.recordCount();
        if (l == 0) level = 0;  // full detail, whatever the first ratio
        if (!out.record_level.empty() && level <= out.record_level.back()) continue;  // a repeat: no new level
        appendLevel(lod, level, indices, ranges, out);
    }
    return Result::Ok;
}

Result SharedMeshLevels::levelForRatio(float ratio, uint32_t* out_level) const noexcept {
    if (!(ratio > 0.0f && ratio <= 1.0f) || levelCount() == 0) return Result::InvalidArgument;
    const double target = std::floor(static_cast<double>(ratio) * levelTriangleCount(0) + 0.5);
    uint32_t level = levelCount() - 1;
    for (uint32_t l = 0; l < levelCount(); ++l)
        if (levelTriangleCount(l) <= target) {
            level = l;
            break;
        }
    *out_level = level;
    return Result::Ok;
}

}  // namespace mlod
