// The pose products on AVX-512 (-mavx512f): a whole product in one register, each 128-bit
// lane one column. a's columns are broadcast to every lane; an in-lane splat (vpermilps)
// gives lane c b's column c element k; the affine product's translation term is a masked
// add into the last lane. The baseline's operations in its order (the same bits).
#include "simd/pose/pose_products.hpp"

#if MLOD_POSE_X86_KERNELS
#include <immintrin.h>

#include "simd/pose/pose_loops.hpp"

namespace mlod::simd {
namespace {

struct Avx512Ops {
    struct Left {
        __m512 c[4];
    };
    static Left left(const float* a) noexcept {
        Left l;
        // The all-lanes masked forms: GCC 12's unmasked ones pass an "undefined" source that
        // -Wmaybe-uninitialized reports; with the mask full it emits the same instructions.
        for (int k = 0; k < 4; ++k) l.c[k] = _mm512_mask_broadcast_f32x4(_mm512_setzero_ps(), 0xFFFF, _mm_loadu_ps(a + 4 * k));
        return l;
    }
    template <int K>
    static __m512 splat(__m512 b) noexcept {
        return _mm512_mask_permute_ps(b, 0xFFFF, b, _MM_SHUFFLE(K, K, K, K));
    }
    static __m512 sum3(const Left& a, __m512 b) noexcept {
        return _mm512_add_ps(_mm512_add_ps(_mm512_mul_ps(a.c[0], splat<0>(b)), _mm512_mul_ps(a.c[1], splat<1>(b))),
                             _mm512_mul_ps(a.c[2], splat<2>(b)));
    }
    static void mul4(const Left& a, const float* b, float* out) noexcept {
        const __m512 bc = _mm512_loadu_ps(b);
        _mm512_storeu_ps(out, _mm512_add_ps(sum3(a, bc), _mm512_mul_ps(a.c[3], splat<3>(bc))));
    }
    // One compare of elements 3, 7, 11 and 15.
    static bool affine(const float* b) noexcept {
        const __m512 last = _mm512_setr_ps(0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1);
        return (_mm512_cmp_ps_mask(_mm512_loadu_ps(b), last, _CMP_EQ_OQ) & 0x8888) == 0x8888;
    }
    static void affineMul(const Left& a, const float* b, float* out) noexcept {
        const __m512 r = sum3(a, _mm512_loadu_ps(b));
        _mm512_storeu_ps(out, _mm512_mask_add_ps(r, 0xF000, r, a.c[3]));  // column 3 only
    }
};

constexpr PoseProducts kAvx512 = pose_loops::table<Avx512Ops>();

}  // namespace

const PoseProducts& poseProductsAvx512() noexcept { return kAvx512; }

}  // namespace mlod::simd
#endif
