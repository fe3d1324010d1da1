// The parts of the x86 kernels every width shares: 4-float vector ops on __m128 for the
// vertex loop (simd.hpp). Included only by skin_sse41.cpp / skin_avx2.cpp / skin_avx512.cpp,
// each compiled with its own flags, so every function here has internal linkage.
#pragma once
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#include <immintrin.h>

namespace mlod::simd {

namespace {

struct X86Ops4 {
    using V = __m128;
#if defined(__AVX__)
    MLOD_SIMD_INLINE static V splat(const float* p) noexcept { return _mm_broadcast_ss(p); }  // one load uop
#else
    MLOD_SIMD_INLINE static V splat(const float* p) noexcept { return _mm_load1_ps(p); }
#endif
    // Two loads and in-register shuffles rather than six broadcast loads: the kernels are
    // bound by load ports (palette rows, weights, joints), shuffles have ports to spare.
    template <int K>
    MLOD_SIMD_INLINE static void splats(const float* a, V x[]) noexcept {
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

}  // namespace

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
