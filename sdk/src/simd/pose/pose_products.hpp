// The pose path's palette products behind a run-time ISA choice: the full palette and the
// kept entries (model * invBind), and the removed joints' held entries (M_A * F_R invBind(R)).
// Every ISA gives the baseline's bits (the same multiplies and adds in the same order, no
// fusing: -ffp-contract=off); tests/core/test_pose_products.cpp compares each ISA the CPU has.
//
// These files sit beside the skinning kernels but are compiled into the base module (core's
// skinningPalette calls them; the simd module depends on base). One file per ISA holds its
// `Ops` (the only place its width shows); pose_loops.hpp is the loop every ISA shares;
// simd.cmake gives each file its flags. docs/skeleton_lod.md "Palette entries".
#pragma once
#include <cstdint>

namespace mlod::simd {

enum class PoseIsa : uint32_t {
    Baseline = 0,  // SSE2 (part of x86-64), or plain floats (pose_lanes.hpp)
    Avx2 = 1,      // two columns a register (VEX; no FMA)
    Avx512 = 2,    // four columns a register
};
constexpr uint32_t kPoseIsaCount = 3;

// A reduced palette's removed entries. Matrices are 16 column-major floats.
struct HeldEntries {
    const float* model = nullptr;         // [kept_count]: compact-indexed model matrices
    const float* removed_bind = nullptr;  // [joint_count]: F_R invBind(R)
    const uint16_t* removed = nullptr;    // [count]: original indices
    const uint16_t* compact = nullptr;    // [joint_count]: R -> its kept ancestor A (compact)
    const uint16_t* merge = nullptr;      // [joint_count]: R itself, or the kept joint it copies
    uint32_t count = 0;
    bool copy_merged = false;  // full-size palette: write merged entries (copies of merge[R]'s)
    float* palette = nullptr;  // [joint_count]; the kept entries are written already
};

struct PoseProducts {
    // out[d] = a[i] * b[d] for i < n, d = index ? index[i] : i (mul4's bits).
    void (*palette)(const float* a, const float* b, const uint16_t* index, uint32_t n, float* out) noexcept;
    // Each removed R with merge[R] == R: palette[R] = model[compact[R]] * removed_bind[R]
    // (the affine product when removed_bind[R]'s last row is exactly 0 0 0 1, else mul4);
    // with copy_merged the others copy palette[merge[R]].
    void (*held)(const HeldEntries& h) noexcept;
};

// The CPU's and this build's: Baseline always; a read of the compiler runtime's cpuid table
// (a load and a test), so nothing of ours is stored.
bool poseIsaAvailable(PoseIsa isa) noexcept;
PoseIsa bestPoseIsa() noexcept;
const char* poseIsaName(PoseIsa isa) noexcept;

// isa must be available (poseIsaAvailable); the tables are constants.
const PoseProducts& poseProducts(PoseIsa isa) noexcept;
inline const PoseProducts& bestPoseProducts() noexcept { return poseProducts(bestPoseIsa()); }

// Each ISA file's table (pose_avx2.cpp, pose_avx512.cpp; x86 builds only).
const PoseProducts& poseProductsAvx2() noexcept;
const PoseProducts& poseProductsAvx512() noexcept;

}  // namespace mlod::simd
