// AVX-512F+VL kernel: each vertex's whole 4x4 palette matrix blended in one 16-float
// register (one load and one FMA per influence), then position and normal together in
// 8-float registers (skin_x86.hpp PairVertex; two vertices share their column shuffles);
// positions alone (no normals) are transformed, then blended, two vertices at a time, with
// held joints, as with AVX2.
#include "simd/skin_x86.hpp"

#if MLOD_SIMD_X86
#if !defined(__AVX512F__) || !defined(__AVX512VL__) || !defined(__FMA__)
#error "skin_avx512.cpp needs -mavx512f -mavx512vl -mfma (simd.cmake sets them for this file only)"
#endif
#include <immintrin.h>

// GCC 12's _mm512_extractf32x4_ps passes _mm_undefined_ps() as its merge source and then
// warns that it is uninitialized (a false positive: no mask, nothing merged).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif

#include "simd/compact_x86.hpp"

namespace mlod::simd {

namespace {

// The whole 4x4 palette matrix in one 16-float register: one load and one FMA per
// influence (half AVX2's), then split into columns 0|1 and 2|3 for the shared transform.
struct Avx512Blend {
    template <uint32_t C>
    MLOD_SIMD_INLINE static __m512 blend16(const float* palette, const uint16_t* j, const float* w) noexcept {
        __m512 m = _mm512_loadu_ps(matrixAt(palette, j[0]));
        if (C > 1) {
            m = _mm512_mul_ps(m, _mm512_set1_ps(w[0]));
            for (uint32_t s = 1; s < C; ++s)
                m = _mm512_fmadd_ps(_mm512_loadu_ps(matrixAt(palette, j[s])), _mm512_set1_ps(w[s]), m);
        }
        return m;
    }
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend8(const float* palette, const uint16_t* j, const float* w, __m256& a,
                                        __m256& b) noexcept {
        const __m512 m = blend16<C>(palette, j, w);
        a = _mm512_castps512_ps256(m);
        b = _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(m), 1));  // F only (no DQ)
    }
};

struct Avx512Ops : X86Ops4 {
    using Decode = Avx512Decode;  // compact_x86.hpp
    MLOD_SIMD_INLINE static V madd(V a, V b, V c) noexcept { return _mm_fmadd_ps(a, b, c); }
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend(const float* palette, const uint16_t* j, const float* w, V col[4]) noexcept {
        if (C == 1) return columns(matrixAt(palette, j[0]), col);
        const __m512 m = Avx512Blend::blend16<C>(palette, j, w);
        col[0] = _mm512_castps512_ps128(m);
        col[1] = _mm512_extractf32x4_ps(m, 1);
        col[2] = _mm512_extractf32x4_ps(m, 2);
        col[3] = _mm512_extractf32x4_ps(m, 3);
    }
};

}  // namespace

void skinAvx512(const KernelArgs& args) noexcept { skinSpans<Avx512Ops, PairVertex<Avx512Ops, Avx512Blend, true, true>>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
