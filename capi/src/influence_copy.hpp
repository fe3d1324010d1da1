// Copies a mesh's 8-slot influences into the host's 4- or 8-wide arrays (shared by the
// asset and mesh-LoD vertex queries).
#pragma once
#include <cstdint>
#include <cstring>

#include "mlod/core/model.hpp"

namespace mlod::capi {

inline bool validInfluenceWidth(uint32_t influences) noexcept {
    return influences == 4 || influences == kMaxInfluences;
}

// Slots are sorted largest first, so the first `influences` are the ones to keep.
inline void copyInfluenceJoints(const SkinnedMesh& m, uint32_t influences, uint16_t* out) noexcept {
    for (size_t v = 0; v < m.vertexCount(); ++v)
        std::memcpy(out + v * influences, &m.joints[v * kMaxInfluences], influences * sizeof(uint16_t));
}

// Weights of dropped slots (only when a vertex has more than `influences`) are folded back
// into the kept ones, so every vertex still sums to 1.
inline void copyInfluenceWeights(const SkinnedMesh& m, uint32_t influences, float* out) noexcept {
    for (size_t v = 0; v < m.vertexCount(); ++v) {
        const float* w = &m.weights[v * kMaxInfluences];
        float kept = 0.0f;
        for (uint32_t s = 0; s < influences; ++s) kept += w[s];
        const float scale = influences < kMaxInfluences && w[influences] > 0.0f ? 1.0f / kept : 1.0f;
        for (uint32_t s = 0; s < influences; ++s) out[v * influences + s] = w[s] * scale;
    }
}

}  // namespace mlod::capi
