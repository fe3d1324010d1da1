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
    a.normal_mode = !s.hasNormals() ? NormalMode::Absent
                    : !o.normals    ? NormalMode::None
                    : o.unit_normals ? NormalMode::Unit
                                     : NormalMode::Blended;
    a.decode = s.compact() ? s.decodeBox() : nullptr;
    return a;
}

// Span `sp` of stream `s` whole, written into `k` field by field; `grouped`: outputs in the
// stream's vertex order. In place, not returned: a returned temporary was built with 8-byte
// stores and copied with 16-byte loads, which cannot forward from them (a stall per load,
// most of a small mesh's call).
inline void setStreamKernelSpan(KernelSpan& k, const SkinningStream& s, const SkinningSpan& sp, bool grouped) noexcept {
    const bool compact = s.compact();
    k.influences = sp.influences;
    k.vertex_count = sp.vertex_count;
    k.attributes = compact ? nullptr : s.attributes() + static_cast<size_t>(sp.first_vertex) * s.attributeFloats();
    k.joints = s.joints() + sp.joint_offset;
    k.weights = compact ? nullptr : s.weights() + sp.weight_offset;
    k.first_output = grouped ? sp.first_vertex : sp.first_output;
    k.outputs = grouped || !sp.indexed ? nullptr : s.outputIndices() + sp.index_offset;
    k.inputs = nullptr;
    k.compact_attributes =
        compact ? s.compactAttributes() + static_cast<size_t>(sp.first_vertex) * kCompactAttributeShorts : nullptr;
    k.compact_weights = compact ? s.compactWeights() + sp.weight_offset : nullptr;
}

}  // namespace mlod::simd
