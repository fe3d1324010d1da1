// The x86 decode lanes of the compact stream (simd.hpp decodeGroup: the arithmetic every
// ISA shares): SSE4.1 on 4 vertices, AVX2 on 8, AVX-512 on 16. Each `Decode` gathers W
// records' five shorts into int32 lanes and scatters W decoded vertices into the stage the
// kernels read (8 floats a vertex), with in-lane shuffles and one lane permute per vertex
// (4 vertices per 128-bit lane):
//   load:  records m = 0..3 of each lane's 4 (16 bytes each; the last group of a call
//          exactly 10, kSafe) -> 16-bit unpacks (qx qy qz | u v) -> widened
//          (positions zero-extended, the octahedral pair sign-extended);
//   store: [px py pz nx] of the 4 (a 4x4 transpose) and [ny nz 0 0], each vertex's two
//          halves then joined into its 32-byte entry (AVX2 and up).
// Included only by the ISA files (compiled with their own flags), so everything here has
// internal linkage. A NEON Decode would be the same two functions on 128-bit registers
// (vuzp/vzip for the unpacks).
#pragma once
#include "simd/simd.hpp"

#if MLOD_SIMD_X86
#include <immintrin.h>

namespace mlod::simd {

namespace {

// Record m of a group whose first n are real (later ones repeat the n-th).
MLOD_SIMD_INLINE const uint16_t* recordAt(const uint16_t* q, uint32_t m, uint32_t n) noexcept {
    return q + kCompactAttributeShorts * (m < n ? m : n - 1);
}

// One record's 5 shorts in lanes 0..4 of a register: 16 bytes (6 of the next record), or
// kSafe, exactly its 10 (the stream may end after it).
template <bool kSafe>
MLOD_SIMD_INLINE __m128i loadRecord(const uint16_t* r) noexcept {
    if (!kSafe) return _mm_loadu_si128(reinterpret_cast<const __m128i*>(r));
    return _mm_insert_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(r)), r[4], 4);
}

// The in-lane shuffles shared by the widths, as overloads on the register type.
MLOD_SIMD_INLINE __m128i unpackLo16(__m128i a, __m128i b) noexcept { return _mm_unpacklo_epi16(a, b); }
MLOD_SIMD_INLINE __m128i unpackHi16(__m128i a, __m128i b) noexcept { return _mm_unpackhi_epi16(a, b); }
MLOD_SIMD_INLINE __m128i unpackLo32(__m128i a, __m128i b) noexcept { return _mm_unpacklo_epi32(a, b); }
MLOD_SIMD_INLINE __m128i unpackHi32(__m128i a, __m128i b) noexcept { return _mm_unpackhi_epi32(a, b); }
MLOD_SIMD_INLINE __m128i sra16(__m128i a) noexcept { return _mm_srai_epi32(a, 16); }
MLOD_SIMD_INLINE __m128i zeroI(__m128i) noexcept { return _mm_setzero_si128(); }
MLOD_SIMD_INLINE __m128 unpackLo(__m128 a, __m128 b) noexcept { return _mm_unpacklo_ps(a, b); }
MLOD_SIMD_INLINE __m128 unpackHi(__m128 a, __m128 b) noexcept { return _mm_unpackhi_ps(a, b); }
template <int kImm>
MLOD_SIMD_INLINE __m128 shuffle(__m128 a, __m128 b) noexcept { return _mm_shuffle_ps(a, b, kImm); }
#if defined(__AVX2__)
MLOD_SIMD_INLINE __m256i unpackLo16(__m256i a, __m256i b) noexcept { return _mm256_unpacklo_epi16(a, b); }
MLOD_SIMD_INLINE __m256i unpackHi16(__m256i a, __m256i b) noexcept { return _mm256_unpackhi_epi16(a, b); }
MLOD_SIMD_INLINE __m256i unpackLo32(__m256i a, __m256i b) noexcept { return _mm256_unpacklo_epi32(a, b); }
MLOD_SIMD_INLINE __m256i unpackHi32(__m256i a, __m256i b) noexcept { return _mm256_unpackhi_epi32(a, b); }
MLOD_SIMD_INLINE __m256i sra16(__m256i a) noexcept { return _mm256_srai_epi32(a, 16); }
MLOD_SIMD_INLINE __m256i zeroI(__m256i) noexcept { return _mm256_setzero_si256(); }
MLOD_SIMD_INLINE __m256 unpackLo(__m256 a, __m256 b) noexcept { return _mm256_unpacklo_ps(a, b); }
MLOD_SIMD_INLINE __m256 unpackHi(__m256 a, __m256 b) noexcept { return _mm256_unpackhi_ps(a, b); }
template <int kImm>
MLOD_SIMD_INLINE __m256 shuffle(__m256 a, __m256 b) noexcept { return _mm256_shuffle_ps(a, b, kImm); }
#endif

