// The only ISA switch of the SDK (STYLE.md 7): which kernels this build has, the plain
// data every kernel reads, and the one vertex-at-a-time skinning loop every ISA shares.
// Nothing outside sdk/src/simd looks at ISA macros or intrinsics.
//
// Kernel files are compiled with their own ISA flags (simd.cmake), so they must not
// instantiate any inline function that a baseline file also uses (the linker keeps one
// copy, which could then be the AVX2 one on a CPU without AVX2). Hence this header
// includes no glm/std code: the dispatcher (baseline flags) flattens the job into
// KernelArgs, and everything here has internal linkage.
//
// An ISA file provides an `Ops` struct over a 4-float vector (x86: __m128; NEON would be
// float32x4_t) and its own matrix blend (the only place its width shows), then
// instantiates skinSpans<Ops>. docs/skinning.md has the arithmetic.
#pragma once
#include <cstddef>
#include <cstdint>
#if !defined(__GNUC__) && !defined(__clang__)
#include <cmath>
#endif

// MLOD_SIMD_X86_KERNELS comes from simd.cmake: set only when the SSE4.1/AVX2/AVX-512 kernel
// files get their per-file ISA flags (x86, GCC or Clang, not MLOD_FORCE_SCALAR).
#if defined(MLOD_FORCE_SCALAR) && MLOD_FORCE_SCALAR
#define MLOD_SIMD_SCALAR 1
#define MLOD_SIMD_X86 0
#elif defined(MLOD_SIMD_X86_KERNELS) && MLOD_SIMD_X86_KERNELS && (defined(__x86_64__) || defined(__i386__))
#define MLOD_SIMD_SCALAR 0
#define MLOD_SIMD_X86 1
#else
#define MLOD_SIMD_SCALAR 1
#define MLOD_SIMD_X86 0
#endif

// The per-vertex pieces must inline into the span loop (a call per vertex costs more than
// the vertex); GCC's heuristics sometimes decline for the larger instantiations.
#if defined(__GNUC__) || defined(__clang__)
#define MLOD_SIMD_INLINE inline __attribute__((always_inline))
#else
#define MLOD_SIMD_INLINE inline
#endif

