// Skinning a bit-selected subset of a stream: inside each span, long runs of selected
// vertices become contiguous kernel spans and the rest one gather span (KernelSpan::inputs),
// batched on the stack like skinWith's.
#include "mlod/simd/skinning_selection.hpp"

#include "mlod/core/bits.hpp"
#include "simd/kernel_job_args.hpp"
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

// A block of consecutive selected vertices at least this long starts a contiguous piece
// (the kernel's own loop, one span set-up); shorter ones are gathered (an index load per
// vertex). Only the speed depends on it, never a result.
constexpr uint32_t kMinContiguousRun = 8;
constexpr uint32_t kPieces = 64;       // kernel spans per kernel call
constexpr uint32_t kGathered = 1024;   // gathered vertex indices per kernel call

// The kernel spans and gather indices of one kernel call, on the stack.
class Batch {
public:
    Batch(SpanKernel kernel, simd::KernelArgs& args) noexcept : kernel_(kernel), args_(args) {
        args_.spans = pieces_;
        args_.span_count = 0;
    }
    void add(const simd::KernelSpan& piece) noexcept {
        if (args_.span_count == kPieces) flush();
        pieces_[args_.span_count++] = piece;
    }
    // The set bits of one word, `offset` + bit being the span-local index (wraps modulo 2^32
    // for a span starting inside the word: only its own bits are set).
    void gatherBits(const simd::KernelSpan& span, uint32_t offset, uint64_t bits) noexcept {
        if (kGathered - used_ < 64 || args_.span_count == kPieces) flush();
        uint32_t n = 0;
        uint32_t* out = indices_ + used_;
        for (; bits; bits &= bits - 1) out[n++] = offset + lowestSetBit(bits);
        simd::KernelSpan* last = args_.span_count ? &pieces_[args_.span_count - 1] : nullptr;
        if (last && last->inputs && last->joints == span.joints && last->inputs + last->vertex_count == out) {
            last->vertex_count += n;
        } else {
            simd::KernelSpan piece = span;
            piece.vertex_count = n;
            piece.inputs = out;
            pieces_[args_.span_count++] = piece;
        }
        used_ += n;
    }
    void flush() noexcept {
        if (args_.span_count) kernel_(args_);
        args_.span_count = 0;
        used_ = 0;
    }

private:
    SpanKernel kernel_;
    simd::KernelArgs& args_;
    simd::KernelSpan pieces_[kPieces];
    uint32_t indices_[kGathered];
    uint32_t used_ = 0;
};

}  // namespace

Result skinSelectedWith(const SkinningKernels& kernels, const SkinningJob& job, const uint64_t* selected,
                        const Logger& log) noexcept {
    if (!kernels.skin) return fail(log, Result::InvalidArgument, "skinning job: kernel table is empty (use selectKernels)");
    const Result checked = validateSkinningJob(job, log);
    if (!ok(checked)) return checked;
    if (!selected) return fail(log, Result::InvalidArgument, "skinning job: the vertex selection is null");
    const SkinningStream& s = *job.stream;
    simd::KernelArgs a = simd::jobKernelArgs(job);
    const bool grouped = job.output.order == SkinOutputOrder::Grouped;
    Batch batch(spanKernel(kernels.isa), a);
    // One pass over the selection's words with a cursor on the spans (O(words + spans
    // touched)): in each word, the bits of one span at a time. A block of consecutive bits that
    // continues the pending contiguous piece, or is long enough, goes to the kernel as part of a
    // contiguous piece; other bits join the span's gather list.
    const uint32_t n = s.vertexCount(), span_count = s.spanCount();
    const SkinningSpan* spans = s.spans();
    uint32_t si = 0;
    simd::KernelSpan whole{};             // the current span as the kernels see it
    uint32_t whole_span = span_count;     // which span `whole` is
    uint32_t run_first = 0, run_end = 0;  // the pending contiguous piece, local to whole_span
    const auto flushRun = [&]() {
        if (run_end == run_first) return;
        const uint32_t c = whole.influences;
        simd::KernelSpan piece = whole;
        piece.vertex_count = run_end - run_first;
        if (piece.attributes) piece.attributes += static_cast<size_t>(run_first) * s.attributeFloats();
        if (piece.compact_attributes) piece.compact_attributes += static_cast<size_t>(run_first) * kCompactAttributeShorts;
        piece.joints += static_cast<size_t>(run_first) * c;
        if (c > 1 && piece.weights) piece.weights += static_cast<size_t>(run_first) * c;
        if (c > 1 && piece.compact_weights) piece.compact_weights += static_cast<size_t>(run_first) * c;
        if (piece.outputs) piece.outputs += run_first;
        else piece.first_output += run_first;
        batch.add(piece);
        run_first = run_end = 0;
    };
    for (uint32_t w = 0; w < bitWords(n); ++w) {
        uint64_t bits = selected[w];
        const uint32_t base = w << 6;
        if (n - base < 64) bits &= (uint64_t{1} << (n - base)) - 1;
        while (bits) {
            const uint32_t v = base + lowestSetBit(bits);
            while (spans[si].first_vertex + spans[si].vertex_count <= v) ++si;
            const SkinningSpan& sp = spans[si];
            if (whole_span != si) {
                flushRun();
                whole_span = si;
                simd::setStreamKernelSpan(whole, s, sp, grouped);
            }
            // This span's bits of the word.
            const uint32_t end = sp.first_vertex + sp.vertex_count;
            uint64_t mine = bits;
            if (end - base < 64) mine &= (uint64_t{1} << (end - base)) - 1;
            bits &= ~mine;
            const uint32_t lo = lowestSetBit(mine);
            const uint64_t block = mine >> lo;
            const uint32_t first = base + lo - sp.first_vertex;  // span-local
            if ((block & (block + 1)) == 0) {  // one block of consecutive bits
                const uint32_t len = block == ~uint64_t{0} ? 64 : lowestSetBit(~block);
                if (run_end == first && run_end != run_first) {
                    run_end += len;
                    continue;
                }
                if (len >= kMinContiguousRun) {
                    flushRun();
                    run_first = first;
                    run_end = first + len;
                    continue;
                }
            }
            batch.gatherBits(whole, base - sp.first_vertex, mine);
        }
    }
    flushRun();
    batch.flush();
    return Result::Ok;
}

}  // namespace mlod
