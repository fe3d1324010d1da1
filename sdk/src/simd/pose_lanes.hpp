// Local-to-model four joints at a time: the pose side of the ISA switch (simd.hpp holds
// the skinning side). The four local matrices are built in SoA lanes (one 4-float
// operation per step, rotation and scale transposed in, nothing transposed out), and each
// joint's model matrix is its parent's 4-float columns times broadcasts of its own lane:
// an affine product, 12 multiplies and 9 adds on 4-float columns (a 4x4 product takes 16
// and 12). Used by core localToModel and skeleton reducedLocalToModel; mul4 and affineMul
// are the palettes' products (core skinningPalette, the reduced palettes).
//
// Baseline flags only (SSE2 is part of x86-64; NEON of AArch64), so unlike the skinning
// kernels nothing here needs a per-file ISA flag or a run-time dispatch: every TU that
// includes this header compiles the same code. A NEON port is one more `Lanes` struct
// (vld1q_f32, vmulq_f32, vdupq_laneq_f32, vzipq_f32 for the transpose). docs/skinning.md.
#pragma once
#include <cstdint>

#if (defined(__SSE2__) || defined(_M_X64)) && !(defined(MLOD_FORCE_SCALAR) && MLOD_FORCE_SCALAR)
#define MLOD_POSE_SSE2 1
#include <emmintrin.h>
#else
#define MLOD_POSE_SSE2 0
#endif

