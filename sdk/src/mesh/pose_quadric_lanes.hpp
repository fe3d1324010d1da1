// The per-candidate loops of the pose quadrics over one block of sampled poses (kLanes side
// by side, structure of arrays): skinning a point and costing a summed quadric. Compiled
// for baseline x86-64 and, chosen at run time where the CPU has it, for AVX2 without FMA:
// each lane does the same IEEE operations in the same order either way, so both give the
// same bits. Internal to the mesh module (pose_quadrics.cpp).
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

constexpr uint32_t kPoseLanes = 8;  // sampled poses per block (one AVX register of floats, two SSE)

struct PoseLaneKernels {
    // out = (x, y, z) x kPoseLanes: the normalized position ((p - center) * inv_scale) that
    // `x` with these influences takes in each pose of block b. palettes: per joint, per
    // block, rows 0-2 of the skinning matrix (m[c][r] at [r * 4 + c]) x kPoseLanes.
    void (*skin)(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x, const uint16_t* joints,
                 const float* weights, const Vec3& center, float inv_scale, float* out) noexcept;
    // t = the sum in double of the n nodes' quadric blocks q[0 .. n) (n in 1..3; a block is
    // 10 terms x kPoseLanes floats), added in node order.
    void (*sum)(const float* const* q, uint32_t n, double* t) noexcept;
    // out[l] = summed quadric t (10 terms x kPoseLanes) at v[l], in double.
    void (*cost)(const double* t, const float* v, double* out) noexcept;
    // cost() at the midpoint of va[l] and vb[l] (0.5f * (va + vb) in float, lane by lane).
    void (*costMidpoint)(const double* t, const float* va, const float* vb, double* out) noexcept;
    // The reference skinning (skinVertex: the influences' matrices blended, then applied) of
    // `x` in each pose of block b, normalized as skin() does.
    void (*skinReference)(const float* palettes, uint32_t blocks, uint32_t b, const Vec3& x, const uint16_t* joints,
                          const float* weights, const Vec3& center, float inv_scale, float* out) noexcept;
    // One triangle's area-weighted plane quadric in each pose of a block (corners v0 v1 v2,
    // each (x, y, z) x kPoseLanes) added to the quadric blocks d0 d1 d2 of its three nodes;
    // lanes past `valid` and lanes where the triangle has no area add nothing.
    void (*addPlanes)(const float* v0, const float* v1, const float* v2, uint32_t valid, float* d0, float* d1,
                      float* d2) noexcept;
};

// The kernels for this CPU (AVX2 when it has it, baseline otherwise).
const PoseLaneKernels& poseLaneKernels() noexcept;
// Each kernel set on its own (tests compare their bits): baseline x86-64 (or portable C++),
// and AVX2 (null when not built for this compiler or the CPU lacks it).
const PoseLaneKernels& poseLaneKernelsBaseline() noexcept;
const PoseLaneKernels* poseLaneKernelsAvx2() noexcept;

}  // namespace mlod
