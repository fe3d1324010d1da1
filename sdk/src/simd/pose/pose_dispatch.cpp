// The pose products' ISA choice and the baseline table (pose_lanes.hpp: SSE2, or plain
// floats), compiled with baseline flags.
#include "simd/pose/pose_products.hpp"

#include "simd/pose/pose_loops.hpp"
#include "simd/pose_lanes.hpp"

namespace mlod::simd {
namespace {

struct BaselineOps {
    using Left = pose_lanes::Left;
    static Left left(const float* a) noexcept { return pose_lanes::left(a); }
    static void mul4(const Left& a, const float* b, float* out) noexcept { pose_lanes::mul4(a, b, out); }
    static void affineMul(const Left& a, const float* b, float* out) noexcept { pose_lanes::affineMul(a, b, out); }
    static bool affine(const float* b) noexcept {
        return b[3] == 0.0f && b[7] == 0.0f && b[11] == 0.0f && b[15] == 1.0f;
    }
};

constexpr PoseProducts kBaseline = pose_loops::table<BaselineOps>();

}  // namespace

bool poseIsaAvailable(PoseIsa isa) noexcept {
    switch (isa) {
        case PoseIsa::Baseline: return true;
#if MLOD_POSE_X86_KERNELS
        case PoseIsa::Avx2: return __builtin_cpu_supports("avx2");
        case PoseIsa::Avx512: return __builtin_cpu_supports("avx512f");
#endif
        default: return false;
    }
}

PoseIsa bestPoseIsa() noexcept {
    // AVX-512 first: four columns a register, fewer instructions than AVX2 (measured in
    // docs/benchmarks.md "Pose products"; its bits are the same).
    if (poseIsaAvailable(PoseIsa::Avx512)) return PoseIsa::Avx512;
    if (poseIsaAvailable(PoseIsa::Avx2)) return PoseIsa::Avx2;
    return PoseIsa::Baseline;
}

const char* poseIsaName(PoseIsa isa) noexcept {
    switch (isa) {
        case PoseIsa::Baseline: return "baseline";
        case PoseIsa::Avx2: return "avx2";
        case PoseIsa::Avx512: return "avx512";
    }
    return "unknown";
}

const PoseProducts& poseProducts(PoseIsa isa) noexcept {
    switch (isa) {
#if MLOD_POSE_X86_KERNELS
        case PoseIsa::Avx2: return poseProductsAvx2();
        case PoseIsa::Avx512: return poseProductsAvx512();
#endif
        default: return kBaseline;
    }
}

}  // namespace mlod::simd
