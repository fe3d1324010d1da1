// SSE4.1 kernel: the shared vertex loop on __m128; the four matrix columns blend one
// register each (multiply, then add: no FMA in SSE4.1).
#include "simd/compact_x86.hpp"
#include "simd/skin_x86.hpp"

#if MLOD_SIMD_X86
#if !defined(__SSE4_1__)
#error "skin_sse41.cpp needs -msse4.1 (simd.cmake sets it for this file only)"
#endif

namespace mlod::simd {

namespace {

struct Sse41Ops : X86Ops4 {
    using Decode = Sse41Decode;  // compact_x86.hpp
    MLOD_SIMD_INLINE static V madd(V a, V b, V c) noexcept { return _mm_add_ps(_mm_mul_ps(a, b), c); }
    template <uint32_t C>
    MLOD_SIMD_INLINE static void blend(const float* palette, const uint16_t* j, const float* w, V col[4]) noexcept {
        const float* m = matrixAt(palette, j[0]);
        if (C == 1) return columns(m, col);
        const V w0 = _mm_load1_ps(w);
        for (int c = 0; c < 4; ++c) col[c] = _mm_mul_ps(_mm_loadu_ps(m + 4 * c), w0);
        for (uint32_t s = 1; s < C; ++s) {
            const float* ms = matrixAt(palette, j[s]);
            const V ws = _mm_load1_ps(w + s);
            for (int c = 0; c < 4; ++c) col[c] = _mm_add_ps(_mm_mul_ps(_mm_loadu_ps(ms + 4 * c), ws), col[c]);
        }
    }
};

}  // namespace

void skinSse41(const KernelArgs& args) noexcept { skinSpans<Sse41Ops>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
