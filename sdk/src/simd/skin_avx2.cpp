// AVX2+FMA kernel: each vertex's matrix blended as two 8-float registers (columns 0|1
// and 2|3: two FMAs per influence, no transpose), then position and normal together in
// 8-float registers (skin_x86.hpp PairVertex); positions alone (no normals) are
// transformed, then blended, two vertices at a time, with held joints (PairVertex).
#include "simd/compact_x86.hpp"
#include "simd/skin_x86.hpp"

#if MLOD_SIMD_X86
#if !defined(__AVX2__) || !defined(__FMA__)
#error "skin_avx2.cpp needs -mavx2 -mfma (simd.cmake sets them for this file only)"
#endif
#include <immintrin.h>

namespace mlod::simd {

namespace {

struct Avx2Blend {
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend8(const float* palette, const uint16_t* j, const float* w, __m256& a,
                                        __m256& b) noexcept {
        const float* m = matrixAt(palette, j[0]);
        if (C == 1) {
            a = _mm256_loadu_ps(m);
            b = _mm256_loadu_ps(m + 8);
            return;
        }
        const __m256 w0 = _mm256_broadcast_ss(w);
        a = _mm256_mul_ps(_mm256_loadu_ps(m), w0);
        b = _mm256_mul_ps(_mm256_loadu_ps(m + 8), w0);
        for (uint32_t s = 1; s < C; ++s) {
            const float* ms = matrixAt(palette, j[s]);
            const __m256 ws = _mm256_broadcast_ss(w + s);
            a = _mm256_fmadd_ps(_mm256_loadu_ps(ms), ws, a);
            b = _mm256_fmadd_ps(_mm256_loadu_ps(ms + 8), ws, b);
        }
    }
};

struct Avx2Ops : X86Ops4 {
    using Decode = Avx2Decode;  // compact_x86.hpp
    MLOD_SIMD_INLINE static V madd(V a, V b, V c) noexcept { return _mm_fmadd_ps(a, b, c); }
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend(const float* palette, const uint16_t* j, const float* w, V col[4]) noexcept {
        if (C == 1) return columns(matrixAt(palette, j[0]), col);
        __m256 a, b;
        Avx2Blend::blend8<C>(palette, j, w, a, b);
        col[0] = _mm256_castps256_ps128(a);
        col[1] = _mm256_extractf128_ps(a, 1);
        col[2] = _mm256_castps256_ps128(b);
        col[3] = _mm256_extractf128_ps(b, 1);
    }
};

}  // namespace

void skinAvx2(const KernelArgs& args) noexcept { skinSpans<Avx2Ops, PairVertex<Avx2Ops, Avx2Blend, true>>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
