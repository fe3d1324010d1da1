// CPU skinning of a selection of a stream's vertices through the same SIMD kernels as
// skinWith: the incremental mesh mode's active vertices, which change with every record a
// character applies or undoes, skinned from one stream of every vertex its type holds.
// docs/skinning.md, "Selected vertices".
#pragma once
#include <cstdint>

#include "mlod/simd/skinning_kernels.hpp"

namespace mlod {

// Validates the job as skinWith does, then writes positions (and normals) of exactly the
// stream vertices whose bit is set in `selected` (bit i % 64 of word i / 64 for stream
// index i; bitWords(stream vertexCount()) words, bits past the count ignored), each to the
// output its order names; nothing else is touched. Each run of consecutive selected vertices
// within a span is handed to the kernel as a contiguous piece of that span, so the result
// equals skinWith's bit for bit on those vertices. Allocates nothing (a bounded batch on the stack).
// InvalidArgument (logged): a bad job, or `selected` null.
Result skinSelectedWith(const SkinningKernels& kernels, const SkinningJob& job, const uint64_t* selected,
                        const Logger& log) noexcept;

}  // namespace mlod
