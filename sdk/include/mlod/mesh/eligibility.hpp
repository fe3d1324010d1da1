// Which vertices a collapse may merge (paper 4.2.2, ALGORITHMS.md 2.2).
//
// eta(k) = mean of the non-zero weights of joint k over the source vertices.
// PaperLiteral: v eligible iff w(k, v) < tau * eta(k) for every joint k. Read literally it
//   frees the blend zones (vertices with no dominant joint) and locks strongly bound vertices.
// BlendZoneLock: the complement on the dominant joint, matching the paper's stated intent
//   (keep detail where the mesh deforms): with k1 the joint of v's largest weight w1,
//   v eligible iff w1 >= tau * eta(k1). Rigidly bound vertices (w1 = 1) are always eligible
//   when tau <= 1; vertices whose dominant weight is below the joint's typical weight, i.e.
//   the blend zones around joints, are locked. The two rules free disjoint sets.
// All: every vertex is eligible (the skeleton is ignored; a baseline).
// A welded vertex is eligible iff every one of its wedges is.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

enum class EligibilityRule : uint32_t { BlendZoneLock = 0, PaperLiteral = 1, All = 2 };

// eta(k) for every joint (0 for a joint that no vertex uses). out has joint_count entries.
void jointMeanWeights(const SkinnedMesh& mesh, uint32_t joint_count, float* out_eta);

// Per source vertex: 1 when eligible under `rule`, 0 otherwise. out has vertexCount() entries.
void sourceEligibility(const SkinnedMesh& mesh, uint32_t joint_count, EligibilityRule rule, float tau,
                       uint8_t* out_eligible);

}  // namespace mlod
