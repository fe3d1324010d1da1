// AVX-512F kernel: a whole block (16 lanes) at a time. A palette entry is one zmm
// (rows 0..2 + padding), so each influence is one broadcast and one FMA per lane;
// 128-bit chunk shuffles gather lanes i, i+4, i+8, i+12 of each matrix row and an
// in-chunk 4x4 transpose gives SoA lanes 0..15. Runs of 16 consecutive vertices into
// packed xyz are written as exact AoS with two-source permutes (3 stores per attribute).
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#if !defined(__AVX512F__)
#error "skin_avx512.cpp needs -mavx512f (simd.cmake sets it for this file only)"
#endif
#include <immintrin.h>

// GCC 12 reports its own _mm512_undefined_ps() inside the intrinsics as uninitialized.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace mlod::simd {

namespace {

constexpr uint32_t kLanes = 16;

inline void transpose4x4(__m512& a, __m512& b, __m512& c, __m512& d) noexcept {
    const __m512 t0 = _mm512_unpacklo_ps(a, b), t1 = _mm512_unpacklo_ps(c, d);
    const __m512 t2 = _mm512_unpackhi_ps(a, b), t3 = _mm512_unpackhi_ps(c, d);
    a = _mm512_shuffle_ps(t0, t1, 0x44);
    b = _mm512_shuffle_ps(t0, t1, 0xEE);
    c = _mm512_shuffle_ps(t2, t3, 0x44);
    d = _mm512_shuffle_ps(t2, t3, 0xEE);
}

template <uint32_t C>
inline __m512 blendLane(const float* rows, const uint16_t* joints, const float* weights, uint32_t lane) noexcept {
    __m512 m = _mm512_setzero_ps();
    for (uint32_t s = 0; s < C; ++s) {
        const __m512 w = _mm512_set1_ps(weights[s * kBlock + lane]);
        const __m512 r = _mm512_loadu_ps(rows + static_cast<size_t>(joints[s * kBlock + lane]) * kRowFloats);
        m = s == 0 ? _mm512_mul_ps(r, w) : _mm512_fmadd_ps(r, w, m);
    }
    return m;
}

// Permute indices for packed xyz of 16 consecutive vertices: out[j] = (x, y, z)[j % 3]
// of vertex j / 3; pick_xy takes x or y, pick_z then takes z (or keeps the element).
struct AosIndexTable {
    int32_t pick_xy[3][16];
    int32_t pick_z[3][16];
};

constexpr AosIndexTable makeAosIndexTable() {
    AosIndexTable t{};
    for (int o = 0; o < 3; ++o)
        for (int e = 0; e < 16; ++e) {
            const int j = 16 * o + e, v = j / 3, c = j % 3;
            t.pick_xy[o][e] = c == 0 ? v : (c == 1 ? 16 + v : 0);
            t.pick_z[o][e] = c == 2 ? 16 + v : e;
        }
    return t;
}

alignas(64) constexpr AosIndexTable kAosIndex = makeAosIndexTable();

inline void storeRunPacked(float* p, __m512 x, __m512 y, __m512 z) noexcept {
    for (int o = 0; o < 3; ++o) {
        const __m512 xy = _mm512_permutex2var_ps(x, _mm512_loadu_si512(kAosIndex.pick_xy[o]), y);
        _mm512_storeu_ps(p + 16 * o, _mm512_permutex2var_ps(xy, _mm512_loadu_si512(kAosIndex.pick_z[o]), z));
    }
}

// Eight consecutive vertices (one 256-bit half) into packed xyz: 16-byte stores in
// increasing address order (each fourth float overwritten by the next), the last 8 + 4.
inline void storeRun8Packed(float* p, __m256 x, __m256 y, __m256 z) noexcept {
    __m256 w = _mm256_setzero_ps();
    const __m256 t0 = _mm256_unpacklo_ps(x, y), t1 = _mm256_unpacklo_ps(z, w);
    const __m256 t2 = _mm256_unpackhi_ps(x, y), t3 = _mm256_unpackhi_ps(z, w);
    x = _mm256_shuffle_ps(t0, t1, 0x44);  // (v0 | v4)
    y = _mm256_shuffle_ps(t0, t1, 0xEE);  // (v1 | v5)
    z = _mm256_shuffle_ps(t2, t3, 0x44);
    w = _mm256_shuffle_ps(t2, t3, 0xEE);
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

inline __m256 half(__m512 v, int h) noexcept {
    return h == 0 ? _mm512_castps512_ps256(v) : _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(v), 1));
}

