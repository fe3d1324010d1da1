// The skinning kernel's memory access pattern without its arithmetic, for
// BM_SkinningCrowdShare/pattern-* (bench_runtime.cpp): one job's spans walked as the
// kernel walks them, 8 vertices at a time, the attributes, joints and weights advancing
// together (one load a 64-byte line, each line once) and the outputs written as the chosen
// store form. Its time over the probe's is the ceiling the access pattern itself sets: what a
// kernel with free arithmetic would reach (docs/skinning.md "Out of cache").
#pragma once
#include <emmintrin.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>

#include "mlod/simd/skinning_kernels.hpp"

namespace mlod::bench {

enum class AccessPattern {
    KernelStores,  // inputs, and a 16-byte store a vertex and attribute 12 bytes apart (the packed kernel's)
    LineStores,    // inputs, and each whole 64-byte output line as four aligned 16-byte stores (the probe's)
    StreamLines,   // inputs, and whole output lines with non-temporal stores (no read for ownership)
    ReadsOnly,     // inputs only
    StoresOnly,    // the kernel's stores only
};

inline const char* accessPatternName(AccessPattern p) {
    switch (p) {
        case AccessPattern::KernelStores: return "kernel-stores";
        case AccessPattern::LineStores: return "line-stores";
        case AccessPattern::StreamLines: return "stream-lines";
        case AccessPattern::ReadsOnly: return "reads";
        case AccessPattern::StoresOnly: return "stores";
    }
    return "?";
}

namespace detail {

inline const unsigned char* lineFloor(const void* p) {
    return reinterpret_cast<const unsigned char*>(reinterpret_cast<uintptr_t>(p) & ~uintptr_t{63});
}
inline unsigned char* lineCeil(const void* p) {
    return reinterpret_cast<unsigned char*>((reinterpret_cast<uintptr_t>(p) + 63) & ~uintptr_t{63});
}

// One load per input line, each line once, up to `end`: the array's first byte, then the
// start of each following line (never a byte outside the array).
struct LineReader {
    const unsigned char* next;
    void upTo(const void* end, uint32_t& acc) noexcept {
        for (; next < static_cast<const unsigned char*>(end); next = lineFloor(next) + 64) acc += *next;
    }
};

// Whole output lines up to `end` (only lines inside the array: the partial first and last
// lines are left out, under 128 bytes an array).
template <bool kStream>
struct LineWriter {
    unsigned char* next;
    void upTo(const void* end, __m128 x) noexcept {
        for (; next + 64 <= static_cast<const unsigned char*>(end); next += 64)
            for (int k = 0; k < 4; ++k) {
                if (kStream) _mm_stream_ps(reinterpret_cast<float*>(next) + 4 * k, x);
                else _mm_store_ps(reinterpret_cast<float*>(next) + 4 * k, x);
            }
    }
};

template <AccessPattern P>
uint32_t walk(const SkinningJob& job) noexcept {
    constexpr bool kReads = P != AccessPattern::StoresOnly;
    constexpr bool kVertexStores = P == AccessPattern::KernelStores || P == AccessPattern::StoresOnly;
    constexpr bool kLines = P == AccessPattern::LineStores || P == AccessPattern::StreamLines;
    const SkinningStream& s = *job.stream;
    const uint32_t af = s.attributeFloats();
    const size_t n = s.vertexCount();
    float* const positions = job.output.positions;
    float* const normals = job.output.normals;
    uint32_t acc = 0;
    LineReader ra{reinterpret_cast<const unsigned char*>(s.attributes())},
        rj{reinterpret_cast<const unsigned char*>(s.joints())}, rw{reinterpret_cast<const unsigned char*>(s.weights())};
    LineWriter<P == AccessPattern::StreamLines> wp{lineCeil(positions)}, wn{lineCeil(normals ? normals : positions)};
    float v = 1.0f;
    for (uint32_t si = 0; si < s.spanCount(); ++si) {
        const SkinningSpan& sp = s.spans()[si];
        if (sp.indexed) std::abort();  // listed outputs: not a full-mesh stream (the crowd's are)
        const uint32_t c = sp.influences;
        const float* a = s.attributes() + static_cast<size_t>(sp.first_vertex) * af;
        const uint16_t* j = s.joints() + sp.joint_offset;
        const float* w = s.weights() + sp.weight_offset;
        float* po = positions + 3 * static_cast<size_t>(sp.first_output);
        float* no = normals ? normals + 3 * static_cast<size_t>(sp.first_output) : nullptr;
        for (uint32_t i = 0; i < sp.vertex_count; i += 8) {
            const uint32_t m = sp.vertex_count - i < 8 ? sp.vertex_count - i : 8;
            if (kReads) {
                ra.upTo(a + static_cast<size_t>(i + m) * af, acc);
                rj.upTo(j + static_cast<size_t>(i + m) * c, acc);
                if (c > 1) rw.upTo(w + static_cast<size_t>(i + m) * c, acc);
            }
            const __m128 x = _mm_set1_ps(v + static_cast<float>(acc & 1));
            if (kLines) {  // the lines wholly written by the vertices so far
                wp.upTo(po + 3 * static_cast<size_t>(i + m), x);
                if (no) wn.upTo(no + 3 * static_cast<size_t>(i + m), x);
            }
            for (uint32_t k = 0; kVertexStores && k < m; ++k) {
                const size_t o = 3 * static_cast<size_t>(i + k);
                const bool last = sp.first_output + i + k + 1 == n;  // exactly 12 bytes (what follows is not ours)
                if (last) po[o] = po[o + 1] = po[o + 2] = v;
                else _mm_storeu_ps(po + o, x);
                if (!no) continue;
                if (last) no[o] = no[o + 1] = no[o + 2] = v;
                else _mm_storeu_ps(no + o, x);
            }
            v += 1.0f;
        }
    }
    if (P == AccessPattern::StreamLines) _mm_sfence();
    return acc;
}

}  // namespace detail

// Walks one job (full-mesh stream, packed outputs, Original order: the crowd's jobs);
// returns a value derived from the lines read (the caller sinks it).
inline uint32_t walkAccessPattern(AccessPattern p, const SkinningJob& job) noexcept {
    switch (p) {
        case AccessPattern::KernelStores: return detail::walk<AccessPattern::KernelStores>(job);
        case AccessPattern::LineStores: return detail::walk<AccessPattern::LineStores>(job);
        case AccessPattern::StreamLines: return detail::walk<AccessPattern::StreamLines>(job);
        case AccessPattern::ReadsOnly: return detail::walk<AccessPattern::ReadsOnly>(job);
        case AccessPattern::StoresOnly: return detail::walk<AccessPattern::StoresOnly>(job);
    }
    return 0;
}

}  // namespace mlod::bench
