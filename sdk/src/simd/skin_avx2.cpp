// AVX2+FMA kernel: eight lanes (half a block) at a time. Each lane's 3x4 matrix is
// blended with two 32-byte FMAs per influence; lanes i and i+4 are then paired in one
// register (low/high 128 bits) so one in-lane 4x4 transpose per matrix row gives SoA
// lanes 0..7 directly; transform and normalize eight wide.
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#if !defined(__AVX2__) || !defined(__FMA__)
#error "skin_avx2.cpp needs -mavx2 -mfma (simd.cmake sets them for this file only)"
#endif
#include <immintrin.h>

namespace mlod::simd {

namespace {

constexpr uint32_t kLanes = 8;

// Transposes four (lo | hi) pairs of 4-vectors within each 128-bit half.
inline void transpose4x2(__m256& a, __m256& b, __m256& c, __m256& d) noexcept {
    const __m256 t0 = _mm256_unpacklo_ps(a, b), t1 = _mm256_unpacklo_ps(c, d);
    const __m256 t2 = _mm256_unpackhi_ps(a, b), t3 = _mm256_unpackhi_ps(c, d);
    a = _mm256_shuffle_ps(t0, t1, 0x44);
    b = _mm256_shuffle_ps(t0, t1, 0xEE);
    c = _mm256_shuffle_ps(t2, t3, 0x44);
    d = _mm256_shuffle_ps(t2, t3, 0xEE);
}

// Blends one lane's 3x4 matrix over C influences: rows 0|1 in `a`, row 2 (and the
// zero padding) in `b`; each palette entry is one 64-byte line, two 32-byte loads.
template <uint32_t C>
inline void blendLane(const float* rows, const uint16_t* joints, const float* weights, uint32_t lane, __m256& a,
                      __m256& b) noexcept {
    for (uint32_t s = 0; s < C; ++s) {
        const __m256 w = _mm256_broadcast_ss(weights + s * kBlock + lane);
        const float* r = rows + static_cast<size_t>(joints[s * kBlock + lane]) * kRowFloats;
        a = s == 0 ? _mm256_mul_ps(_mm256_loadu_ps(r), w) : _mm256_fmadd_ps(_mm256_loadu_ps(r), w, a);
        b = s == 0 ? _mm256_mul_ps(_mm256_loadu_ps(r + 8), w) : _mm256_fmadd_ps(_mm256_loadu_ps(r + 8), w, b);
    }
}

// Rows 0..2 of lanes i (low half) and i + 4 (high half).
template <uint32_t C>
inline void blendPair(const float* rows, const uint16_t* joints, const float* weights, uint32_t i,
                      __m256 out[3]) noexcept {
    __m256 a_lo, b_lo, a_hi, b_hi;
    blendLane<C>(rows, joints, weights, i, a_lo, b_lo);
    blendLane<C>(rows, joints, weights, i + 4, a_hi, b_hi);
    out[0] = _mm256_permute2f128_ps(a_lo, a_hi, 0x20);
    out[1] = _mm256_permute2f128_ps(a_lo, a_hi, 0x31);
    out[2] = _mm256_permute2f128_ps(b_lo, b_hi, 0x20);
}

// Eight consecutive vertices into a packed xyz array (stride 12): one 16-byte store per
// vertex in increasing address order, each one's fourth float overwritten by the next;
// the last vertex is stored 8 + 4 bytes so nothing past it is touched.
inline void storeRunPacked(float* p, __m256 x, __m256 y, __m256 z) noexcept {
    __m256 w = _mm256_setzero_ps();
    transpose4x2(x, y, z, w);  // x = (v0 | v4), y = (v1 | v5), z = (v2 | v6), w = (v3 | v7)
    _mm_storeu_ps(p, _mm256_castps256_ps128(x));
    _mm_storeu_ps(p + 3, _mm256_castps256_ps128(y));
    _mm_storeu_ps(p + 6, _mm256_castps256_ps128(z));
    _mm_storeu_ps(p + 9, _mm256_castps256_ps128(w));
    _mm_storeu_ps(p + 12, _mm256_extractf128_ps(x, 1));
    _mm_storeu_ps(p + 15, _mm256_extractf128_ps(y, 1));
    _mm_storeu_ps(p + 18, _mm256_extractf128_ps(z, 1));
    const __m128 last = _mm256_extractf128_ps(w, 1);
    _mm_storel_pi(reinterpret_cast<__m64*>(p + 21), last);
    _mm_store_ss(p + 23, _mm_movehl_ps(last, last));
}

// Eight lanes to their own targets at any stride: transposed in registers to one (x, y, z, 0)
// per vertex, then 8 + 4 bytes per vertex (never the fourth float: it may belong to a
// vertex of another group). Padding lanes are skipped.
inline void storeLanesTransposed(unsigned char* base, size_t stride, const uint32_t* targets, __m256 x, __m256 y,
                                 __m256 z) noexcept {
    __m256 w = _mm256_setzero_ps();
    transpose4x2(x, y, z, w);  // x = (v0 | v4), y = (v1 | v5), z = (v2 | v6), w = (v3 | v7)
    const __m128 v[8] = {_mm256_castps256_ps128(x), _mm256_castps256_ps128(y), _mm256_castps256_ps128(z),
                         _mm256_castps256_ps128(w), _mm256_extractf128_ps(x, 1), _mm256_extractf128_ps(y, 1),
                         _mm256_extractf128_ps(z, 1), _mm256_extractf128_ps(w, 1)};
    for (uint32_t i = 0; i < kLanes; ++i) {
        if (targets[i] == kPadding) continue;
        float* p = reinterpret_cast<float*>(base + static_cast<size_t>(targets[i]) * stride);
        _mm_storel_pi(reinterpret_cast<__m64*>(p), v[i]);
        _mm_store_ss(p + 2, _mm_movehl_ps(v[i], v[i]));
    }
}

template <uint32_t C>
struct Avx2Block {
    static void run(const KernelArgs& args, const BlockView& view) noexcept {
        const float* rows = args.rows;
        const bool normals = args.normals != nullptr;
        const bool packed = args.position_stride == 3 * sizeof(float) && (!normals || args.normal_stride == 3 * sizeof(float));
        for (uint32_t h = 0; h < kBlock; h += kLanes) {
            __m256 m[4][3];
            blendPair<C>(rows, view.joints + h, view.weights + h, 0, m[0]);
            blendPair<C>(rows, view.joints + h, view.weights + h, 1, m[1]);
            blendPair<C>(rows, view.joints + h, view.weights + h, 2, m[2]);
            blendPair<C>(rows, view.joints + h, view.weights + h, 3, m[3]);
            // c[k][e]: element e of matrix row k, lanes 0..7.
            __m256 c[3][4];
            for (int k = 0; k < 3; ++k) {
                c[k][0] = m[0][k];
                c[k][1] = m[1][k];
                c[k][2] = m[2][k];
                c[k][3] = m[3][k];
                transpose4x2(c[k][0], c[k][1], c[k][2], c[k][3]);
            }
            const float* a = view.attributes + h;
            const __m256 px = _mm256_loadu_ps(a), py = _mm256_loadu_ps(a + kBlock),
                         pz = _mm256_loadu_ps(a + 2 * kBlock);
            __m256 out[6] = {};  // normals stay zero (unused) without source normals
            for (int k = 0; k < 3; ++k)
                out[k] = _mm256_fmadd_ps(c[k][2], pz, _mm256_fmadd_ps(c[k][1], py, _mm256_fmadd_ps(c[k][0], px, c[k][3])));
            if (normals) {
                const __m256 nx = _mm256_loadu_ps(a + 3 * kBlock), ny = _mm256_loadu_ps(a + 4 * kBlock),
                             nz = _mm256_loadu_ps(a + 5 * kBlock);
                __m256 n[3];
                for (int k = 0; k < 3; ++k)
                    n[k] = _mm256_fmadd_ps(c[k][2], nz, _mm256_fmadd_ps(c[k][1], ny, _mm256_mul_ps(c[k][0], nx)));
                const __m256 len2 = _mm256_fmadd_ps(n[2], n[2], _mm256_fmadd_ps(n[1], n[1], _mm256_mul_ps(n[0], n[0])));
                const __m256 len = _mm256_sqrt_ps(len2);
                const __m256 has = _mm256_cmp_ps(len, _mm256_setzero_ps(), _CMP_GT_OQ);
                const __m256 safe = _mm256_blendv_ps(_mm256_set1_ps(1.0f), len, has);
                const __m256 src[3] = {nx, ny, nz};
                // One division for the three components (divisions issue slowly; multiplies do not).
                const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), safe);
                for (int k = 0; k < 3; ++k) out[3 + k] = _mm256_blendv_ps(src[k], _mm256_mul_ps(n[k], inv), has);
            }
            // Targets rise within a group, so t[7] == t[0] + 7 means eight consecutive
            // vertices (a padding lane is never within 7 of a real one).
            const uint32_t t0 = view.targets[h];
            if (packed && view.targets[h + kLanes - 1] == t0 + kLanes - 1) {
                storeRunPacked(reinterpret_cast<float*>(args.positions) + 3 * static_cast<size_t>(t0), out[0], out[1], out[2]);
                if (normals)
                    storeRunPacked(reinterpret_cast<float*>(args.normals) + 3 * static_cast<size_t>(t0), out[3], out[4], out[5]);
                continue;
            }
            storeLanesTransposed(args.positions, args.position_stride, view.targets + h, out[0], out[1], out[2]);
            if (normals) storeLanesTransposed(args.normals, args.normal_stride, view.targets + h, out[3], out[4], out[5]);
        }
    }
};

}  // namespace

void skinAvx2(const KernelArgs& args) noexcept { forEachBlock<Avx2Block>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
