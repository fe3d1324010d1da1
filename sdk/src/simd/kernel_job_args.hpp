// A skinning job as the kernels see it: the job-wide arguments, and one stream span as a
// kernel span. The one translation from SkinningJob/SkinningStream to simd::Kernel*, used by
// the whole-stream wrapper (skinning_dispatch.cpp) and the selected-vertex one
// (skinning_selection.cpp).
#pragma once
#include "mlod/simd/skinning_kernels.hpp"
#include "simd/simd.hpp"

namespace mlod::simd {

// Palette, outputs and normal mode of `job`; spans and span_count are the caller's.
inline KernelArgs jobKernelArgs(const SkinningJob& job) noexcept {
    const SkinningStream& s = *job.stream;
    const SkinningOutput& o = job.output;
    KernelArgs a{};
    a.palette = &job.palette[0][0][0];
    a.positions = reinterpret_cast<unsigned char*>(o.positions);
    a.position_stride = o.position_stride;
    a.normals = reinterpret_cast<unsigned char*>(o.normals);
    a.normal_stride = o.normal_stride;
    a.normal_mode = !o.normals ? NormalMode::None : o.unit_normals ? NormalMode::Unit : NormalMode::Blended;
    a.decode = s.compact() ? s.decodeBox() : nullptr;
    return a;
}

// Span `sp` of stream `s` whole; `grouped`: outputs in the stream's vertex order.
inline KernelSpan streamKernelSpan(const SkinningStream& s, const SkinningSpan& sp, bool grouped) noexcept {
    KernelSpan k{sp.influences,
                 sp.vertex_count,
                 nullptr,
                 s.joints() + sp.joint_offset,
                 nullptr,
                 grouped ? sp.first_vertex : sp.first_output,
                 grouped || !sp.indexed ? nullptr : s.outputIndices() + sp.index_offset};
    if (s.compact()) {
        k.compact_attributes = s.compactAttributes() + static_cast<size_t>(sp.first_vertex) * kCompactAttributeShorts;
        k.compact_weights = s.compactWeights() + sp.weight_offset;
    } else {
        k.attributes = s.attributes() + static_cast<size_t>(sp.first_vertex) * kSkinAttributeFloats;
        k.weights = s.weights() + sp.weight_offset;
    }
    return k;
}

}  // namespace mlod::simd
