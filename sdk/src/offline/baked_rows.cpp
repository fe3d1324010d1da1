// The run-time side of baked palettes (baked_palettes.hpp): a re-pose is one lerp of two
// samples' 3x4 rows per joint, transposed into the column-major palette matrix. No
// allocation; the SSE and scalar paths give the same bits (a + t * (b - a), no contraction).
#include <algorithm>

#include "mlod/offline/baked_palettes.hpp"

#if (defined(__SSE2__) || defined(_M_X64)) && !(defined(MLOD_FORCE_SCALAR) && MLOD_FORCE_SCALAR)
#define MLOD_BAKED_SSE 1
#include <xmmintrin.h>
#else
#define MLOD_BAKED_SSE 0
#endif

namespace mlod {

void packBakedRows(const Mat4& m, float* out) noexcept {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) out[r * 4 + c] = m[c][r];
}

void lerpBakedRows(const float* a, const float* b, float t, uint32_t joints, Mat4* out) noexcept {
#if MLOD_BAKED_SSE
    const __m128 w = _mm_set1_ps(t);
    for (uint32_t j = 0; j < joints; ++j, a += kBakedFloatsPerJoint, b += kBakedFloatsPerJoint) {
        __m128 r0 = _mm_loadu_ps(a), r1 = _mm_loadu_ps(a + 4), r2 = _mm_loadu_ps(a + 8);
        r0 = _mm_add_ps(r0, _mm_mul_ps(w, _mm_sub_ps(_mm_loadu_ps(b), r0)));
        r1 = _mm_add_ps(r1, _mm_mul_ps(w, _mm_sub_ps(_mm_loadu_ps(b + 4), r1)));
        r2 = _mm_add_ps(r2, _mm_mul_ps(w, _mm_sub_ps(_mm_loadu_ps(b + 8), r2)));
        __m128 r3 = _mm_setr_ps(0.0f, 0.0f, 0.0f, 1.0f);
        _MM_TRANSPOSE4_PS(r0, r1, r2, r3);  // rows -> columns
        float* m = &out[j][0][0];
        _mm_storeu_ps(m, r0);
        _mm_storeu_ps(m + 4, r1);
        _mm_storeu_ps(m + 8, r2);
        _mm_storeu_ps(m + 12, r3);
    }
#else
    for (uint32_t j = 0; j < joints; ++j, a += kBakedFloatsPerJoint, b += kBakedFloatsPerJoint) {
        Mat4& m = out[j];
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) m[c][r] = a[r * 4 + c] + t * (b[r * 4 + c] - a[r * 4 + c]);
        m[0][3] = m[1][3] = m[2][3] = 0.0f;
        m[3][3] = 1.0f;
    }
#endif
}

uint32_t bakedSampleKey(const BakedClip& clip, uint32_t sample) noexcept {
    return std::min(sample * clip.key_stride, clip.key_count - 1);
}

BakedSample locateBakedSample(const BakedClip& clip, float u) noexcept {
    BakedSample s;
    if (clip.sample_count < 2 || !(u > 0.0f)) return s;  // before the first key: the first sample
    if (u >= static_cast<float>(clip.key_count - 1)) {   // past the last key: the last sample
        s.sample = s.next = clip.sample_count - 1;
        return s;
    }
    uint32_t i = static_cast<uint32_t>(u / static_cast<float>(clip.key_stride));
    i = std::min(i, clip.sample_count - 2);
    const float k0 = static_cast<float>(bakedSampleKey(clip, i));
    const float k1 = static_cast<float>(bakedSampleKey(clip, i + 1));
    s.sample = i;
    s.next = i + 1;
    s.t = std::min(1.0f, std::max(0.0f, (u - k0) / (k1 - k0)));
    return s;
}

}  // namespace mlod
