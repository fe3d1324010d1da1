// A posed, skinned triangle soup: the one shape every fidelity measure works on, so a
// LoD level (own vertex and index buffers), a reduced skeleton or a resampled motion all
// reduce to "positions + triangles at this frame".
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/core/math.hpp"

namespace mlod {

// Non-owning view; the arrays must outlive every call that receives it.
struct PosedMesh {
    const Vec3* positions = nullptr;
    uint32_t vertex_count = 0;
    const uint32_t* indices = nullptr;  // triangle list, 3 * triangle_count entries
    uint32_t triangle_count = 0;
};

// InvalidArgument when the view is empty, null, has an index out of range or a
// non-finite position; the message starts with `what` (e.g. "candidate").
Result validatePosedMesh(const PosedMesh& mesh, const char* what, const Logger& log);

// Area of triangle t (no bounds check).
inline float triangleArea(const PosedMesh& mesh, uint32_t t) noexcept {
    const Vec3& a = mesh.positions[mesh.indices[3 * t + 0]];
    const Vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
    const Vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
    return 0.5f * glm::length(glm::cross(b - a, c - a));
}

}  // namespace mlod
