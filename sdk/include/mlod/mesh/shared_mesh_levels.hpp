// Shared levels for crowds: N precomputed progressive levels of one MeshLod, each an index
// buffer over lod.vertices grouped by material range. Every character of the asset shares
// them, so a character's mesh state is one level number (O(1) memory).
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/mesh/mesh_lod.hpp"

namespace mlod {

struct SharedMeshLevels {
    explicit SharedMeshLevels(MemoryResource* r = std::pmr::get_default_resource())
        : indices(r), level_first(r), record_level(r), ranges(r), errors(r) {}

    Array<uint32_t> indices;       // every level's index buffer, level after level
    Array<uint32_t> level_first;   // level l: indices[level_first[l] .. level_first[l + 1])
    Array<uint32_t> record_level;  // progressive MeshLod level (applied records) of each shared level
    Array<MaterialRange> ranges;   // level-major: materials_per_level ranges per level
    uint32_t materials_per_level = 0;
    Array<LevelError> errors;      // per level: measured against full detail (measureMeshLevelError)

    uint32_t levelCount() const noexcept { return static_cast<uint32_t>(record_level.size()); }
    const uint32_t* levelIndices(uint32_t level) const noexcept { return indices.data() + level_first[level]; }
    uint32_t levelTriangleCount(uint32_t level) const noexcept {
        return (level_first[level + 1] - level_first[level]) / 3;
    }
    const MaterialRange* levelRanges(uint32_t level) const noexcept {
        return ranges.data() + static_cast<size_t>(level) * materials_per_level;
    }
    const LevelError& levelError(uint32_t level) const noexcept { return errors[level]; }
    // The finest shared level with at most round(ratio * level 0's triangles); InvalidArgument
    // unless 0 < ratio <= 1. The coarsest level when none is small enough.
    Result levelForRatio(float ratio, uint32_t* out_level) const noexcept;
};

// level_count >= 1 levels, triangle ratios spaced evenly from 1 (level 0, full detail)
// down to lod.reachableRatio() (the last level), each with its measured error.
// InvalidArgument when level_count is 0.
Result buildSharedMeshLevels(const MeshLod& lod, uint32_t level_count, const Logger& log, SharedMeshLevels& out);

// Levels at the given triangle ratios (decreasing, in (0, 1]; the first is full detail, a
// ratio at or below lod.reachableRatio() the coarsest level). A ratio whose level would not
// remove more than the previous level is skipped, so levelCount() may be below ratio_count.
// InvalidArgument for no ratios or ratios out of range or not decreasing.
Result buildSharedMeshLevelsAtRatios(const MeshLod& lod, const float* ratios, uint32_t ratio_count, const Logger& log,
                                     SharedMeshLevels& out);

}  // namespace mlod
