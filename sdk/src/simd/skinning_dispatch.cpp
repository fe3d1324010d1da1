// Kernel selection (cpuid, once, into a caller-owned table), job validation, and the
// baseline-compiled wrappers that flatten a job and convert its palette for the kernels.
#include "mlod/simd/skinning_kernels.hpp"

#include "simd/simd.hpp"

namespace mlod {

static_assert(simd::kBlock == kSkinBlock && simd::kBlockAttributeFloats == kSkinBlockAttributeFloats &&
                  simd::kRowFloats == kPaletteRowFloats && simd::kPadding == kSkinPaddingLane &&
                  simd::kMaxGroups == kMaxInfluences,
              "kernel layout constants out of step with the public ones");

namespace {

// Rows 0..2 of each 3x4 matrix (row r = m[0][r], m[1][r], m[2][r], m[3][r]), one
// 64-byte entry per joint: done once per call so every influence reads one line.
void paletteRows(const SkinningJob& job) noexcept {
    const uint32_t n = job.stream->jointCount();
    for (uint32_t j = 0; j < n; ++j) {
        const Mat4& m = job.palette[j];
        float* row = job.palette_scratch + static_cast<size_t>(j) * kPaletteRowFloats;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) row[r * 4 + c] = m[c][r];
        row[12] = row[13] = row[14] = row[15] = 0.0f;
    }
}

simd::KernelArgs kernelArgs(const SkinningJob& job) noexcept {
    const SkinningStream& s = *job.stream;
    simd::KernelArgs a{};
    a.rows = job.palette_scratch;
    a.group_count = s.groupCount();
    for (uint32_t gi = 0; gi < s.groupCount(); ++gi) {
        const SkinningGroup& g = s.groups()[gi];
        a.groups[gi] = simd::KernelGroup{g.influences,
                                         g.block_count,
                                         s.attributes() + static_cast<size_t>(g.first_block) * kSkinBlockAttributeFloats,
                                         s.joints() + g.influence_offset,
                                         s.weights() + g.influence_offset,
                                         s.laneTargets(job.output.order) + static_cast<size_t>(g.first_block) * kSkinBlock};
    }
    a.positions = reinterpret_cast<unsigned char*>(job.output.positions);
    a.position_stride = job.output.position_stride;
    a.normals = reinterpret_cast<unsigned char*>(job.output.normals);
    a.normal_stride = job.output.normal_stride;
    return a;
}

template <void (*Kernel)(const simd::KernelArgs&) noexcept>
void runKernel(const SkinningJob& job) noexcept {
    paletteRows(job);
    Kernel(kernelArgs(job));
}

bool cpuHas(Isa isa) noexcept {
#if MLOD_SIMD_X86 && (defined(__GNUC__) || defined(__clang__))
    switch (isa) {
        case Isa::Scalar: return true;
        case Isa::Sse41: return __builtin_cpu_supports("sse4.1");
        case Isa::Avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
        case Isa::Avx512: return __builtin_cpu_supports("avx512f");
    }
    return false;
#else
    return isa == Isa::Scalar;
#endif
}

SkinKernelFn kernelFor(Isa isa) noexcept {
    switch (isa) {
#if MLOD_SIMD_X86
        case Isa::Sse41: return &runKernel<simd::skinSse41>;
        case Isa::Avx2: return &runKernel<simd::skinAvx2>;
        case Isa::Avx512: return &runKernel<simd::skinAvx512>;
#endif
        default: return &runKernel<simd::skinScalar>;
    }
}

}  // namespace

const char* isaName(Isa isa) noexcept {
    switch (isa) {
        case Isa::Scalar: return "scalar";
        case Isa::Sse41: return "sse41";
        case Isa::Avx2: return "avx2";
        case Isa::Avx512: return "avx512";
    }
    return "unknown";
}

bool isaAvailable(Isa isa) noexcept { return cpuHas(isa); }

SkinningKernels selectKernels(IsaPreference preference) noexcept {
    // Best starts at AVX2: the AVX-512 kernel measured no faster (docs/skinning.md), so it
    // runs only when forced. A forced ISA starts at itself; either falls back downwards.
    uint32_t start = preference == IsaPreference::Best ? static_cast<uint32_t>(Isa::Avx2)
                                                       : static_cast<uint32_t>(preference) - 1;
    if (start >= kIsaCount) start = 0;
    for (uint32_t i = start + 1; i-- > 0;) {
        const Isa isa = static_cast<Isa>(i);
        if (cpuHas(isa)) return SkinningKernels{isa, kernelFor(isa)};
    }
    return SkinningKernels{Isa::Scalar, kernelFor(Isa::Scalar)};
}

Result validateSkinningJob(const SkinningJob& job, const Logger& log) noexcept {
    if (!job.stream) return fail(log, Result::InvalidArgument, "skinning job: stream is null");
    const SkinningStream& s = *job.stream;
    if (s.vertexCount() == 0) return fail(log, Result::InvalidArgument, "skinning job: stream is empty (not built)");
    if (!job.palette) return fail(log, Result::InvalidArgument, "skinning job: palette is null");
    if (job.palette_size < s.jointCount())
        return fail(log, Result::InvalidArgument, "skinning job: palette has %u matrices, the stream uses %u",
                    job.palette_size, s.jointCount());
    if (!job.palette_scratch) return fail(log, Result::InvalidArgument, "skinning job: palette scratch is null");
    const SkinningOutput& o = job.output;
    if (o.order != SkinOutputOrder::Original && o.order != SkinOutputOrder::Grouped)
        return fail(log, Result::InvalidArgument, "skinning job: unknown output order %u", static_cast<uint32_t>(o.order));
    if (!o.positions) return fail(log, Result::InvalidArgument, "skinning job: output positions are null");
    if (o.position_stride < 3 * sizeof(float) || o.position_stride % sizeof(float) != 0)
        return fail(log, Result::InvalidArgument, "skinning job: position stride %zu (needs >= 12, a multiple of 4)",
                    o.position_stride);
    if (reinterpret_cast<uintptr_t>(o.positions) % alignof(float) != 0)
        return fail(log, Result::InvalidArgument, "skinning job: output positions are not float-aligned");
    if (o.normals) {
        if (!s.hasNormals())
            return fail(log, Result::InvalidArgument, "skinning job: normals requested but the mesh has none");
        if (o.normal_stride < 3 * sizeof(float) || o.normal_stride % sizeof(float) != 0)
            return fail(log, Result::InvalidArgument, "skinning job: normal stride %zu (needs >= 12, a multiple of 4)",
                        o.normal_stride);
        if (reinterpret_cast<uintptr_t>(o.normals) % alignof(float) != 0)
            return fail(log, Result::InvalidArgument, "skinning job: output normals are not float-aligned");
    }
    return Result::Ok;
}

Result skinWith(const SkinningKernels& kernels, const SkinningJob& job, const Logger& log) noexcept {
    if (!kernels.skin) return fail(log, Result::InvalidArgument, "skinning job: kernel table is empty (use selectKernels)");
    const Result r = validateSkinningJob(job, log);
    if (!ok(r)) return r;
    kernels.skin(job);
    return Result::Ok;
}

}  // namespace mlod