namespace mlod::simd {

namespace pose_lanes {

#if MLOD_POSE_SSE2
struct Lanes {
    using V = __m128;
    static V load(const float* p) noexcept { return _mm_loadu_ps(p); }
    static void store(float* p, V v) noexcept { _mm_storeu_ps(p, v); }
    static V set1(float x) noexcept { return _mm_set1_ps(x); }
    static V setr(float a, float b, float c, float d) noexcept { return _mm_setr_ps(a, b, c, d); }
    static V add(V a, V b) noexcept { return _mm_add_ps(a, b); }
    static V sub(V a, V b) noexcept { return _mm_sub_ps(a, b); }
    static V mul(V a, V b) noexcept { return _mm_mul_ps(a, b); }
    // pshufd, not shufps: one instruction with its own destination (shufps overwrites its
    // source, so each splat of a live value cost a copy too); the bits are only moved.
    template <int I>
    static V splat(V v) noexcept {
        return _mm_castsi128_ps(_mm_shuffle_epi32(_mm_castps_si128(v), _MM_SHUFFLE(I, I, I, I)));
    }
    static void transpose(V& a, V& b, V& c, V& d) noexcept { _MM_TRANSPOSE4_PS(a, b, c, d); }
};
#else
struct Lanes {
    struct V {
        float v[4];
    };
    static V load(const float* p) noexcept { return V{{p[0], p[1], p[2], p[3]}}; }
    static void store(float* p, V v) noexcept {
        for (int i = 0; i < 4; ++i) p[i] = v.v[i];
    }
    static V set1(float x) noexcept { return V{{x, x, x, x}}; }
    static V setr(float a, float b, float c, float d) noexcept { return V{{a, b, c, d}}; }
    static V add(V a, V b) noexcept { return V{{a.v[0] + b.v[0], a.v[1] + b.v[1], a.v[2] + b.v[2], a.v[3] + b.v[3]}}; }
    static V sub(V a, V b) noexcept { return V{{a.v[0] - b.v[0], a.v[1] - b.v[1], a.v[2] - b.v[2], a.v[3] - b.v[3]}}; }
    static V mul(V a, V b) noexcept { return V{{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}}; }
    template <int I>
    static V splat(V v) noexcept { return set1(v.v[I]); }
    static void transpose(V& a, V& b, V& c, V& d) noexcept {
        const V r[4] = {a, b, c, d};
        V* o[4] = {&a, &b, &c, &d};
        for (int i = 0; i < 4; ++i) *o[i] = V{{r[0].v[i], r[1].v[i], r[2].v[i], r[3].v[i]}};
    }
};
#endif

// Floats of a Transform (core/math.hpp; pose.cpp checks the offsets): translation xyz,
// rotation xyzw (glm's storage order), scale xyz.
constexpr int kTranslation = 0, kRotation = 3, kScale = 7, kTransformFloats = 10;

using V = Lanes::V;

// The rotation-scale columns of four local matrices, lane i = joint i: m[3c + r] is row r of
// column c (toMatrix's arithmetic: glm::mat4_cast, each column times its scale).
struct LocalLanes {
    V m[9];
    V t[4];  // per joint (AoS): tx ty tz, and one float past it
};

inline void localLanes(const float* const trs[4], LocalLanes& out) noexcept {
    using L = Lanes;
    V qx = L::load(trs[0] + kRotation), qy = L::load(trs[1] + kRotation), qz = L::load(trs[2] + kRotation),
      qw = L::load(trs[3] + kRotation);
    L::transpose(qx, qy, qz, qw);
    // rotation.w then scale xyz: four floats inside the Transform.
    V s0 = L::load(trs[0] + kScale - 1), sx = L::load(trs[1] + kScale - 1), sy = L::load(trs[2] + kScale - 1),
      sz = L::load(trs[3] + kScale - 1);
    L::transpose(s0, sx, sy, sz);
    const V one = L::set1(1.0f), two = L::set1(2.0f);
    const V qxx = L::mul(qx, qx), qyy = L::mul(qy, qy), qzz = L::mul(qz, qz);
    const V qxz = L::mul(qx, qz), qxy = L::mul(qx, qy), qyz = L::mul(qy, qz);
    const V qwx = L::mul(qw, qx), qwy = L::mul(qw, qy), qwz = L::mul(qw, qz);
    out.m[0] = L::mul(L::sub(one, L::mul(two, L::add(qyy, qzz))), sx);
    out.m[1] = L::mul(L::mul(two, L::add(qxy, qwz)), sx);
    out.m[2] = L::mul(L::mul(two, L::sub(qxz, qwy)), sx);
    out.m[3] = L::mul(L::mul(two, L::sub(qxy, qwz)), sy);
    out.m[4] = L::mul(L::sub(one, L::mul(two, L::add(qxx, qzz))), sy);
    out.m[5] = L::mul(L::mul(two, L::add(qyz, qwx)), sy);
    out.m[6] = L::mul(L::mul(two, L::add(qxz, qwy)), sz);
    out.m[7] = L::mul(L::mul(two, L::sub(qyz, qwx)), sz);
    out.m[8] = L::mul(L::sub(one, L::mul(two, L::add(qxx, qyy))), sz);
    for (int i = 0; i < 4; ++i) out.t[i] = L::load(trs[i] + kTranslation);
}

// out = parent * local(lane I), both affine (row w = 0 0 0 1; out's w row is exact), in
// glm's order with its zero terms dropped: column c = ((a0 b0c + a1 b1c) + a2 b2c) (+ a3 for
// the translation). Equal to glm's product but for the sign of zero results. parent null:
// the local matrix itself (the identity's columns); MaybeRoot false: parent is never null.
template <int I, bool MaybeRoot = true>
inline void modelLane(const LocalLanes& l, const float* parent, float* out) noexcept {
    using L = Lanes;
    V a0, a1, a2, a3;
    if (!MaybeRoot || parent) {
        a0 = L::load(parent), a1 = L::load(parent + 4), a2 = L::load(parent + 8), a3 = L::load(parent + 12);
    } else {
        a0 = L::setr(1, 0, 0, 0), a1 = L::setr(0, 1, 0, 0), a2 = L::setr(0, 0, 1, 0), a3 = L::setr(0, 0, 0, 1);
    }
    for (int c = 0; c < 3; ++c) {
        const V x = L::splat<I>(l.m[3 * c]), y = L::splat<I>(l.m[3 * c + 1]), z = L::splat<I>(l.m[3 * c + 2]);
        L::store(out + 4 * c, L::add(L::add(L::mul(a0, x), L::mul(a1, y)), L::mul(a2, z)));
    }
    const V t = l.t[I];
    const V tx = L::splat<0>(t), ty = L::splat<1>(t), tz = L::splat<2>(t);
    L::store(out + 12, L::add(L::add(L::add(L::mul(a0, tx), L::mul(a1, ty)), L::mul(a2, tz)), a3));
}

// Up to four joints: out[i] = parent[i] * toMatrix(*trs[i]) for i < count (parent[i] null:
// a root). Lane i's parent may be out[k] for k < i: lanes run in order. Every trs[i] must
// point to a Transform (repeat one for the lanes past count).
inline void localToModel4(const float* const trs[4], const float* const parent[4], float* const out[4],
                          uint32_t count) noexcept {
    LocalLanes l;
    localLanes(trs, l);
    modelLane<0>(l, parent[0], out[0]);
    if (count > 1) modelLane<1>(l, parent[1], out[1]);
    if (count > 2) modelLane<2>(l, parent[2], out[2]);
    if (count > 3) modelLane<3>(l, parent[3], out[3]);
}

// localToModel4 for four lanes none of which is a root (a level's plain group, planned at
// extraction): no count or null test per lane.
inline void localToModel4Parented(const float* const trs[4], const float* const parent[4],
                                  float* const out[4]) noexcept {
    LocalLanes l;
    localLanes(trs, l);
    modelLane<0, false>(l, parent[0], out[0]);
    modelLane<1, false>(l, parent[1], out[1]);
    modelLane<2, false>(l, parent[2], out[2]);
    modelLane<3, false>(l, parent[3], out[3]);
}

// The left factor of a palette product, its four columns in registers: loaded once and
// reused for every right factor that shares it (pose/pose_loops.hpp batches the held
// entries of one kept ancestor this way).
struct Left {
    V c[4];
};
inline Left left(const float* a) noexcept {
    return Left{{Lanes::load(a), Lanes::load(a + 4), Lanes::load(a + 8), Lanes::load(a + 12)}};
}

// out = a * b, 4x4, each element in glm's order ((a0 b0 + a1 b1) + a2 b2) + a3 b3: the same
// bits as glm's product and core mul4 (which is this). Written straight into `out` (the
// palette entry), with no temporary to copy. out may alias b (column c of b is read
// before column c of out is written).
inline void mul4(const Left& a, const float* b, float* out) noexcept {
    using L = Lanes;
    for (int c = 0; c < 4; ++c) {
        const V bc = L::load(b + 4 * c);
        L::store(out + 4 * c, L::add(L::add(L::add(L::mul(a.c[0], L::splat<0>(bc)), L::mul(a.c[1], L::splat<1>(bc))),
                                            L::mul(a.c[2], L::splat<2>(bc))),
                                     L::mul(a.c[3], L::splat<3>(bc))));
    }
}
inline void mul4(const float* a, const float* b, float* out) noexcept { mul4(left(a), b, out); }

// out = a * b for affine a and b (the fold of a removed parent into its kept parent, a held
// entry): columns ((a0 b0c + a1 b1c) + a2 b2c), the translation's plus a3; mul4's bits but
// for the sign of zeros.
inline void affineMul(const Left& a, const float* b, float* out) noexcept {
    using L = Lanes;
    for (int c = 0; c < 4; ++c) {
        const V bc = L::load(b + 4 * c);
        V r = L::add(L::add(L::mul(a.c[0], L::splat<0>(bc)), L::mul(a.c[1], L::splat<1>(bc))),
                     L::mul(a.c[2], L::splat<2>(bc)));
        if (c == 3) r = L::add(r, a.c[3]);
        L::store(out + 4 * c, r);
    }
}
inline void affineMul(const float* a, const float* b, float* out) noexcept { affineMul(left(a), b, out); }

// One lane of localToModel4 with a fold: out = (parent * fold) * local(lane I), the fold
// product first into `folded` (fold null: no fold; parent null: the fold itself).
template <int I>
inline void foldedLane(const LocalLanes& l, const float* parent, const float* fold, float* folded,
                       float* out) noexcept {
    if (fold) {
        if (parent) affineMul(parent, fold, folded);
        else for (int e = 0; e < 16; ++e) folded[e] = fold[e];
        parent = folded;
    }
    modelLane<I>(l, parent, out);
}

// localToModel4 where lane i's local is premultiplied by fold[i] (null: none). The local
// lanes are built once; lanes run in order, so a parent in an earlier lane is finished
// before a later lane folds onto it. `folded` is scratch for the folded parents.
inline void localToModel4Folded(const float* const trs[4], const float* const parent[4], const float* const fold[4],
                                float* const out[4], uint32_t count, float folded[4][16]) noexcept {
    LocalLanes l;
    localLanes(trs, l);
    foldedLane<0>(l, parent[0], fold[0], folded[0], out[0]);
    if (count > 1) foldedLane<1>(l, parent[1], fold[1], folded[1], out[1]);
    if (count > 2) foldedLane<2>(l, parent[2], fold[2], folded[2], out[2]);
    if (count > 3) foldedLane<3>(l, parent[3], fold[3], folded[3], out[3]);
}

}  // namespace pose_lanes

}  // namespace mlod::simd
