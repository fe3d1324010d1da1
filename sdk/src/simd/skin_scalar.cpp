// The scalar kernel: the shared vertex loop (simd.hpp) over plain floats. Blends the
// four matrix columns influence by influence (multiply, then add), like core/pose.hpp
// skinMesh; the other ISAs run the same arithmetic in vector registers.
#include <cmath>

#include "simd/simd.hpp"

namespace mlod::simd {

namespace {

struct ScalarOps {
    struct V {
        float x, y, z, w;
    };
    MLOD_SIMD_INLINE static V splat(const float* p) noexcept { return V{*p, *p, *p, *p}; }
    template <int K>
    MLOD_SIMD_INLINE static void splats(const float* a, V x[]) noexcept {
        for (int k = 0; k < K; ++k) x[k] = splat(a + k);
    }
    MLOD_SIMD_INLINE static V load(const float* p) noexcept { return V{p[0], p[1], p[2], p[3]}; }
    using Decode = ScalarDecode;
    MLOD_SIMD_INLINE static V add(V a, V b) noexcept { return V{a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w}; }
    MLOD_SIMD_INLINE static V mul(V a, V b) noexcept { return V{a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w}; }
    MLOD_SIMD_INLINE static V madd(V a, V b, V c) noexcept { return V{a.x * b.x + c.x, a.y * b.y + c.y, a.z * b.z + c.z, a.w * b.w + c.w}; }
    MLOD_SIMD_INLINE static V bindNormal(const float* a) noexcept { return V{a[0], a[1], a[2], 0.0f}; }
    MLOD_SIMD_INLINE static V unit(V n, V bind) noexcept {
        const float len = std::sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
        if (!(len > 0.0f)) return bind;
        const float inv = 1.0f / len;
        return V{n.x * inv, n.y * inv, n.z * inv, 0.0f};
    }
    MLOD_SIMD_INLINE static void store4(float* p, V v) noexcept { store3(p, v); }
    MLOD_SIMD_INLINE static void store3(float* p, V v) noexcept {
        p[0] = v.x;
        p[1] = v.y;
        p[2] = v.z;
    }
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend(const float* palette, const uint16_t* j, const float* w, V col[4]) noexcept {
        const float* m = matrixAt(palette, j[0]);
        for (int c = 0; c < 4; ++c) col[c] = C == 1 ? load(m + 4 * c) : mul(load(m + 4 * c), splat(w));
        for (uint32_t s = 1; s < C; ++s) {
            const float* ms = matrixAt(palette, j[s]);
            for (int c = 0; c < 4; ++c) col[c] = madd(load(ms + 4 * c), splat(w + s), col[c]);
        }
    }
};

}  // namespace

void skinScalar(const KernelArgs& args) noexcept { skinSpans<ScalarOps>(args); }

}  // namespace mlod::simd