// r[m] holds, in each 128-bit lane, the 8 shorts at record m of that lane's 4 vertices.
// Out: per lane, the 4 vertices' qx qy qz (zero-extended) and u v (sign-extended) in order.
template <class R>
MLOD_SIMD_INLINE void unpackRecords(const R r[4], R& qx, R& qy, R& qz, R& u, R& v) noexcept {
    const R a0 = unpackLo16(r[0], r[1]);  // x0 x1 y0 y1 z0 z1 u0 u1
    const R a1 = unpackLo16(r[2], r[3]);  // x2 x3 y2 y3 z2 z3 u2 u3
    const R h0 = unpackHi16(r[0], r[1]);  // v0 v1 ..
    const R h1 = unpackHi16(r[2], r[3]);  // v2 v3 ..
    const R xy = unpackLo32(a0, a1);      // x0 x1 x2 x3 y0 y1 y2 y3
    const R zu = unpackHi32(a0, a1);      // z0 z1 z2 z3 u0 u1 u2 u3
    const R vv = unpackLo32(h0, h1);      // v0 v1 v2 v3 ..
    const R zero = zeroI(xy);
    qx = unpackLo16(xy, zero);
    qy = unpackHi16(xy, zero);
    qz = unpackLo16(zu, zero);
    u = sra16(unpackHi16(zero, zu));  // the short in each int32's high half, shifted down with its sign
    v = sra16(unpackLo16(zero, vv));
}

// Per lane, the 4 vertices' stage entries: vertex k is lo[k] (px py pz nx), hi[k] (ny nz 0 0).
template <class F>
MLOD_SIMD_INLINE void transposeVertices(F px, F py, F pz, F nx, F ny, F nz, F zero, F lo[4], F hi[4]) noexcept {
    constexpr int kLow = _MM_SHUFFLE(1, 0, 1, 0), kHigh = _MM_SHUFFLE(3, 2, 3, 2);
    const F t0 = unpackLo(px, py), t1 = unpackHi(px, py);  // px0 py0 px1 py1 | px2 py2 px3 py3
    const F t2 = unpackLo(pz, nx), t3 = unpackHi(pz, nx);  // pz0 nx0 pz1 nx1 | pz2 nx2 pz3 nx3
    const F u0 = unpackLo(ny, nz), u1 = unpackHi(ny, nz);  // ny0 nz0 ny1 nz1 | ny2 nz2 ny3 nz3
    lo[0] = shuffle<kLow>(t0, t2), lo[1] = shuffle<kHigh>(t0, t2);
    lo[2] = shuffle<kLow>(t1, t3), lo[3] = shuffle<kHigh>(t1, t3);
    hi[0] = shuffle<kLow>(u0, zero), hi[1] = shuffle<kHigh>(u0, zero);
    hi[2] = shuffle<kLow>(u1, zero), hi[3] = shuffle<kHigh>(u1, zero);
}

// The lane-wise arithmetic of decodeGroup, per register width.
struct X86DecodeMath4 {
    using F = __m128;
    using I = __m128i;
    MLOD_SIMD_INLINE static F set1(float x) noexcept { return _mm_set1_ps(x); }
    MLOD_SIMD_INLINE static F cvt(I x) noexcept { return _mm_cvtepi32_ps(x); }
    MLOD_SIMD_INLINE static F add(F a, F b) noexcept { return _mm_add_ps(a, b); }
    MLOD_SIMD_INLINE static F sub(F a, F b) noexcept { return _mm_sub_ps(a, b); }
    MLOD_SIMD_INLINE static F mul(F a, F b) noexcept { return _mm_mul_ps(a, b); }
    MLOD_SIMD_INLINE static F div(F a, F b) noexcept { return _mm_div_ps(a, b); }
    MLOD_SIMD_INLINE static F sqrt(F x) noexcept { return _mm_sqrt_ps(x); }
    MLOD_SIMD_INLINE static F max(F a, F b) noexcept { return _mm_max_ps(a, b); }
    MLOD_SIMD_INLINE static F abs(F x) noexcept { return _mm_andnot_ps(_mm_set1_ps(-0.0f), x); }
    MLOD_SIMD_INLINE static F neg(F x) noexcept { return _mm_xor_ps(_mm_set1_ps(-0.0f), x); }
    MLOD_SIMD_INLINE static F foldAdd(F x, F t) noexcept {
        return _mm_add_ps(x, _mm_blendv_ps(t, neg(t), _mm_cmpge_ps(x, _mm_setzero_ps())));
    }
};

