// SSE4.1 kernel: four lanes at a time. Each lane's 3x4 matrix is blended row-wise
// (one 16-byte row load per influence and row), the four matrices are transposed to
// SoA, and positions/normals are transformed four lanes wide.
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#if !defined(__SSE4_1__)
#error "skin_sse41.cpp needs -msse4.1 (simd.cmake sets it for this file only)"
#endif
#include <smmintrin.h>

namespace mlod::simd {

namespace {

constexpr uint32_t kLanes = 4;

template <uint32_t C>
struct Sse41Block {
    static void run(const KernelArgs& args, const BlockView& view) noexcept {
        const float* rows = args.rows;
        const bool normals = args.normals != nullptr;
        alignas(16) float soa[6 * kLanes];
        for (uint32_t q = 0; q < kBlock; q += kLanes) {
            __m128 m[kLanes][3];
            for (uint32_t i = 0; i < kLanes; ++i) {
                for (uint32_t s = 0; s < C; ++s) {
                    const __m128 w = _mm_set1_ps(view.weights[s * kBlock + q + i]);
                    const float* r = rows + static_cast<size_t>(view.joints[s * kBlock + q + i]) * kRowFloats;
                    for (int k = 0; k < 3; ++k) {
                        const __m128 p = _mm_mul_ps(_mm_loadu_ps(r + 4 * k), w);
                        m[i][k] = s == 0 ? p : _mm_add_ps(m[i][k], p);
                    }
                }
            }
            // Row k of the four lanes -> its four components, one lane each.
            __m128 c[3][4];
            for (int k = 0; k < 3; ++k) {
                c[k][0] = m[0][k];
                c[k][1] = m[1][k];
                c[k][2] = m[2][k];
                c[k][3] = m[3][k];
                _MM_TRANSPOSE4_PS(c[k][0], c[k][1], c[k][2], c[k][3]);
            }
            const float* a = view.attributes + q;
            const __m128 px = _mm_loadu_ps(a), py = _mm_loadu_ps(a + kBlock), pz = _mm_loadu_ps(a + 2 * kBlock);
            for (int k = 0; k < 3; ++k) {
                const __m128 v = _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(c[k][0], px), _mm_mul_ps(c[k][1], py)),
                                                       _mm_mul_ps(c[k][2], pz)),
                                            c[k][3]);
                _mm_store_ps(soa + k * kLanes, v);
            }
            if (normals) {
                const __m128 nx = _mm_loadu_ps(a + 3 * kBlock), ny = _mm_loadu_ps(a + 4 * kBlock),
                             nz = _mm_loadu_ps(a + 5 * kBlock);
                __m128 n[3];
                for (int k = 0; k < 3; ++k)
                    n[k] = _mm_add_ps(_mm_add_ps(_mm_mul_ps(c[k][0], nx), _mm_mul_ps(c[k][1], ny)),
                                      _mm_mul_ps(c[k][2], nz));
                const __m128 len2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(n[0], n[0]), _mm_mul_ps(n[1], n[1])),
                                               _mm_mul_ps(n[2], n[2]));
                const __m128 len = _mm_sqrt_ps(len2);
                const __m128 has = _mm_cmpgt_ps(len, _mm_setzero_ps());
                const __m128 safe = _mm_blendv_ps(_mm_set1_ps(1.0f), len, has);
                const __m128 src[3] = {nx, ny, nz};
                const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), safe);  // one division for three components
                for (int k = 0; k < 3; ++k)
                    _mm_store_ps(soa + (3 + k) * kLanes, _mm_blendv_ps(src[k], _mm_mul_ps(n[k], inv), has));
            }
            storeLanes(args, view.targets + q, kLanes, soa);
        }
    }
};

}  // namespace

void skinSse41(const KernelArgs& args) noexcept { forEachBlock<Sse41Block>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
