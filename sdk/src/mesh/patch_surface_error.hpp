// The pose-space surface error of one collapse, measured as `mlod eval` measures a level
// (sampled surface distance, both ways, in each pose) but over the collapse's own patch: the
// triangles it removes against the triangles it adds, in every pose the build samples. The
// edge step breaks near-ties of its quadric keys with it (near_tie_rule.hpp). Internal to the
// mesh module.
#pragma once
#include <cstdint>

#include "mlod/core/math.hpp"

namespace mlod {

// Triangles are given as corner positions, pose-major: removed[(pose * removed_count + t) * 3
// + corner], added likewise. Returns the sum over the poses of the area-weighted squared
// distance of fixed sample points of each side to the nearest triangle of the other side
// (units: the positions' squared times area). O(poses x removed x added).
double patchReplacementError(const Vec3* removed, uint32_t removed_count, const Vec3* added, uint32_t added_count,
                             uint32_t poses) noexcept;

}  // namespace mlod