// SSE4.1: 4 vertices, one 128-bit lane.
struct Sse41Decode : X86DecodeMath4 {
    static constexpr uint32_t W = 4;
    template <bool kSafe>
    MLOD_SIMD_INLINE static void load(const uint16_t* q, uint32_t n, I& qx, I& qy, I& qz, I& u, I& v) noexcept {
        I r[4];
        for (uint32_t m = 0; m < 4; ++m) r[m] = loadRecord<kSafe>(recordAt(q, m, n));
        unpackRecords(r, qx, qy, qz, u, v);
    }
    MLOD_SIMD_INLINE static void store(float* a, F px, F py, F pz, F nx, F ny, F nz) noexcept {
        F lo[4], hi[4];
        transposeVertices(px, py, pz, nx, ny, nz, _mm_setzero_ps(), lo, hi);
        for (int k = 0; k < 4; ++k) {
            _mm_storeu_ps(a + kCompactStageFloats * k, lo[k]);
            _mm_storeu_ps(a + kCompactStageFloats * k + 4, hi[k]);
        }
    }
    MLOD_SIMD_INLINE static F weights(const uint8_t* q) noexcept {
        int32_t bytes;
        __builtin_memcpy(&bytes, q, 4);
        return _mm_mul_ps(_mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(bytes))), _mm_set1_ps(kCompactWeightScale));
    }
    MLOD_SIMD_INLINE static void storeWeights(float* w, F x) noexcept { _mm_storeu_ps(w, x); }
};

#if defined(__AVX2__)
struct X86DecodeMath8 {
    using F = __m256;
    using I = __m256i;
    MLOD_SIMD_INLINE static F set1(float x) noexcept { return _mm256_set1_ps(x); }
    MLOD_SIMD_INLINE static F cvt(I x) noexcept { return _mm256_cvtepi32_ps(x); }
    MLOD_SIMD_INLINE static F add(F a, F b) noexcept { return _mm256_add_ps(a, b); }
    MLOD_SIMD_INLINE static F sub(F a, F b) noexcept { return _mm256_sub_ps(a, b); }
    MLOD_SIMD_INLINE static F mul(F a, F b) noexcept { return _mm256_mul_ps(a, b); }
    MLOD_SIMD_INLINE static F div(F a, F b) noexcept { return _mm256_div_ps(a, b); }
    MLOD_SIMD_INLINE static F sqrt(F x) noexcept { return _mm256_sqrt_ps(x); }
    MLOD_SIMD_INLINE static F max(F a, F b) noexcept { return _mm256_max_ps(a, b); }
    MLOD_SIMD_INLINE static F abs(F x) noexcept { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), x); }
    MLOD_SIMD_INLINE static F neg(F x) noexcept { return _mm256_xor_ps(_mm256_set1_ps(-0.0f), x); }
    MLOD_SIMD_INLINE static F foldAdd(F x, F t) noexcept {
        return _mm256_add_ps(x, _mm256_blendv_ps(t, neg(t), _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_GE_OQ)));
    }
};

// AVX2: 8 vertices, 4 per 128-bit lane (vertices 0-3 low, 4-7 high).
struct Avx2Decode : X86DecodeMath8 {
    static constexpr uint32_t W = 8;
    // Records m and 4 + m in one register.
    template <bool kSafe>
    MLOD_SIMD_INLINE static void load(const uint16_t* q, uint32_t n, I& qx, I& qy, I& qz, I& u, I& v) noexcept {
        I r[4];
        for (uint32_t m = 0; m < 4; ++m)
            r[m] = _mm256_inserti128_si256(_mm256_castsi128_si256(loadRecord<kSafe>(recordAt(q, m, n))),
                                           loadRecord<kSafe>(recordAt(q, 4 + m, n)), 1);
        unpackRecords(r, qx, qy, qz, u, v);
    }
    // The low lanes hold vertices 0-3, the high lanes 4-7: one 32-byte store per vertex.
    MLOD_SIMD_INLINE static void store(float* a, F px, F py, F pz, F nx, F ny, F nz) noexcept {
        F lo[4], hi[4];
        transposeVertices(px, py, pz, nx, ny, nz, _mm256_setzero_ps(), lo, hi);
        for (int k = 0; k < 4; ++k) {
            _mm256_storeu_ps(a + kCompactStageFloats * k, _mm256_permute2f128_ps(lo[k], hi[k], 0x20));
            _mm256_storeu_ps(a + kCompactStageFloats * (4 + k), _mm256_permute2f128_ps(lo[k], hi[k], 0x31));
        }
    }
    MLOD_SIMD_INLINE static F weights(const uint8_t* q) noexcept {
        const __m128i b = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(q));
        return _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(b)), _mm256_set1_ps(kCompactWeightScale));
    }
    MLOD_SIMD_INLINE static void storeWeights(float* w, F x) noexcept { _mm256_storeu_ps(w, x); }
};
#endif

