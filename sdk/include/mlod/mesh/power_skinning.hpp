// Power Skinning (paper 4.2.4, ALGORITHMS.md 2.4): the weights of a vertex made by merging
// n vertices, as an inverse-distance blend of theirs.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

// W_a = (D - d_a) / ((n - 1) * D) with d_a = |merged - sources[a]|, D = sum d_a;
// W_a = 1 / n when D = 0 (and 1 when n = 1). The W_a sum to 1. n >= 1.
void powerWeights(const Vec3& merged, const Vec3* sources, uint32_t n, float* out_w) noexcept;

// w(k, v) = sum_a W_a * w(k, v_a) over the kMaxInfluences slots of each source vertex,
// equal joints merged, the `max_influences` (1..kMaxInfluences) largest kept, renormalized
// to sum 1 (within 1e-6) and sorted largest first, ties by joint index. Writes
// kMaxInfluences slots (unused: joint 0, weight 0). Returns the number of influences kept.
uint32_t blendInfluences(const uint16_t* const* source_joints, const float* const* source_weights, const float* w,
                         uint32_t n, uint32_t max_influences, uint16_t* out_joints, float* out_weights) noexcept;

}  // namespace mlod
