// CPU linear blend skinning of a SkinningStream: a scalar reference and SSE4.1 / AVX2+FMA / AVX-512F
// kernels, picked once by cpuid into a table the caller owns (no global state).
// Kernels never allocate: the caller provides the output buffers; the palette is read in place.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mlod/core/log.hpp"
#include "mlod/core/math.hpp"
#include "mlod/simd/skinning_stream.hpp"

namespace mlod {

enum class Isa : uint32_t { Scalar = 0, Sse41 = 1, Avx2 = 2, Avx512 = 3 };
constexpr uint32_t kIsaCount = 4;
// "scalar", "sse41", "avx2", "avx512" (the benchmark names).
const char* isaName(Isa isa) noexcept;
// True when this build has the kernel and this CPU runs it (always true for Scalar).
bool isaAvailable(Isa isa) noexcept;

enum class IsaPreference : uint32_t {
    Best = 0,     // the fastest available kernel (docs/skinning.md: kBestIsa order)
    Scalar = 1,   // force the reference (tests, benchmarks, debugging)
    Sse41 = 2,    // force one ISA: if unavailable, the best available below it
    Avx2 = 3,
    Avx512 = 4,
};

// Where the kernels write. Strides are in bytes (12 for packed xyz; larger to write
// straight into interleaved vertex buffers); normals may be null.
struct SkinningOutput {
    float* positions = nullptr;
    size_t position_stride = 3 * sizeof(float);
    float* normals = nullptr;
    size_t normal_stride = 3 * sizeof(float);
    SkinOutputOrder order = SkinOutputOrder::Original;
    // false (default): normals are the blended 3x3 times the bind normal, for hosts that
    // normalize in the shader (their length is within the blend's shrink, about 1 - 1e-2
    // at 90 degrees between two joints). true: unit length (exact sqrt and division; a
    // zero-length result keeps the bind normal, like core skinMesh).
    bool unit_normals = false;
};

// Any float-aligned palette works; one starting on this boundary runs fastest (the kernels
// load each matrix as two 32-byte or one 64-byte register: a matrix straddling cache lines
// costs split loads, 10-15% of the kernel's time measured in docs/skinning.md).
constexpr size_t kPaletteAlignment = 64;

struct SkinningJob {
    const SkinningStream* stream = nullptr;
    const Mat4* palette = nullptr;  // model-space skinning matrices (core/pose.hpp skinningPalette), read as they are
    uint32_t palette_size = 0;      // at least stream->jointCount()
    SkinningOutput output;
};

// A kernel: job already validated (skinWith does it).
using SkinKernelFn = void (*)(const SkinningJob& job) noexcept;

struct SkinningKernels {
    Isa isa = Isa::Scalar;
    SkinKernelFn skin = nullptr;
};

// Chosen once (e.g. at context creation); a plain value, copy it where it is needed.
// A forced ISA this CPU does not run falls back to the best one below it (kernels.isa says
// which); resolveKernels refuses instead.
SkinningKernels selectKernels(IsaPreference preference = IsaPreference::Best) noexcept;

// Bit (1 << Isa) for every ISA this build has and this CPU runs (bit 0, scalar, always).
uint32_t availableIsaMask() noexcept;
// Best: the fastest kernel in `available`; a forced ISA: exactly that one, or
// Unsupported (logged, naming the ISA and the best available) when it is not in
// `available`; an unknown preference: InvalidArgument. Tests pass a reduced mask to
// play a CPU without AVX-512 (or AVX2).
Result resolveKernels(IsaPreference preference, uint32_t available, SkinningKernels* out, const Logger& log) noexcept;

// Checks the job (null pointers, palette size, strides, alignment, normals without
// source normals); logs the problem and returns InvalidArgument.
Result validateSkinningJob(const SkinningJob& job, const Logger& log) noexcept;

// Validates, then runs kernels.skin. Positions and (if requested) normals of every vertex
// are written; nothing else in the output buffers is touched.
Result skinWith(const SkinningKernels& kernels, const SkinningJob& job, const Logger& log) noexcept;

}  // namespace mlod
