// The parts of the x86 kernels every width shares: 4-float vector ops on __m128 for the
// vertex loop (simd.hpp), and (AVX2 and up) the 8-float position-and-normal transform.
// Included only by skin_sse41.cpp / skin_avx2.cpp / skin_avx512.cpp, each compiled with its
// own flags, so every function here has internal linkage.
#pragma once
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#include <immintrin.h>

namespace mlod::simd {

namespace {

struct X86Ops4 {
    using V = __m128;
    // A one-influence vertex's matrix as it is: four column loads, no blend, no extracts.
    MLOD_SIMD_INLINE static void columns(const float* m, V col[4]) noexcept {
        for (int c = 0; c < 4; ++c) col[c] = _mm_loadu_ps(m + 4 * c);
    }
#if defined(__AVX__)
    MLOD_SIMD_INLINE static V splat(const float* p) noexcept { return _mm_broadcast_ss(p); }  // one load uop
#else
    MLOD_SIMD_INLINE static V splat(const float* p) noexcept { return _mm_load1_ps(p); }
#endif
    // Two loads and in-register shuffles rather than six broadcast loads: the kernels are
    // bound by load ports (palette rows, weights, joints), shuffles have ports to spare.
    template <int K>
    MLOD_SIMD_INLINE static void splats(const float* a, V x[]) noexcept {
#if defined(__AVX__)
        if (K == 3) {  // positions only: three broadcast loads (no shuffles; the loads have room here)
            x[0] = _mm_broadcast_ss(a);
            x[1] = _mm_broadcast_ss(a + 1);
            x[2] = _mm_broadcast_ss(a + 2);
            return;
        }
#endif
        const V p = _mm_loadu_ps(a);  // px py pz nx
        x[0] = _mm_shuffle_ps(p, p, 0x00);
        x[1] = _mm_shuffle_ps(p, p, 0x55);
        x[2] = _mm_shuffle_ps(p, p, 0xAA);
        if (K == 3) return;
        const V q = _mm_loadu_ps(a + 2);  // pz nx ny nz
        x[3] = _mm_shuffle_ps(q, q, 0x55);
        x[4] = _mm_shuffle_ps(q, q, 0xAA);
        x[5] = _mm_shuffle_ps(q, q, 0xFF);
    }
    MLOD_SIMD_INLINE static float sqrt1(float x) noexcept { return _mm_cvtss_f32(_mm_sqrt_ss(_mm_set_ss(x))); }
    MLOD_SIMD_INLINE static V mul(V a, V b) noexcept { return _mm_mul_ps(a, b); }
    MLOD_SIMD_INLINE static V add(V a, V b) noexcept { return _mm_add_ps(a, b); }
    MLOD_SIMD_INLINE static V bindNormal(const float* a) noexcept {
        // nx ny nz from a + 0..2 (a[3] may be the next vertex's px: masked out by unit's dp).
        return _mm_set_ps(0.0f, a[2], a[1], a[0]);
    }
    // n / |n| over xyz with exact sqrt and division (every ISA within 1e-6 of the scalar one);
    // the bind normal where the blended one has zero length.
    MLOD_SIMD_INLINE static V unit(V n, V bind) noexcept {
        const V len = _mm_sqrt_ps(_mm_dp_ps(n, n, 0x7F));
        const V has = _mm_cmpgt_ps(len, _mm_setzero_ps());
        const V inv = _mm_div_ps(_mm_set1_ps(1.0f), _mm_blendv_ps(_mm_set1_ps(1.0f), len, has));
        return _mm_blendv_ps(bind, _mm_mul_ps(n, inv), has);
    }
    MLOD_SIMD_INLINE static void store4(float* p, V v) noexcept { _mm_storeu_ps(p, v); }
    MLOD_SIMD_INLINE static void store3(float* p, V v) noexcept {
        _mm_storel_pi(reinterpret_cast<__m64*>(p), v);
        _mm_store_ss(p + 2, _mm_movehl_ps(v, v));
    }
};

#if defined(__AVX2__) && defined(__FMA__)
// Position and normal of one vertex in 8-float registers, lanes [p | n]:
//     [p | n] = [c0|c0] [px|nx] + ([c1|c1] [py|ny] + ([c2|c2] [pz|nz] + [c3|0]))
// three FMAs where the 4-float form (ColumnVertex) takes six, in ColumnVertex's order
// (the same bits). The kernels are bound by their FMA, shuffle and vector-load ports:
// this form costs 3 FMAs, 3 in-lane-pair permutes of one 8-float attribute load, and
// 4 column duplications (none for a one-influence vertex: its columns are broadcast
// loads). Blend::blend8<C> gives columns 0|1 and 2|3 (each ISA's own blend).
template <class Ops, class Blend>
struct PairVertex {
    template <uint32_t C, NormalMode N>
    MLOD_SIMD_INLINE static void run(const float* palette, const uint16_t* j, const float* w, const float* a, __m128& p,
                                     __m128& n) noexcept {
        if (N == NormalMode::None) {  // positions only: three 4-float FMAs are as cheap
            ColumnVertex<Ops>::template run<C, N>(palette, j, w, a, p, n);
            return;
        }
        __m256 c0, c1, c2, c3;
        if (C == 1) {
            const float* m = matrixAt(palette, j[0]);
            c0 = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(m));
            c1 = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(m + 4));
            c2 = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(m + 8));
            c3 = _mm256_zextps128_ps256(_mm_loadu_ps(m + 12));
        } else {
            __m256 c01, c23;
            Blend::template blend8<C>(palette, j, w, c01, c23);
            c0 = _mm256_permute2f128_ps(c01, c01, 0x00);
            c1 = _mm256_permute2f128_ps(c01, c01, 0x11);
            c2 = _mm256_permute2f128_ps(c23, c23, 0x00);
            c3 = _mm256_permute2f128_ps(c23, c23, 0x81);  // [c3 | 0]
        }
        // px py pz nx ny nz (and 2 floats of the next vertex or the stream's padding).
        const __m256 at = _mm256_loadu_ps(a);
        const __m256 x = _mm256_permutevar8x32_ps(at, _mm256_setr_epi32(0, 0, 0, 0, 3, 3, 3, 3));
        const __m256 y = _mm256_permutevar8x32_ps(at, _mm256_setr_epi32(1, 1, 1, 1, 4, 4, 4, 4));
        const __m256 z = _mm256_permutevar8x32_ps(at, _mm256_setr_epi32(2, 2, 2, 2, 5, 5, 5, 5));
        const __m256 r = _mm256_fmadd_ps(c0, x, _mm256_fmadd_ps(c1, y, _mm256_fmadd_ps(c2, z, c3)));
        p = _mm256_castps256_ps128(r);
        n = _mm256_extractf128_ps(r, 1);
        if (N == NormalMode::Unit) n = Ops::unit(n, Ops::bindNormal(a + 3));
    }
};
#endif

}  // namespace

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
