// Small triangle meshes with known distances, for the fidelity tests.
#pragma once
#include <cmath>
#include <cstdint>
#include <vector>

#include "mlod/fidelity/posed_mesh.hpp"

namespace mlod::test {

struct Soup {
    std::vector<Vec3> positions;
    std::vector<uint32_t> indices;
    PosedMesh view() const {
        return PosedMesh{positions.data(), static_cast<uint32_t>(positions.size()), indices.data(),
                         static_cast<uint32_t>(indices.size() / 3)};
    }
};

// A grid over [0, size]^2 in the XY plane, (n + 1)^2 vertices, z = height(x, y).
template <class Height>
Soup makeGrid(uint32_t n, float size, Height height) {
    Soup s;
    for (uint32_t j = 0; j <= n; ++j)
        for (uint32_t i = 0; i <= n; ++i) {
            const float x = size * static_cast<float>(i) / n, y = size * static_cast<float>(j) / n;
            s.positions.push_back(Vec3(x, y, height(x, y)));
        }
    for (uint32_t j = 0; j < n; ++j)
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t v = j * (n + 1) + i;
            s.indices.insert(s.indices.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
        }
    return s;
}

inline Soup makeSquare(float z = 0.0f) {
    return makeGrid(1, 1.0f, [z](float, float) { return z; });
}

// Closed unit cube [0,1]^3 shifted by `offset`, 12 triangles.
inline Soup makeCube(const Vec3& offset = Vec3(0.0f)) {
    Soup s;
    for (uint32_t v = 0; v < 8; ++v)
        s.positions.push_back(offset + Vec3(float(v & 1), float((v >> 1) & 1), float((v >> 2) & 1)));
    s.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
    return s;
}

inline Soup translated(Soup s, const Vec3& t) {
    for (Vec3& p : s.positions) p += t;
    return s;
}

}  // namespace mlod::test
