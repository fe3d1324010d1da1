// skeleton reducedSkinningPalette (full_size) and reducedMergedPalette on a chosen ISA's
// products (the public ones take the best): for the benchmarks' per-ISA rows and the tests.
#pragma once
#include "mlod/skeleton/skeleton_pose.hpp"
#include "simd/pose/pose_products.hpp"

namespace mlod {

void reducedPaletteWith(const simd::PoseProducts& products, const Skeleton& skeleton, const ReducedSkeleton& reduced,
                        const Mat4* model, Mat4* out_palette, bool full_size) noexcept;

}  // namespace mlod