namespace mlod::simd {

// Mirrors of the public layout constants (dispatch checks they agree).
constexpr uint32_t kAttributeFloats = 6;  // kSkinAttributeFloats: px py pz nx ny nz
constexpr uint32_t kAttributePadFloats = 2;  // kSkinAttributePadFloats: a vertex's 6 floats read as 8
constexpr uint32_t kPositionFloats = 3;   // kSkinPositionFloats: px py pz (a stream without normals)
constexpr uint32_t kMatrixFloats = 16;    // one column-major 4x4 palette matrix
constexpr uint32_t kMaxInfluenceCount = 8;
// Influence counts whose runs of one joint tuple the positions-only kernels skin from
// registers (skin_x86.hpp PairVertex held joints); influence_order sorts them by joints.
constexpr uint32_t kHeldJointInfluences = 2;

// None: normals not written (the stream has them, and positions come out with the same bits
// as when they are written); Absent: the stream has no normals (positions only, in whatever
// form is fastest: skin_x86.hpp PairVertex).
enum class NormalMode : uint32_t { None = 0, Blended = 1, Unit = 2, Absent = 3 };
constexpr bool writesNormals(NormalMode n) { return n == NormalMode::Blended || n == NormalMode::Unit; }

// One span, flattened to raw pointers: vertex i reads attributes + 6 i (3 i in a stream
// without normals: NormalMode::Absent), joints + C i, weights + C i (C > 1), and writes to
// output (contiguous) or to outputs[i] (indexed).
// The 8-float kernels read 8 floats at attributes + 6 i (+ 3 i): the floats after the last vertex must
// be readable (SkinningStream pads its attributes by kAttributePadFloats).
// No default member initializers: create one with `{}` (every field zero). A batch array on
// the stack then constructs nothing (with initializers, every call wrote all 64 entries of
// the dispatcher's batch: most of a small mesh's skin call).
struct KernelSpan {
    uint32_t influences;
    uint32_t vertex_count;
    const float* attributes;
    const uint16_t* joints;
    const float* weights;
    uint32_t first_output;   // when outputs is null
    const uint32_t* outputs; // null: contiguous from first_output
    // null: the span's vertices in order. Otherwise a gather (skinSelectedWith): vertex_count
    // indices into the span's vertices, each vertex read at its index and written to its own
    // output (first_output + index, or outputs[index]).
    const uint32_t* inputs;
    // Compact stream (KernelArgs::decode set): 5 uint16 per vertex (position in the bind box,
    // octahedral normal) and C uint8 weights (C > 1) in place of attributes and weights.
    const uint16_t* compact_attributes;
    const uint8_t* compact_weights;
};

struct KernelArgs {
    const float* palette;  // kMatrixFloats per joint, column-major (columns 0..3, rows x y z w)
    const KernelSpan* spans;
    uint32_t span_count;
    unsigned char* positions;
    size_t position_stride;
    unsigned char* normals;  // null: positions only
    size_t normal_stride;
    NormalMode normal_mode;
    // Compact stream: box minimum xyz, then the step per unit xyz (position = min + q * step).
    const float* decode = nullptr;
};

constexpr uint32_t kCompactAttributeShorts = 5;  // qx qy qz, octahedral u v (int16 bits)
constexpr float kCompactWeightScale = 1.0f / 255.0f;
constexpr float kCompactNormalScale = 1.0f / 32767.0f;

void skinScalar(const KernelArgs& args) noexcept;
#if MLOD_SIMD_X86
void skinSse41(const KernelArgs& args) noexcept;
void skinAvx2(const KernelArgs& args) noexcept;
void skinAvx512(const KernelArgs& args) noexcept;
#endif

namespace {

// Ops (per ISA):
//   using V = 4 floats;
//   V splat(const float* p);                 broadcast one float
//   template <int K> void splats(const float* a, V x[]);  x[k] = splat(a + k), k < K
//   V mul(V a, V b); V madd(V a, V b, V c)   a * b (+ c)
//   V unit(V n, V fallback_from);            n / |n.xyz|, or the bind normal when |n| == 0
//   V bindNormal(const float* a);            (nx, ny, nz, *)
//   using Decode = ...;                       the compact stream's decode lanes (decodeGroup below)
//   void store4(float* p, V v);              4 floats (the 4th is scratch for the next vertex)
//   void store3(float* p, V v);              exactly 3
//   template <uint32_t C> void blend(const float* palette, const uint16_t* j, const float* w, V col[4]);
//                                            col[c] = sum_s w[s] * palette[j[s]] column c (C == 1: a copy)

// Palette matrix of joint j (a byte offset, so the shift folds into the load's address).
MLOD_SIMD_INLINE const float* matrixAt(const float* palette, uint16_t j) noexcept {
    return reinterpret_cast<const float*>(reinterpret_cast<const char*>(palette) +
                                          (static_cast<size_t>(j) << 6));  // kMatrixFloats * 4 bytes
}

// One vertex: blend, then position (and normal) from the attribute broadcasts. An ISA
// whose registers hold more than one column can supply its own `vertex` instead
// (skinSpans' second argument; AVX2 transforms position and normal in one 8-float pass).
template <class Ops>
struct ColumnVertex {
    template <uint32_t C, NormalMode N>
    MLOD_SIMD_INLINE static void run(const float* palette, const uint16_t* j, const float* w, const float* a,
                                     typename Ops::V& p, typename Ops::V& n) noexcept {
        using V = typename Ops::V;
        V col[4], x[6];
        Ops::template blend<C>(palette, j, w, col);
        Ops::template splats<writesNormals(N) ? 6 : 3>(a, x);
        p = Ops::madd(col[0], x[0], Ops::madd(col[1], x[1], Ops::madd(col[2], x[2], col[3])));
        if (!writesNormals(N)) return;
        n = Ops::madd(col[0], x[3], Ops::madd(col[1], x[4], Ops::mul(col[2], x[5])));
        if (N == NormalMode::Unit) n = Ops::unit(n, Ops::bindNormal(a + 3));
    }
    // Two vertices (A, then B; each with its own joints, weights and attributes).
    template <uint32_t C, NormalMode N>
    MLOD_SIMD_INLINE static void run2(const float* palette, const uint16_t* ja, const float* wa, const float* aa,
                                      const uint16_t* jb, const float* wb, const float* ab, typename Ops::V& pa,
                                      typename Ops::V& na, typename Ops::V& pb, typename Ops::V& nb) noexcept {
        run<C, N>(palette, ja, wa, aa, pa, na);
        run<C, N>(palette, jb, wb, ab, pb, nb);
    }
};

// Compact stream: a span is decoded kCompactChunk vertices at a time into float buffers on
// the stack, then run as a float span. The stage gives each vertex 8 floats (px py pz nx ny
// nz 0 0), stored as one 32-byte store (two 16-byte ones with SSE4.1) where the kernels load
// it: a load that spans two stores, or part of one wider store it does not line up with,
// cannot take its bytes from the store buffer and waits for the stores to reach the cache
// (the default stream's 6-float stride made every vertex wait here).
// 128 measured 4-8% faster than 32 (fewer chunk loop exits); the stage is 4 KB, plus 128 C
// weights, on the stack.
constexpr uint32_t kCompactChunk = 128;
constexpr uint32_t kCompactStageFloats = 8;

// The compact decode, W vertices at a time in the lanes of `L` (each ISA's `Ops::Decode`;
// docs/skinning.md "Compact stream"). L supplies the width and the I/O:
//   W;
//   using F (W floats), I (W int32);
//   template <bool kSafe> void load(const uint16_t* q, uint32_t n, I& qx, I& qy, I& qz, I& u, I& v)
//       W records (5 shorts each) of which the first n are real (the others repeat the n-th);
//       kSafe: read no byte past the n-th record (the stream may end there)
//   void store(float* a, F px, F py, F pz, F nx, F ny, F nz)        W vertices, kCompactStageFloats
//                                                                   each (the last two zero)
//   F weights(const uint8_t* q); void storeWeights(float* w, F x)   W weights (uint8 -> float)
//   and lane-wise set1, cvt (int32 -> float), add, sub, mul, div, sqrt, max, abs, neg,
//   foldAdd(x, t) = x + (x >= 0 ? -t : t).
// Every ISA runs this one sequence of correctly rounded operations (no FMA: every module,
// the kernel files too, is compiled with -ffp-contract=off, MlodModule.cmake), so every ISA
// decodes the same bits as the scalar W = 1.
template <class L, bool kSafe, bool kNormals>
MLOD_SIMD_INLINE void decodeGroup(const uint16_t* q, uint32_t n, const float* d, float* a) noexcept {
    using F = typename L::F;
    typename L::I qx, qy, qz, qu, qv;
    L::template load<kSafe>(q, n, qx, qy, qz, qu, qv);
    // position = box_min + q * step (per axis)
    const F px = L::add(L::set1(d[0]), L::mul(L::cvt(qx), L::set1(d[3])));
    const F py = L::add(L::set1(d[1]), L::mul(L::cvt(qy), L::set1(d[4])));
    const F pz = L::add(L::set1(d[2]), L::mul(L::cvt(qz), L::set1(d[5])));
    const F zero = L::set1(0.0f);
    if (!kNormals) return L::store(a, px, py, pz, zero, zero, zero);  // the kernels do not read them
    // Octahedral decode (the lower half folded back), then unit length.
    const F one = L::set1(1.0f), scale = L::set1(kCompactNormalScale);
    F x = L::max(L::mul(L::cvt(qu), scale), L::neg(one));
    F y = L::max(L::mul(L::cvt(qv), scale), L::neg(one));
    const F z = L::sub(L::sub(one, L::abs(x)), L::abs(y));
    const F t = L::max(L::neg(z), zero);  // z < 0 ? -z : +0
    x = L::foldAdd(x, t);
    y = L::foldAdd(y, t);
    // Never zero: |x| + |y| + |z| = 1.
    const F inv = L::div(one, L::sqrt(L::add(L::add(L::mul(x, x), L::mul(y, y)), L::mul(z, z))));
    L::store(a, px, py, pz, L::mul(x, inv), L::mul(y, inv), L::mul(z, inv));
}

// The scalar lanes (W = 1): the reference every ISA's Decode matches bit for bit.
struct ScalarDecode {
    static constexpr uint32_t W = 1;
    using F = float;
    using I = int32_t;
    template <bool kSafe>
    MLOD_SIMD_INLINE static void load(const uint16_t* q, uint32_t, I& qx, I& qy, I& qz, I& u, I& v) noexcept {
        qx = q[0], qy = q[1], qz = q[2];
        u = static_cast<int16_t>(q[3]), v = static_cast<int16_t>(q[4]);
    }
    MLOD_SIMD_INLINE static void store(float* a, F px, F py, F pz, F nx, F ny, F nz) noexcept {
        a[0] = px, a[1] = py, a[2] = pz, a[3] = nx, a[4] = ny, a[5] = nz, a[6] = a[7] = 0.0f;
    }
    MLOD_SIMD_INLINE static F weights(const uint8_t* q) noexcept { return static_cast<float>(*q) * kCompactWeightScale; }
    MLOD_SIMD_INLINE static void storeWeights(float* w, F x) noexcept { *w = x; }
    MLOD_SIMD_INLINE static F set1(float x) noexcept { return x; }
    MLOD_SIMD_INLINE static F cvt(I x) noexcept { return static_cast<float>(x); }
    MLOD_SIMD_INLINE static F add(F a, F b) noexcept { return a + b; }
    MLOD_SIMD_INLINE static F sub(F a, F b) noexcept { return a - b; }
    MLOD_SIMD_INLINE static F mul(F a, F b) noexcept { return a * b; }
    MLOD_SIMD_INLINE static F div(F a, F b) noexcept { return a / b; }
#if defined(__GNUC__) || defined(__clang__)
    MLOD_SIMD_INLINE static F sqrt(F x) noexcept { return __builtin_sqrtf(x); }
    MLOD_SIMD_INLINE static F abs(F x) noexcept { return __builtin_fabsf(x); }
#else  // no ISA-flagged kernel files here (simd.cmake), so <cmath> is safe to inline
    MLOD_SIMD_INLINE static F sqrt(F x) noexcept { return std::sqrt(x); }
    MLOD_SIMD_INLINE static F abs(F x) noexcept { return std::fabs(x); }
#endif
    MLOD_SIMD_INLINE static F max(F a, F b) noexcept { return a > b ? a : b; }  // as maxps: b unless a > b
    MLOD_SIMD_INLINE static F neg(F x) noexcept { return -x; }
    MLOD_SIMD_INLINE static F foldAdd(F x, F t) noexcept { return x + (x >= 0.0f ? -t : t); }
};

// `count` vertices' records from q (and count * c weights from qw, c > 1) into the stage at
// a (kCompactStageFloats a vertex) and w.
// kNormals: the kernels write normals (else the decoded normals are zeros, never read).
template <class L, bool kNormals>
MLOD_SIMD_INLINE void decodeCompact(const uint16_t* q, const uint8_t* qw, uint32_t c, uint32_t count, const float* d,
                                    float* a, float* w) noexcept {
    constexpr uint32_t W = L::W;
    static_assert(kCompactChunk % W == 0, "a chunk's stage holds whole groups");
    uint32_t k = 0;
    // Whole groups with wide loads while more records follow in this call; the last group
    // (whole or not) reads only its own records, and writes whole groups into the stage.
    for (; k + W < count; k += W)
        decodeGroup<L, false, kNormals>(q + static_cast<size_t>(k) * kCompactAttributeShorts, W, d,
                                        a + static_cast<size_t>(k) * kCompactStageFloats);
    decodeGroup<L, true, kNormals>(q + static_cast<size_t>(k) * kCompactAttributeShorts, count - k, d,
                                   a + static_cast<size_t>(k) * kCompactStageFloats);
    if (c < 2) return;
    const uint32_t n = count * c;
    uint32_t i = 0;
    for (; i + W <= n; i += W) L::storeWeights(w + i, L::weights(qw + i));
    for (; i < n; ++i) w[i] = ScalarDecode::weights(qw + i);
}

// Writes one span. Contiguous outputs `stride` bytes apart; kPacked (stride 12) stores 16
// bytes per vertex in rising address order, each 4th float then overwritten by the next
// vertex, and the span's last vertex exactly 12 (what follows may belong to someone
// else). kIndexed: to the listed outputs, 12 bytes each. Everything is read into locals
// first: the stores could alias the argument structs otherwise.
template <class Ops, class Vx, uint32_t C, NormalMode N, bool kPacked, bool kIndexed, uint32_t kStride>
inline void skinRun(const float* palette, const KernelSpan& s, unsigned char* positions, size_t position_stride,
                    unsigned char* normals, size_t normal_stride) noexcept {
    using V = typename Ops::V;
    const uint16_t* j = s.joints;
    const float* w = s.weights;
    const float* a = s.attributes;
    const uint32_t* outputs = s.outputs;
    const uint32_t count = s.vertex_count;
    unsigned char* po = positions + static_cast<size_t>(s.first_output) * position_stride;
    unsigned char* no = normals ? normals + static_cast<size_t>(s.first_output) * normal_stride : nullptr;
    uint32_t i = 0;
    Vx vx;  // may hold state across the span's vertices (skin_x86.hpp PairVertex: held joints)
    // Two vertices per iteration (half the loop overhead; Vx may skin them together). Packed:
    // all but the last vertex (its store is exactly 12 bytes).
    for (; i + (kPacked ? 2 : 1) < count; i += 2) {
        V p0, n0, p1, n1;
        vx.template run2<C, N>(palette, j, w, a, j + C, C > 1 ? w + C : w, a + kStride, p0, n0, p1, n1);
        j += 2 * C;
        if (C > 1) w += 2 * C;
        a += 2 * kStride;
        if (kIndexed) {
            const size_t o0 = outputs[i], o1 = outputs[i + 1];
            Ops::store3(reinterpret_cast<float*>(positions + o0 * position_stride), p0);
            Ops::store3(reinterpret_cast<float*>(positions + o1 * position_stride), p1);
            if (writesNormals(N)) {
                Ops::store3(reinterpret_cast<float*>(normals + o0 * normal_stride), n0);
                Ops::store3(reinterpret_cast<float*>(normals + o1 * normal_stride), n1);
            }
        } else if (kPacked) {
            Ops::store4(reinterpret_cast<float*>(po), p0);
            Ops::store4(reinterpret_cast<float*>(po + 12), p1);
            po += 24;
            if (writesNormals(N)) {
                Ops::store4(reinterpret_cast<float*>(no), n0);
                Ops::store4(reinterpret_cast<float*>(no + 12), n1);
                no += 24;
            }
        } else {
            Ops::store3(reinterpret_cast<float*>(po), p0);
            Ops::store3(reinterpret_cast<float*>(po + position_stride), p1);
            po += 2 * position_stride;
            if (writesNormals(N)) {
                Ops::store3(reinterpret_cast<float*>(no), n0);
                Ops::store3(reinterpret_cast<float*>(no + normal_stride), n1);
                no += 2 * normal_stride;
            }
        }
    }
    for (; i < count; ++i) {
        V p, n;
        Vx::template run<C, N>(palette, j, w, a, p, n);
        j += C;
        if (C > 1) w += C;
        a += kStride;
        if (kIndexed) {
            const size_t o = outputs[i];
            Ops::store3(reinterpret_cast<float*>(positions + o * position_stride), p);
            if (writesNormals(N)) Ops::store3(reinterpret_cast<float*>(normals + o * normal_stride), n);
            continue;
        }
        const bool wide = kPacked && i + 1 < count;
        if (wide) Ops::store4(reinterpret_cast<float*>(po), p);
        else Ops::store3(reinterpret_cast<float*>(po), p);
        po += position_stride;
        if (writesNormals(N)) {
            if (wide) Ops::store4(reinterpret_cast<float*>(no), n);
            else Ops::store3(reinterpret_cast<float*>(no), n);
            no += normal_stride;
        }
    }
}

// A gather (KernelSpan::inputs): the listed vertices of the span, 12 bytes per output.
template <class Ops, class Vx, uint32_t C, NormalMode N, uint32_t kStride>
inline void skinGather(const float* palette, const KernelSpan& s, unsigned char* positions, size_t position_stride,
                       unsigned char* normals, size_t normal_stride) noexcept {
    using V = typename Ops::V;
    const uint16_t* j = s.joints;
    const float* w = s.weights;
    const float* a = s.attributes;
    const uint32_t* inputs = s.inputs;
    const uint32_t* outputs = s.outputs;
    const uint32_t count = s.vertex_count;
    const size_t first = s.first_output;
    uint32_t k = 0;
    Vx vx;
    for (; k + 1 < count; k += 2) {
        const size_t i0 = inputs[k], i1 = inputs[k + 1];
        V p0, n0, p1, n1;
        vx.template run2<C, N>(palette, j + i0 * C, C > 1 ? w + i0 * C : w, a + i0 * kStride, j + i1 * C,
                                C > 1 ? w + i1 * C : w, a + i1 * kStride, p0, n0, p1, n1);
        const size_t o0 = outputs ? outputs[i0] : first + i0, o1 = outputs ? outputs[i1] : first + i1;
        Ops::store3(reinterpret_cast<float*>(positions + o0 * position_stride), p0);
        Ops::store3(reinterpret_cast<float*>(positions + o1 * position_stride), p1);
        if (writesNormals(N)) {
            Ops::store3(reinterpret_cast<float*>(normals + o0 * normal_stride), n0);
            Ops::store3(reinterpret_cast<float*>(normals + o1 * normal_stride), n1);
        }
    }
    for (; k < count; ++k) {
        const size_t i = inputs[k];
        V p, n;
        Vx::template run<C, N>(palette, j + i * C, C > 1 ? w + i * C : w, a + i * kStride, p, n);
        const size_t o = outputs ? outputs[i] : first + i;
        Ops::store3(reinterpret_cast<float*>(positions + o * position_stride), p);
        if (writesNormals(N)) Ops::store3(reinterpret_cast<float*>(normals + o * normal_stride), n);
    }
}

// kStride: floats from one vertex's attributes to the next (kAttributeFloats in a float
// stream, kPositionFloats in one without normals, kCompactStageFloats in a compact span's
// decoded stage).
template <class Ops, class Vx, uint32_t C, NormalMode N,
          uint32_t kStride = N == NormalMode::Absent ? kPositionFloats : kAttributeFloats>
inline void skinFloatSpan(const KernelArgs& args, const KernelSpan& s) noexcept {
    unsigned char* normals = writesNormals(N) ? args.normals : nullptr;
    const size_t ps = args.position_stride, ns = args.normal_stride;
    if (s.inputs) return skinGather<Ops, Vx, C, N, kStride>(args.palette, s, args.positions, ps, normals, ns);
    if (s.outputs) skinRun<Ops, Vx, C, N, false, true, kStride>(args.palette, s, args.positions, ps, normals, ns);
    else if (ps == 12 && (!writesNormals(N) || ns == 12))
        skinRun<Ops, Vx, C, N, true, false, kStride>(args.palette, s, args.positions, 12, normals, 12);
    else skinRun<Ops, Vx, C, N, false, false, kStride>(args.palette, s, args.positions, ps, normals, ns);
}

template <class Ops, class Vx, uint32_t C, NormalMode N>
inline void skinSpanAs(const KernelArgs& args, const KernelSpan& s) noexcept {
    if (!args.decode) {
        skinFloatSpan<Ops, Vx, C, N>(args, s);
        return;
    }
    // The stage holds whole decode groups (kCompactChunk is a multiple of every width).
    alignas(64) float a[kCompactChunk * kCompactStageFloats];
    alignas(64) float w[kCompactChunk * C];
    if (s.inputs) {
        // A gather: the listed vertices decoded in list order, written through an output list.
        uint16_t j[kCompactChunk * C];
        uint32_t outs[kCompactChunk];
        for (uint32_t first = 0; first < s.vertex_count; first += kCompactChunk) {
            KernelSpan chunk = s;
            chunk.vertex_count = s.vertex_count - first < kCompactChunk ? s.vertex_count - first : kCompactChunk;
            for (uint32_t k = 0; k < chunk.vertex_count; ++k) {
                const uint32_t i = s.inputs[first + k];
                decodeCompact<ScalarDecode, writesNormals(N)>(s.compact_attributes + static_cast<size_t>(i) * kCompactAttributeShorts,
                                   C > 1 ? s.compact_weights + static_cast<size_t>(i) * C : nullptr, C, 1, args.decode,
                                   a + k * kCompactStageFloats, w + k * C);
                for (uint32_t c = 0; c < C; ++c) j[k * C + c] = s.joints[static_cast<size_t>(i) * C + c];
                outs[k] = s.outputs ? s.outputs[i] : s.first_output + i;
            }
            chunk.attributes = a;
            chunk.weights = w;
            chunk.joints = j;
            chunk.outputs = outs;
            chunk.inputs = nullptr;
            skinFloatSpan<Ops, Vx, C, N, kCompactStageFloats>(args, chunk);
        }
        return;
    }
    for (uint32_t first = 0; first < s.vertex_count; first += kCompactChunk) {
        KernelSpan chunk = s;
        chunk.vertex_count = s.vertex_count - first < kCompactChunk ? s.vertex_count - first : kCompactChunk;
        decodeCompact<typename Ops::Decode, writesNormals(N)>(s.compact_attributes + static_cast<size_t>(first) * kCompactAttributeShorts,
                           C > 1 ? s.compact_weights + static_cast<size_t>(first) * C : nullptr, C, chunk.vertex_count,
                           args.decode, a, w);
        chunk.attributes = a;
        chunk.weights = w;
        chunk.joints = s.joints + static_cast<size_t>(first) * C;
        if (s.outputs) chunk.outputs = s.outputs + first;
        else chunk.first_output = s.first_output + first;
        skinFloatSpan<Ops, Vx, C, N, kCompactStageFloats>(args, chunk);
    }
}

template <class Ops, class Vx, uint32_t C>
inline void skinSpanC(const KernelArgs& args, const KernelSpan& s) noexcept {
    switch (args.normal_mode) {
        case NormalMode::None: skinSpanAs<Ops, Vx, C, NormalMode::None>(args, s); break;
        case NormalMode::Blended: skinSpanAs<Ops, Vx, C, NormalMode::Blended>(args, s); break;
        case NormalMode::Unit: skinSpanAs<Ops, Vx, C, NormalMode::Unit>(args, s); break;
        case NormalMode::Absent: skinSpanAs<Ops, Vx, C, NormalMode::Absent>(args, s); break;
    }
}

// Runs every span with its influence count as a template argument, so the blend unrolls.
template <class Ops, class Vx = ColumnVertex<Ops>>
inline void skinSpans(const KernelArgs& args) noexcept {
    for (uint32_t si = 0; si < args.span_count; ++si) {
        const KernelSpan& s = args.spans[si];
        switch (s.influences) {
            case 1: skinSpanC<Ops, Vx, 1>(args, s); break;
            case 2: skinSpanC<Ops, Vx, 2>(args, s); break;
            case 3: skinSpanC<Ops, Vx, 3>(args, s); break;
            case 4: skinSpanC<Ops, Vx, 4>(args, s); break;
            case 5: skinSpanC<Ops, Vx, 5>(args, s); break;
            case 6: skinSpanC<Ops, Vx, 6>(args, s); break;
            case 7: skinSpanC<Ops, Vx, 7>(args, s); break;
            case 8: skinSpanC<Ops, Vx, 8>(args, s); break;
            default: break;
        }
    }
}

}  // namespace

}  // namespace mlod::simd
