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
//
// kTransformPositions (a stream without normals, NormalMode::Absent): each influence's matrix transforms the
// position and the results are blended, p' = sum_s w_s (c0 px + c1 py + c2 pz + c3)_s,
// two vertices per 8-float register ([A | B] lanes): 2 FMAs per influence and vertex, no
// blended matrix and no final transform (blend-then-transform takes 2 per influence plus 3).
// One vertex alone runs the same operations on 4 floats, so pairs and singles agree bit for
// bit. Otherwise positions alone blend the matrix and take the 4-float transform.
// kPairNormals (AVX-512: measured 4-6% faster there, 1-3% slower with AVX2's 16 registers):
// two blended vertices with normals share their column shuffles (run2).
//
// Held joints (kTransformPositions, C <= kHeldJointInfluences): a pair whose two vertices have the same joints
// takes the matrices' columns from registers filled when the joints last changed (runs of
// one joint tuple: SkinningStreamOptions::influence_order sorts a count's vertices by their
// joints), so it loads no matrix and shuffles no column. The same operations per lane as
// the loaded form (the same bits); a pair that spans two tuples takes the loaded form.
template <class Ops, class Blend, bool kTransformPositions = false, bool kPairNormals = false>
struct PairVertex {
    // The held matrices ([c|c] per column, up to two joints) and their joint tuple
    // (kNoTuple: none yet). One PairVertex per span loop (simd.hpp skinRun).
    static constexpr uint64_t kNoTuple = ~uint64_t{0};
    uint64_t tuple_ = kNoTuple;
    __m256 held_[kHeldJointInfluences][4] = {};  // zeros (never read before the first fill; keeps GCC from warning)

