// Test values for bit-exact product checks: entries of mixed sign and magnitude with exact
// zeros of both signs, so a reordered or fused sum changes some result's bits.
#pragma once
#include <cstdint>

#include "mlod/core/math.hpp"

namespace mlod::test {

struct SignedZeroValues {
    uint32_t state = 2024u;
    float next() {
        state = state * 1664525u + 1013904223u;
        const uint32_t kind = (state >> 28) & 7u;
        const float x = static_cast<float>((state >> 8) & 0xFFFFu) / 65536.0f - 0.5f;
        if (kind == 0) return 0.0f;
        if (kind == 1) return -0.0f;
        return x * (kind == 2 ? 1000.0f : kind == 3 ? 1e-3f : 3.0f);
    }
    // Every entry from next(); affine: the last row 0 0 0 1 (with a -0, as model matrices hold).
    Mat4 matrix(bool affine) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = next();
        if (affine) m[0][3] = -0.0f, m[1][3] = 0.0f, m[2][3] = 0.0f, m[3][3] = 1.0f;
        return m;
    }
};

}  // namespace mlod::test
