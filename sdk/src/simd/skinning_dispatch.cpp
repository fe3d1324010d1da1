// Kernel selection (cpuid, once, into a caller-owned table), job validation, and the
// baseline-compiled wrapper that flattens a job's spans for the kernels.
#include "mlod/simd/skinning_kernels.hpp"

#include "simd/kernel_job_args.hpp"
#include "simd/simd.hpp"

namespace mlod {

static_assert(simd::kAttributeFloats == kSkinAttributeFloats && simd::kPositionFloats == kSkinPositionFloats &&
              simd::kAttributePadFloats == kSkinAttributePadFloats &&
                  simd::kMaxInfluenceCount == kMaxInfluences,
              "kernel layout constants out of step with the public ones");
static_assert(simd::kCompactAttributeShorts == kCompactAttributeShorts &&
                  simd::kCompactWeightScale == 1.0f / kCompactWeightSteps &&
                  simd::kCompactNormalScale == 1.0f / kCompactNormalSteps,
              "compact stream constants out of step with the kernels' decode");
static_assert(sizeof(Mat4) == simd::kMatrixFloats * sizeof(float), "the kernels read Mat4 palettes as 16 floats");

namespace {

// Spans flattened for the kernels, a bounded batch at a time (no allocation: the job's
// spans may be many, the stack holds kBatch).
constexpr uint32_t kBatch = 64;

template <void (*Kernel)(const simd::KernelArgs&) noexcept>
void runKernel(const SkinningJob& job) noexcept {
    const SkinningStream& s = *job.stream;
    simd::KernelSpan batch[kBatch];
    simd::KernelArgs a = simd::jobKernelArgs(job);
    a.spans = batch;
    const bool grouped = job.output.order == SkinOutputOrder::Grouped;
    for (uint32_t first = 0; first < s.spanCount(); first += kBatch) {
        a.span_count = s.spanCount() - first < kBatch ? s.spanCount() - first : kBatch;
        for (uint32_t i = 0; i < a.span_count; ++i) simd::setStreamKernelSpan(batch[i], s, s.spans()[first + i], grouped);
        Kernel(a);
    }
}

bool cpuHas(Isa isa) noexcept {
#if MLOD_SIMD_X86 && (defined(__GNUC__) || defined(__clang__))
    switch (isa) {
        case Isa::Scalar: return true;
        case Isa::Sse41: return __builtin_cpu_supports("sse4.1");
        case Isa::Avx2: return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
        case Isa::Avx512: return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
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

uint32_t availableIsaMask() noexcept {
    uint32_t mask = 0;
    for (uint32_t i = 0; i < kIsaCount; ++i)
        if (cpuHas(static_cast<Isa>(i))) mask |= 1u << i;
    return mask;
}

namespace {

// Best's order, fastest first (docs/skinning.md "Measured" says why).
constexpr Isa kBestOrder[kIsaCount] = {Isa::Avx2, Isa::Avx512, Isa::Sse41, Isa::Scalar};

Isa bestIn(uint32_t available) noexcept {
    for (Isa isa : kBestOrder)
        if (available & (1u << static_cast<uint32_t>(isa))) return isa;
    return Isa::Scalar;
}

}  // namespace

SkinningKernels selectKernels(IsaPreference preference) noexcept {
    const uint32_t available = availableIsaMask();
    if (preference == IsaPreference::Best) return SkinningKernels{bestIn(available), kernelFor(bestIn(available))};
    // A forced ISA starts at itself and falls back downwards.
    uint32_t start = static_cast<uint32_t>(preference) - 1;
    if (start >= kIsaCount) start = 0;
    for (uint32_t i = start + 1; i-- > 0;)
        if (available & (1u << i)) return SkinningKernels{static_cast<Isa>(i), kernelFor(static_cast<Isa>(i))};
    return SkinningKernels{Isa::Scalar, kernelFor(Isa::Scalar)};
}

Result resolveKernels(IsaPreference preference, uint32_t available, SkinningKernels* out, const Logger& log) noexcept {
    if (!out) return fail(log, Result::InvalidArgument, "skinning kernels: output is null");
    available |= 1u;  // the scalar kernel always runs
    const uint32_t p = static_cast<uint32_t>(preference);
    if (p > kIsaCount) return fail(log, Result::InvalidArgument, "skinning kernels: unknown ISA preference %u", p);
    const Isa isa = preference == IsaPreference::Best ? bestIn(available) : static_cast<Isa>(p - 1);
    if (!(available & (1u << static_cast<uint32_t>(isa))))
        return fail(log, Result::Unsupported, "skinning kernels: %s requested, but this %s; the best available is %s",
                    isaName(isa), cpuHas(isa) ? "run excludes it" : "CPU (or build) does not run it",
                    isaName(bestIn(available)));
    *out = SkinningKernels{isa, kernelFor(isa)};
    return Result::Ok;
}

Result validateSkinningJob(const SkinningJob& job, const Logger& log) noexcept {
    if (!job.stream) return fail(log, Result::InvalidArgument, "skinning job: stream is null");
    const SkinningStream& s = *job.stream;
    if (s.vertexCount() == 0) return fail(log, Result::InvalidArgument, "skinning job: stream is empty (not built)");
    if (!job.palette) return fail(log, Result::InvalidArgument, "skinning job: palette is null");
    if (job.palette_size < s.jointCount())
        return fail(log, Result::InvalidArgument, "skinning job: palette has %u matrices, the stream uses %u",
                    job.palette_size, s.jointCount());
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