    // A tuple packs up to two 16-bit joints, so the held counts stop at two.
    static_assert(kHeldJointInfluences <= 2, "tupleOf packs at most two joints");
    template <uint32_t C>
    MLOD_SIMD_INLINE static uint64_t tupleOf(const uint16_t* j) noexcept {
        return C == 1 ? j[0] : static_cast<uint64_t>(j[0]) | static_cast<uint64_t>(j[1]) << 16;
    }
    // Both vertices' positions from the held matrices (the joints are `tuple`'s).
    template <uint32_t C>
    MLOD_SIMD_INLINE void heldTransformBlend2(const float* palette, const uint16_t* ja, uint64_t tuple, const float* wa,
                                              const float* aa, const float* wb, const float* ab, __m128& pa,
                                              __m128& pb) noexcept {
        if (tuple != tuple_) {
            for (uint32_t s = 0; s < C; ++s) {
                const float* m = matrixAt(palette, ja[s]);
                for (int c = 0; c < 4; ++c) held_[s][c] = _mm256_broadcast_ps(reinterpret_cast<const __m128*>(m + 4 * c));
            }
            tuple_ = tuple;
        }
        const __m256 at = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(aa)), _mm_loadu_ps(ab), 1);
        const __m256 x = _mm256_permute_ps(at, 0x00), y = _mm256_permute_ps(at, 0x55), z = _mm256_permute_ps(at, 0xAA);
        // Two influences with B's weights right after A's (a span's pairs): [wa0 wa1 wb0 wb1]
        // in one load, spread by two permutes (the same floats as the broadcasts).
        __m256 w2[2] = {};
        const bool packed_weights = C == 2 && wb == wa + 2;
        if (packed_weights) {
            const __m256 w4 = _mm256_castps128_ps256(_mm_loadu_ps(wa));
            w2[0] = _mm256_permutevar8x32_ps(w4, _mm256_setr_epi32(0, 0, 0, 0, 2, 2, 2, 2));
            w2[1] = _mm256_permutevar8x32_ps(w4, _mm256_setr_epi32(1, 1, 1, 1, 3, 3, 3, 3));
        }
        __m256 acc = _mm256_setzero_ps();
        for (uint32_t s = 0; s < C; ++s) {
            const __m256* h = held_[s];
            const __m256 ps = _mm256_fmadd_ps(h[0], x, _mm256_fmadd_ps(h[1], y, _mm256_fmadd_ps(h[2], z, h[3])));
            if (C == 1) {
                acc = ps;
                break;
            }
            const __m256 ws = packed_weights ? w2[s]
                                             : _mm256_blend_ps(_mm256_broadcast_ss(wa + s), _mm256_broadcast_ss(wb + s), 0xF0);
            acc = s == 0 ? _mm256_mul_ps(ps, ws) : _mm256_fmadd_ps(ps, ws, acc);
        }
        pa = _mm256_castps256_ps128(acc);
        pb = _mm256_extractf128_ps(acc, 1);
    }
    // Position of one vertex, transform then blend (kTransformPositions).
    template <uint32_t C>
    MLOD_SIMD_INLINE static __m128 transformBlend(const float* palette, const uint16_t* j, const float* w,
                                                  const float* a) noexcept {
        const __m128 x = _mm_broadcast_ss(a), y = _mm_broadcast_ss(a + 1), z = _mm_broadcast_ss(a + 2);
        __m128 acc = _mm_setzero_ps();
        for (uint32_t s = 0; s < C; ++s) {
            const float* m = matrixAt(palette, j[s]);
            const __m128 ps = _mm_fmadd_ps(_mm_loadu_ps(m), x,
                                           _mm_fmadd_ps(_mm_loadu_ps(m + 4), y,
                                                        _mm_fmadd_ps(_mm_loadu_ps(m + 8), z, _mm_loadu_ps(m + 12))));
            if (C == 1) return ps;
            acc = s == 0 ? _mm_mul_ps(ps, _mm_broadcast_ss(w)) : _mm_fmadd_ps(ps, _mm_broadcast_ss(w + s), acc);
        }
        return acc;
    }
    // The same for two vertices, A in the low 4 lanes and B in the high 4.
    template <uint32_t C>
    MLOD_SIMD_INLINE static void transformBlend2(const float* palette, const uint16_t* ja, const float* wa,
                                                 const float* aa, const uint16_t* jb, const float* wb, const float* ab,
                                                 __m128& pa, __m128& pb) noexcept {
        const __m256 at = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(aa)), _mm_loadu_ps(ab), 1);
        const __m256 x = _mm256_permute_ps(at, 0x00), y = _mm256_permute_ps(at, 0x55), z = _mm256_permute_ps(at, 0xAA);
        __m256 acc = _mm256_setzero_ps();
        for (uint32_t s = 0; s < C; ++s) {
            const float* ma = matrixAt(palette, ja[s]);
            const float* mb = matrixAt(palette, jb[s]);
            const __m256 a01 = _mm256_loadu_ps(ma), a23 = _mm256_loadu_ps(ma + 8);
            const __m256 b01 = _mm256_loadu_ps(mb), b23 = _mm256_loadu_ps(mb + 8);
            const __m256 c0 = _mm256_permute2f128_ps(a01, b01, 0x20), c1 = _mm256_permute2f128_ps(a01, b01, 0x31);
            const __m256 c2 = _mm256_permute2f128_ps(a23, b23, 0x20), c3 = _mm256_permute2f128_ps(a23, b23, 0x31);
            const __m256 ps = _mm256_fmadd_ps(c0, x, _mm256_fmadd_ps(c1, y, _mm256_fmadd_ps(c2, z, c3)));
            if (C == 1) {
                acc = ps;
                break;
            }
            const __m256 ws = _mm256_blend_ps(_mm256_broadcast_ss(wa + s), _mm256_broadcast_ss(wb + s), 0xF0);
            acc = s == 0 ? _mm256_mul_ps(ps, ws) : _mm256_fmadd_ps(ps, ws, acc);
        }
        pa = _mm256_castps256_ps128(acc);
        pb = _mm256_extractf128_ps(acc, 1);
    }
    template <uint32_t C, NormalMode N>
    MLOD_SIMD_INLINE void run2(const float* palette, const uint16_t* ja, const float* wa, const float* aa,
                               const uint16_t* jb, const float* wb, const float* ab, __m128& pa, __m128& na,
                               __m128& pb, __m128& nb) noexcept {
        if (kTransformPositions && N == NormalMode::Absent) {
            if (C <= kHeldJointInfluences) {
                const uint64_t t = tupleOf<C>(ja);
                if (t == tupleOf<C>(jb)) return heldTransformBlend2<C>(palette, ja, t, wa, aa, wb, ab, pa, pb);
            }
            return transformBlend2<C>(palette, ja, wa, aa, jb, wb, ab, pa, pb);
        }
        if (kPairNormals && writesNormals(N) && C > 1) {
            // Two blended vertices in [A | B] lanes: the column pairs come from one
            // vperm2f128 each for both vertices (the single form duplicates 4 columns per
            // vertex), the coordinates from in-lane permutes. ColumnVertex's operations and
            // order per lane (the normal's innermost term an FMA with 0, as the single
            // form's [c3 | 0] lane), so the same bits.
            __m256 a01, a23, b01, b23;
            Blend::template blend8<C>(palette, ja, wa, a01, a23);
            Blend::template blend8<C>(palette, jb, wb, b01, b23);
            const __m256 c0 = _mm256_permute2f128_ps(a01, b01, 0x20), c1 = _mm256_permute2f128_ps(a01, b01, 0x31);
            const __m256 c2 = _mm256_permute2f128_ps(a23, b23, 0x20), c3 = _mm256_permute2f128_ps(a23, b23, 0x31);
            const __m256 ap = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(aa)), _mm_loadu_ps(ab), 1);
            const __m256 an = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(aa + 3)), _mm_loadu_ps(ab + 3), 1);
            const __m256 p = _mm256_fmadd_ps(
                c0, _mm256_permute_ps(ap, 0x00),
                _mm256_fmadd_ps(c1, _mm256_permute_ps(ap, 0x55), _mm256_fmadd_ps(c2, _mm256_permute_ps(ap, 0xAA), c3)));
            const __m256 n = _mm256_fmadd_ps(
                c0, _mm256_permute_ps(an, 0x00),
                _mm256_fmadd_ps(c1, _mm256_permute_ps(an, 0x55),
                                _mm256_fmadd_ps(c2, _mm256_permute_ps(an, 0xAA), _mm256_setzero_ps())));
            pa = _mm256_castps256_ps128(p);
            pb = _mm256_extractf128_ps(p, 1);
            na = _mm256_castps256_ps128(n);
            nb = _mm256_extractf128_ps(n, 1);
            if (N == NormalMode::Unit) {
                na = Ops::unit(na, Ops::bindNormal(aa + 3));
                nb = Ops::unit(nb, Ops::bindNormal(ab + 3));
            }
            return;
        }
        run<C, N>(palette, ja, wa, aa, pa, na);
        run<C, N>(palette, jb, wb, ab, pb, nb);
    }
    template <uint32_t C, NormalMode N>
    MLOD_SIMD_INLINE static void run(const float* palette, const uint16_t* j, const float* w, const float* a, __m128& p,
                                     __m128& n) noexcept {
        if (!writesNormals(N)) {
            if (kTransformPositions && N == NormalMode::Absent) p = transformBlend<C>(palette, j, w, a);
            else ColumnVertex<Ops>::template run<C, N>(palette, j, w, a, p, n);  // three 4-float FMAs are as cheap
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
