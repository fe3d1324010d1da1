// Skinning a bit-selected subset of a stream: runs of selected vertices inside each span
// become contiguous kernel spans (simd.hpp KernelSpan), batched like skinWith's.
#include "mlod/simd/skinning_selection.hpp"

#include "mlod/core/bits.hpp"
#include "simd/simd.hpp"

namespace mlod {

namespace {

using SpanKernel = void (*)(const simd::KernelArgs&) noexcept;

SpanKernel spanKernel(Isa isa) noexcept {
    switch (isa) {
#if MLOD_SIMD_X86
        case Isa::Sse41: return &simd::skinSse41;
        case Isa::Avx2: return &simd::skinAvx2;
        case Isa::Avx512: return &simd::skinAvx512;
#endif
        default: return &simd::skinScalar;
    }
}

// The first set (want == true) or clear bit at or after i, or end.
template <bool kWantSet>
uint32_t nextBit(const uint64_t* bits, uint32_t i, uint32_t end) noexcept {
    while (i < end) {
        const uint64_t w = (kWantSet ? bits[i >> 6] : ~bits[i >> 6]) >> (i & 63);
        if (w) {
            i += lowestSetBit(w);
            return i < end ? i : end;
        }
        i = (i | 63) + 1;
    }
    return end;
}

constexpr uint32_t kBatch = 64;  // kernel spans on the stack per kernel call

}  // namespace

Result skinSelectedWith(const SkinningKernels& kernels, const SkinningJob& job, const uint64_t* selected,
                        const Logger& log) noexcept {
    if (!kernels.skin) return fail(log, Result::InvalidArgument, "skinning job: kernel table is empty (use selectKernels)");
    const Result checked = validateSkinningJob(job, log);
    if (!ok(checked)) return checked;
    if (!selected) return fail(log, Result::InvalidArgument, "skinning job: the vertex selection is null");
    const SpanKernel kernel = spanKernel(kernels.isa);
    const SkinningStream& s = *job.stream;
    const SkinningOutput& o = job.output;
    simd::KernelSpan batch[kBatch];
    simd::KernelArgs a{};
    a.palette = &job.palette[0][0][0];
    a.spans = batch;
    a.positions = reinterpret_cast<unsigned char*>(o.positions);
    a.position_stride = o.position_stride;
    a.normals = reinterpret_cast<unsigned char*>(o.normals);
    a.normal_stride = o.normal_stride;
    a.normal_mode = !o.normals ? simd::NormalMode::None : o.unit_normals ? simd::NormalMode::Unit : simd::NormalMode::Blended;
    const bool grouped = o.order == SkinOutputOrder::Grouped;
    a.span_count = 0;
    for (uint32_t si = 0; si < s.spanCount(); ++si) {
        const SkinningSpan& sp = s.spans()[si];
        const uint32_t c = sp.influences, end = sp.first_vertex + sp.vertex_count;
        for (uint32_t i = nextBit<true>(selected, sp.first_vertex, end); i < end;) {
            const uint32_t stop = nextBit<false>(selected, i, end);
            const uint32_t at = i - sp.first_vertex;  // into the span
            batch[a.span_count++] = simd::KernelSpan{
                c,
                stop - i,
                s.attributes() + static_cast<size_t>(i) * kSkinAttributeFloats,
                s.joints() + sp.joint_offset + static_cast<size_t>(at) * c,
                s.weights() + sp.weight_offset + (c > 1 ? static_cast<size_t>(at) * c : 0),
                grouped ? i : sp.first_output + (sp.indexed ? 0 : at),
                grouped || !sp.indexed ? nullptr : s.outputIndices() + sp.index_offset + at};
            if (a.span_count == kBatch) {
                kernel(a);
                a.span_count = 0;
            }
            i = nextBit<true>(selected, stop, end);
        }
    }
    if (a.span_count) kernel(a);
    return Result::Ok;
}

}  // namespace mlod
