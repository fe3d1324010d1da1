// The only ISA switch of the SDK (STYLE.md 7): which kernels this build has, and the
// plain data every kernel reads. Nothing outside sdk/src/simd looks at ISA macros or
// intrinsics.
//
// Kernel files are compiled with their own ISA flags (simd.cmake), so they must not
// instantiate any inline function that a baseline file also uses (the linker keeps one
// copy, which could then be the AVX2 one on a CPU without AVX2). Hence this header
// includes no glm/std code: the dispatcher (baseline flags) flattens the job into
// KernelArgs, converts the palette, and everything here has internal linkage.
#pragma once
#include <cstddef>
#include <cstdint>

// MLOD_SIMD_X86_KERNELS comes from simd.cmake: set only when the SSE4.1/AVX2 kernel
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

namespace mlod::simd {

// Mirrors of the public layout constants (dispatch checks they agree).
constexpr uint32_t kBlock = 16;                  // kSkinBlock
constexpr uint32_t kBlockAttributeFloats = 96;   // kSkinBlockAttributeFloats
constexpr uint32_t kRowFloats = 16;              // kPaletteRowFloats
constexpr uint32_t kPadding = 0xFFFFFFFFu;       // kSkinPaddingLane
constexpr uint32_t kMaxGroups = 8;

// One influence-count group, flattened to raw pointers (block b starts at
// attributes + b * kBlockAttributeFloats, joints/weights + b * influences * kBlock,
// targets + b * kBlock).
struct KernelGroup {
    uint32_t influences;
    uint32_t block_count;
    const float* attributes;
    const uint16_t* joints;
    const float* weights;
    const uint32_t* targets;
};

struct KernelArgs {
    const float* rows;  // kRowFloats per joint: rows 0..2 of the 3x4 skinning matrix
    KernelGroup groups[kMaxGroups];
    uint32_t group_count;
    unsigned char* positions;
    size_t position_stride;
    unsigned char* normals;  // null: positions only
    size_t normal_stride;
};

void skinScalar(const KernelArgs& args) noexcept;
#if MLOD_SIMD_X86
void skinSse41(const KernelArgs& args) noexcept;
void skinAvx2(const KernelArgs& args) noexcept;
void skinAvx512(const KernelArgs& args) noexcept;
#endif

namespace {

// Block b of a group.
struct BlockView {
    const float* attributes;  // px py pz nx ny nz, kBlock lanes each
    const uint16_t* joints;   // `influences` rows of kBlock
    const float* weights;
    const uint32_t* targets;  // output index per lane
};

inline BlockView blockView(const KernelGroup& g, uint32_t b) noexcept {
    const size_t infl = static_cast<size_t>(b) * g.influences * kBlock;
    return BlockView{g.attributes + static_cast<size_t>(b) * kBlockAttributeFloats, g.joints + infl, g.weights + infl,
                     g.targets + static_cast<size_t>(b) * kBlock};
}

// Writes `lanes` results (SoA: x[lanes] y[lanes] z[lanes] of positions, then of
// normals) to their output indices, skipping padding lanes.
inline void storeLanes(const KernelArgs& args, const uint32_t* targets, uint32_t lanes, const float* soa) noexcept {
    for (uint32_t i = 0; i < lanes; ++i) {
        const uint32_t t = targets[i];
        if (t == kPadding) continue;
        float* p = reinterpret_cast<float*>(args.positions + static_cast<size_t>(t) * args.position_stride);
        p[0] = soa[i];
        p[1] = soa[lanes + i];
        p[2] = soa[2 * lanes + i];
        if (args.normals) {
            float* n = reinterpret_cast<float*>(args.normals + static_cast<size_t>(t) * args.normal_stride);
            n[0] = soa[3 * lanes + i];
            n[1] = soa[4 * lanes + i];
            n[2] = soa[5 * lanes + i];
        }
    }
}

// Runs Kernel<C>::run(args, view) over every block, C the group's influence count, so
// the per-influence loops unroll.
template <template <uint32_t> class Kernel>
inline void forEachBlock(const KernelArgs& args) noexcept {
    for (uint32_t gi = 0; gi < args.group_count; ++gi) {
        const KernelGroup& g = args.groups[gi];
        for (uint32_t b = 0; b < g.block_count; ++b) {
            const BlockView view = blockView(g, b);
            switch (g.influences) {
                case 1: Kernel<1>::run(args, view); break;
                case 2: Kernel<2>::run(args, view); break;
                case 3: Kernel<3>::run(args, view); break;
                case 4: Kernel<4>::run(args, view); break;
                case 5: Kernel<5>::run(args, view); break;
                case 6: Kernel<6>::run(args, view); break;
                case 7: Kernel<7>::run(args, view); break;
                case 8: Kernel<8>::run(args, view); break;
                default: break;
            }
        }
    }
}

}  // namespace

}  // namespace mlod::simd