template <uint32_t C>
struct Avx512Block {
    static void run(const KernelArgs& args, const BlockView& view) noexcept {
        const float* rows = args.rows;
        const bool normals = args.normals != nullptr;
        __m512 c[3][4];
        for (uint32_t i = 0; i < 4; ++i) {
            const __m512 m0 = blendLane<C>(rows, view.joints, view.weights, i);
            const __m512 m1 = blendLane<C>(rows, view.joints, view.weights, i + 4);
            const __m512 m2 = blendLane<C>(rows, view.joints, view.weights, i + 8);
            const __m512 m3 = blendLane<C>(rows, view.joints, view.weights, i + 12);
            const __m512 t0 = _mm512_shuffle_f32x4(m0, m1, _MM_SHUFFLE(1, 0, 1, 0));
            const __m512 t1 = _mm512_shuffle_f32x4(m2, m3, _MM_SHUFFLE(1, 0, 1, 0));
            const __m512 t2 = _mm512_shuffle_f32x4(m0, m1, _MM_SHUFFLE(3, 2, 3, 2));
            const __m512 t3 = _mm512_shuffle_f32x4(m2, m3, _MM_SHUFFLE(3, 2, 3, 2));
            c[0][i] = _mm512_shuffle_f32x4(t0, t1, _MM_SHUFFLE(2, 0, 2, 0));  // row 0 of lanes i, i+4, i+8, i+12
            c[1][i] = _mm512_shuffle_f32x4(t0, t1, _MM_SHUFFLE(3, 1, 3, 1));
            c[2][i] = _mm512_shuffle_f32x4(t2, t3, _MM_SHUFFLE(2, 0, 2, 0));
        }
        for (int k = 0; k < 3; ++k) transpose4x4(c[k][0], c[k][1], c[k][2], c[k][3]);  // c[k][e]: lanes 0..15

        const float* a = view.attributes;
        const __m512 px = _mm512_loadu_ps(a), py = _mm512_loadu_ps(a + kBlock), pz = _mm512_loadu_ps(a + 2 * kBlock);
        __m512 out[6];
        for (int k = 0; k < 3; ++k)
            out[k] = _mm512_fmadd_ps(c[k][2], pz, _mm512_fmadd_ps(c[k][1], py, _mm512_fmadd_ps(c[k][0], px, c[k][3])));
        if (normals) {
            const __m512 nx = _mm512_loadu_ps(a + 3 * kBlock), ny = _mm512_loadu_ps(a + 4 * kBlock),
                         nz = _mm512_loadu_ps(a + 5 * kBlock);
            __m512 n[3];
            for (int k = 0; k < 3; ++k)
                n[k] = _mm512_fmadd_ps(c[k][2], nz, _mm512_fmadd_ps(c[k][1], ny, _mm512_mul_ps(c[k][0], nx)));
            const __m512 len = _mm512_sqrt_ps(
                _mm512_fmadd_ps(n[2], n[2], _mm512_fmadd_ps(n[1], n[1], _mm512_mul_ps(n[0], n[0]))));
            const __mmask16 has = _mm512_cmp_ps_mask(len, _mm512_setzero_ps(), _CMP_GT_OQ);
            const __m512 src[3] = {nx, ny, nz};
            const __m512 inv = _mm512_maskz_div_ps(has, _mm512_set1_ps(1.0f), len);  // one division for three
            for (int k = 0; k < 3; ++k) out[3 + k] = _mm512_mask_mul_ps(src[k], has, n[k], inv);
        }
        const bool packed =
            args.position_stride == 3 * sizeof(float) && (!normals || args.normal_stride == 3 * sizeof(float));
        const uint32_t t0 = view.targets[0];
        if (packed && view.targets[kLanes - 1] == t0 + kLanes - 1) {  // 16 consecutive vertices
            storeRunPacked(reinterpret_cast<float*>(args.positions) + 3 * static_cast<size_t>(t0), out[0], out[1], out[2]);
            if (normals)
                storeRunPacked(reinterpret_cast<float*>(args.normals) + 3 * static_cast<size_t>(t0), out[3], out[4], out[5]);
            return;
        }
        // Otherwise per half: eight consecutive vertices still go out as vectors.
        for (int h = 0; h < 2; ++h) {
            const uint32_t* targets = view.targets + 8 * h;
            const uint32_t first = targets[0];
            if (packed && targets[7] == first + 7) {
                storeRun8Packed(reinterpret_cast<float*>(args.positions) + 3 * static_cast<size_t>(first),
                                half(out[0], h), half(out[1], h), half(out[2], h));
                if (normals)
                    storeRun8Packed(reinterpret_cast<float*>(args.normals) + 3 * static_cast<size_t>(first),
                                    half(out[3], h), half(out[4], h), half(out[5], h));
                continue;
            }
            alignas(32) float soa[6 * 8];
            for (int k = 0; k < (normals ? 6 : 3); ++k) _mm256_store_ps(soa + k * 8, half(out[k], h));
            storeLanes(args, targets, 8, soa);
        }
    }
};

}  // namespace

void skinAvx512(const KernelArgs& args) noexcept { forEachBlock<Avx512Block>(args); }

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
