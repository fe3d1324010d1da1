#include "mesh/pose_quadric_lanes.hpp"

#include <cmath>

namespace mlod {
namespace {

constexpr uint32_t L = kPoseLanes;

// The loops below are inlined into each kernel, so each is compiled for that kernel's ISA.
#if defined(__GNUC__)
#define MLOD_LANES_INLINE inline __attribute__((always_inline))
#else
#define MLOD_LANES_INLINE inline
#endif

// glm's (M * (x, 1)) * w, term by term in its order: the same bits as the reference skinning.
MLOD_LANES_INLINE void skinBlock(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x, const uint16_t* joints,
                      const float* weights, const Vec3& center, float inv_scale, float* out) noexcept {
    float acc[3][L] = {};
    for (uint32_t s = 0; s < kMaxInfluences && weights[s] > 0.0f; ++s) {
        const float* m = &palettes[(static_cast<size_t>(joints[s]) * blocks + b) * 12 * L];
        const float w = weights[s];
        for (uint32_t r = 0; r < 3; ++r)
            for (uint32_t l = 0; l < L; ++l)
                acc[r][l] += ((m[(r * 4) * L + l] * x.x + m[(r * 4 + 1) * L + l] * x.y) +
                              (m[(r * 4 + 2) * L + l] * x.z + m[(r * 4 + 3) * L + l])) * w;
    }
    for (uint32_t r = 0; r < 3; ++r)
        for (uint32_t l = 0; l < L; ++l) out[r * L + l] = (acc[r][l] - center[r]) * inv_scale;
}

// skinVertex's order: m = sum of palette[j] * w (stopping at the first zero weight), then
// glm's m * (x, 1).
MLOD_LANES_INLINE void skinReferenceBlock(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x,
                                          const uint16_t* joints, const float* weights, const Vec3& center,
                                          float inv_scale, float* out) noexcept {
    float m[12][L] = {};
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        const float w = weights[s];
        if (w == 0.0f) break;
        const float* p = &palettes[(static_cast<size_t>(joints[s]) * blocks + b) * 12 * L];
        for (uint32_t k = 0; k < 12; ++k)
            for (uint32_t l = 0; l < L; ++l) m[k][l] += p[k * L + l] * w;
    }
    for (uint32_t r = 0; r < 3; ++r)
        for (uint32_t l = 0; l < L; ++l)
            out[r * L + l] =
                ((m[r * 4][l] * x.x + m[r * 4 + 1][l] * x.y) + (m[r * 4 + 2][l] * x.z + m[r * 4 + 3][l]) - center[r]) *
                inv_scale;
}

// The bind pose's plane quadric, lane by lane in its order (glm cross, length, dot).
MLOD_LANES_INLINE void addPlanesBlock(const float* v0, const float* v1, const float* v2, uint32_t valid, float* d0,
                                      float* d1, float* d2) noexcept {
    float terms[10][L];
    for (uint32_t l = 0; l < L; ++l) {
        const float ax = v1[l] - v0[l], ay = v1[L + l] - v0[L + l], az = v1[2 * L + l] - v0[2 * L + l];
        const float bx = v2[l] - v0[l], by = v2[L + l] - v0[L + l], bz = v2[2 * L + l] - v0[2 * L + l];
        const float cx = ay * bz - by * az, cy = az * bx - bz * ax, cz = ax * by - bx * ay;
        const float len = std::sqrt((cx * cx + cy * cy) + cz * cz);
        const bool use = l < valid && len > 0.0f;
        const float safe = use ? len : 1.0f;  // no 0 / 0 in lanes that add nothing
        const float nx = cx / safe, ny = cy / safe, nz = cz / safe;
        const float d = -((nx * v0[l] + ny * v0[L + l]) + nz * v0[2 * L + l]);
        const float area = 0.5f * len;
        const float t[10] = {nx * nx, nx * ny, nx * nz, ny * ny, ny * nz, nz * nz, nx * d, ny * d, nz * d, d * d};
        for (uint32_t k = 0; k < 10; ++k) terms[k][l] = use ? area * t[k] : 0.0f;  // +0 leaves a sum's bits as they are
    }
    for (float* dst : {d0, d1, d2})
        for (uint32_t k = 0; k < 10; ++k)
            for (uint32_t l = 0; l < L; ++l) dst[k * L + l] += terms[k][l];
}

// Node by node, in node order (the bind pose's order).
MLOD_LANES_INLINE void sumBlock(const float* const* q, uint32_t n, double* t) noexcept {
    for (uint32_t k = 0; k < 10; ++k)
        for (uint32_t l = 0; l < L; ++l) t[k * L + l] = q[0][k * L + l];
    for (uint32_t m = 1; m < n; ++m)
        for (uint32_t k = 0; k < 10; ++k)
            for (uint32_t l = 0; l < L; ++l) t[k * L + l] += q[m][k * L + l];
}

// One pose's summed quadric at (x, y, z) in double, in the bind pose's operation order.
MLOD_LANES_INLINE void costBlock(const double* t, const float* v, double* out) noexcept {
    for (uint32_t l = 0; l < L; ++l) {
        const double x = v[l], y = v[L + l], z = v[2 * L + l];
        out[l] = t[0 * L + l] * x * x + 2.0 * t[1 * L + l] * x * y + 2.0 * t[2 * L + l] * x * z +
                 t[3 * L + l] * y * y + 2.0 * t[4 * L + l] * y * z + t[5 * L + l] * z * z +
                 2.0 * (t[6 * L + l] * x + t[7 * L + l] * y + t[8 * L + l] * z) + t[9 * L + l];
    }
}

MLOD_LANES_INLINE void costMidpointBlock(const double* t, const float* va, const float* vb, double* out) noexcept {
    float v[3 * L];
    for (uint32_t k = 0; k < 3 * L; ++k) v[k] = 0.5f * (va[k] + vb[k]);
    costBlock(t, v, out);
}

void skinBaseline(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x, const uint16_t* joints,
                  const float* weights, const Vec3& center, float inv_scale, float* out) noexcept {
    skinBlock(palettes, blocks, b, x, joints, weights, center, inv_scale, out);
}
void sumBaseline(const float* const* q, uint32_t n, double* t) noexcept { sumBlock(q, n, t); }
void costBaseline(const double* t, const float* v, double* out) noexcept { costBlock(t, v, out); }
void costMidpointBaseline(const double* t, const float* va, const float* vb, double* out) noexcept {
    costMidpointBlock(t, va, vb, out);
}
void skinReferenceBaseline(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x, const uint16_t* joints,
                           const float* weights, const Vec3& center, float inv_scale, float* out) noexcept {
    skinReferenceBlock(palettes, blocks, b, x, joints, weights, center, inv_scale, out);
}
void addPlanesBaseline(const float* v0, const float* v1, const float* v2, uint32_t valid, float* d0, float* d1,
                       float* d2) noexcept {
    addPlanesBlock(v0, v1, v2, valid, d0, d1, d2);
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__)) && !defined(MLOD_FORCE_SCALAR)
#define MLOD_POSE_LANES_AVX2 1
// The same loops, vectorized 256 bits wide. "avx2" without "fma": no contraction, no other rounding.
__attribute__((target("avx2"))) void skinAvx2(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x,
                                              const uint16_t* joints, const float* weights, const Vec3& center,
                                              float inv_scale, float* out) noexcept {
    skinBlock(palettes, blocks, b, x, joints, weights, center, inv_scale, out);
}
__attribute__((target("avx2"))) void sumAvx2(const float* const* q, uint32_t n, double* t) noexcept {
    sumBlock(q, n, t);
}
__attribute__((target("avx2"))) void costAvx2(const double* t, const float* v, double* out) noexcept {
    costBlock(t, v, out);
}
__attribute__((target("avx2"))) void costMidpointAvx2(const double* t, const float* va, const float* vb,
                                                      double* out) noexcept {
    costMidpointBlock(t, va, vb, out);
}
__attribute__((target("avx2"))) void skinReferenceAvx2(const float* palettes, uint32_t blocks, uint32_t b,
                                                       const Vec3& x, const uint16_t* joints, const float* weights,
                                                       const Vec3& center, float inv_scale, float* out) noexcept {
    skinReferenceBlock(palettes, blocks, b, x, joints, weights, center, inv_scale, out);
}
__attribute__((target("avx2"))) void addPlanesAvx2(const float* v0, const float* v1, const float* v2, uint32_t valid,
                                                   float* d0, float* d1, float* d2) noexcept {
    addPlanesBlock(v0, v1, v2, valid, d0, d1, d2);
}
#endif

}  // namespace

const PoseLaneKernels& poseLaneKernelsBaseline() noexcept {
    static const PoseLaneKernels kernels{skinBaseline, sumBaseline, costBaseline, costMidpointBaseline, skinReferenceBaseline,
                                         addPlanesBaseline};
    return kernels;
}

const PoseLaneKernels* poseLaneKernelsAvx2() noexcept {
#ifdef MLOD_POSE_LANES_AVX2
    static const PoseLaneKernels kernels{skinAvx2, sumAvx2, costAvx2, costMidpointAvx2, skinReferenceAvx2, addPlanesAvx2};
    if (__builtin_cpu_supports("avx2")) return &kernels;
#endif
    return nullptr;
}

const PoseLaneKernels& poseLaneKernels() noexcept {
    static const PoseLaneKernels& kernels = poseLaneKernelsAvx2() ? *poseLaneKernelsAvx2() : poseLaneKernelsBaseline();
    return kernels;  // chosen once, immutable
}

}  // namespace mlod
