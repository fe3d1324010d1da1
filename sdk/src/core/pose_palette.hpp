// core skinningPalette on a chosen ISA's products (the public one takes the best): for the
// benchmarks' per-ISA rows and the tests.
#pragma once
#include "mlod/core/model.hpp"
#include "simd/pose/pose_products.hpp"

namespace mlod {

void skinningPaletteWith(const simd::PoseProducts& products, const Skeleton& skeleton, const Mat4* model,
                         Mat4* out_palette) noexcept;

}  // namespace mlod