#if defined(__AVX512F__) && defined(__AVX512VL__)
struct X86DecodeMath16 {
    using F = __m512;
    using I = __m512i;
    MLOD_SIMD_INLINE static F set1(float x) noexcept { return _mm512_set1_ps(x); }
    MLOD_SIMD_INLINE static F cvt(I x) noexcept { return _mm512_cvtepi32_ps(x); }
    MLOD_SIMD_INLINE static F add(F a, F b) noexcept { return _mm512_add_ps(a, b); }
    MLOD_SIMD_INLINE static F sub(F a, F b) noexcept { return _mm512_sub_ps(a, b); }
    MLOD_SIMD_INLINE static F mul(F a, F b) noexcept { return _mm512_mul_ps(a, b); }
    MLOD_SIMD_INLINE static F div(F a, F b) noexcept { return _mm512_div_ps(a, b); }
    MLOD_SIMD_INLINE static F sqrt(F x) noexcept { return _mm512_sqrt_ps(x); }
    MLOD_SIMD_INLINE static F max(F a, F b) noexcept { return _mm512_max_ps(a, b); }
    // Sign-bit logic as integers: the float forms of and/xor are AVX-512DQ, the kernel needs F only.
    MLOD_SIMD_INLINE static F abs(F x) noexcept {
        return _mm512_castsi512_ps(_mm512_and_si512(_mm512_castps_si512(x), _mm512_set1_epi32(0x7FFFFFFF)));
    }
    MLOD_SIMD_INLINE static F neg(F x) noexcept {
        return _mm512_castsi512_ps(_mm512_xor_si512(_mm512_castps_si512(x), _mm512_set1_epi32(INT32_MIN)));
    }
    MLOD_SIMD_INLINE static F foldAdd(F x, F t) noexcept {
        return _mm512_add_ps(x, _mm512_mask_blend_ps(_mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_GE_OQ), t, neg(t)));
    }
};

// AVX-512F: 16 vertices in the arithmetic; the records and the stores go through AVX2's
// 8-vertex shuffles (the 16-bit unpacks on 512-bit registers are AVX-512BW, which the
// kernel does not require).
struct Avx512Decode : X86DecodeMath16 {
    static constexpr uint32_t W = 16;
    MLOD_SIMD_INLINE static I join(__m256i lo, __m256i hi) noexcept {
        return _mm512_inserti64x4(_mm512_castsi256_si512(lo), hi, 1);
    }
    template <bool kSafe>
    MLOD_SIMD_INLINE static void load(const uint16_t* q, uint32_t n, I& qx, I& qy, I& qz, I& u, I& v) noexcept {
        __m256i lo[5], hi[5];
        // The high 8 repeat the last real record when n <= 8.
        Avx2Decode::load<kSafe>(q, n < 8 ? n : 8, lo[0], lo[1], lo[2], lo[3], lo[4]);
        Avx2Decode::load<kSafe>(n > 8 ? q + 8 * kCompactAttributeShorts : recordAt(q, n - 1, n), n > 8 ? n - 8 : 1,
                                hi[0], hi[1], hi[2], hi[3], hi[4]);
        qx = join(lo[0], hi[0]), qy = join(lo[1], hi[1]), qz = join(lo[2], hi[2]);
        u = join(lo[3], hi[3]), v = join(lo[4], hi[4]);
    }
    MLOD_SIMD_INLINE static __m256 low(F x) noexcept { return _mm512_castps512_ps256(x); }
    MLOD_SIMD_INLINE static __m256 high(F x) noexcept {
        return _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(x), 1));  // F only (no DQ)
    }
    MLOD_SIMD_INLINE static void store(float* a, F px, F py, F pz, F nx, F ny, F nz) noexcept {
        Avx2Decode::store(a, low(px), low(py), low(pz), low(nx), low(ny), low(nz));
        Avx2Decode::store(a + 8 * kCompactStageFloats, high(px), high(py), high(pz), high(nx), high(ny), high(nz));
    }
    MLOD_SIMD_INLINE static F weights(const uint8_t* q) noexcept {
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(q));
        return _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_cvtepu8_epi32(b)), _mm512_set1_ps(kCompactWeightScale));
    }
    MLOD_SIMD_INLINE static void storeWeights(float* w, F x) noexcept { _mm512_storeu_ps(w, x); }
};
#endif

}  // namespace

}  // namespace mlod::simd

#endif  // MLOD_SIMD_X86
