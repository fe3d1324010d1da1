// The pose products on AVX2 (-mavx2, no FMA): two columns of a product a register. Each of
// a's columns sits in both halves; a splat inside each half (vpermilps) puts b's column c
// element k in the low half and column c + 1's in the high one, so each 8-float operation
// is the baseline's 4-float one for two columns, in the same order (the same bits).
#include "simd/pose/pose_products.hpp"

#if MLOD_POSE_X86_KERNELS
#include <immintrin.h>

#include "simd/pose/pose_loops.hpp"

namespace mlod::simd {
namespace {

struct Avx2Ops {
    struct Left {
        __m256 c[4];
        __m256 t;  // the affine product's translation term: -0 (adds nothing, keeps a -0) | a3
    };
    static Left left(const float* a) noexcept {
        Left l;
        for (int k = 0; k < 4; ++k) l.c[k] = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(a + 4 * k));
        l.t = _mm256_blend_ps(_mm256_set1_ps(-0.0f), l.c[3], 0xF0);
        return l;
    }
    template <int K>
    static __m256 splat(__m256 b) noexcept {
        return _mm256_permute_ps(b, _MM_SHUFFLE(K, K, K, K));
    }
    static void mul4(const Left& a, const float* b, float* out) noexcept {
        for (int h = 0; h < 2; ++h) {
            const __m256 bc = _mm256_loadu_ps(b + 8 * h);
            const __m256 r = _mm256_add_ps(
                _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a.c[0], splat<0>(bc)), _mm256_mul_ps(a.c[1], splat<1>(bc))),
                              _mm256_mul_ps(a.c[2], splat<2>(bc))),
                _mm256_mul_ps(a.c[3], splat<3>(bc)));
            _mm256_storeu_ps(out + 8 * h, r);
        }
    }
    // One compare per half (elements 3 and 7 of each), not four scalar ones and eight branches.
    static bool affine(const float* b) noexcept {
        const __m256 zero = _mm256_setzero_ps(), last = _mm256_setr_ps(0, 0, 0, 0, 0, 0, 0, 1);
        const int lo = _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(b), zero, _CMP_EQ_OQ));
        const int hi = _mm256_movemask_ps(_mm256_cmp_ps(_mm256_loadu_ps(b + 8), last, _CMP_EQ_OQ));
        return (lo & hi & 0x88) == 0x88;
    }
    static void affineMul(const Left& a, const float* b, float* out) noexcept {
        for (int h = 0; h < 2; ++h) {
            const __m256 bc = _mm256_loadu_ps(b + 8 * h);
            __m256 r =
                _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a.c[0], splat<0>(bc)), _mm256_mul_ps(a.c[1], splat<1>(bc))),
                              _mm256_mul_ps(a.c[2], splat<2>(bc)));
            if (h == 1) r = _mm256_add_ps(r, a.t);
            _mm256_storeu_ps(out + 8 * h, r);
        }
    }
};

constexpr PoseProducts kAvx2 = pose_loops::table<Avx2Ops>();

}  // namespace

const PoseProducts& poseProductsAvx2() noexcept { return kAvx2; }

}  // namespace mlod::simd
#endif
