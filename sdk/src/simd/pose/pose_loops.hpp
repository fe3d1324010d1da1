// The palette loops every ISA shares (pose_products.hpp), on an ISA's `Ops`:
//   Ops::Left left(const float* a)                       a's columns in registers
//   void mul4(const Left&, const float* b, float* out)   mul4's order: ((a0 b0 + a1 b1) + a2 b2) + a3 b3
//   void affineMul(const Left&, const float* b, float* out)  ((a0 b0 + a1 b1) + a2 b2), + a3 in column 3
//   bool affine(const float* b)                          b's last row is exactly 0 0 0 1 (== on floats)
// Included once per ISA file, with that file's flags.
#pragma once
#include <cstdint>
#include <cstring>

#include "simd/pose/pose_products.hpp"

namespace mlod::simd::pose_loops {
// Unnamed: each ISA file gets its own copy of every function here (none may be merged with
// a copy compiled for another ISA).
namespace {

constexpr uint32_t kFloats = 16;

template <class Ops, bool Indexed>
void paletteRun(const float* a, const float* b, const uint16_t* index, uint32_t n, float* out) noexcept {
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t d = Indexed ? index[i] : i;
        Ops::mul4(Ops::left(a + kFloats * i), b + kFloats * d, out + kFloats * d);
    }
}

template <class Ops>
void palette(const float* a, const float* b, const uint16_t* index, uint32_t n, float* out) noexcept {
    if (index) paletteRun<Ops, true>(a, b, index, n, out);
    else paletteRun<Ops, false>(a, b, nullptr, n, out);
}

// Batched by ancestor: consecutive held entries under the same kept A (a removed subtree's
// joints are consecutive in `removed`, which ascends) reuse M_A's registers.
template <class Ops>
void held(const HeldEntries& h) noexcept {
    // Locals: the copies below write through char-typed memcpy, which could alias h.
    const float* const model = h.model;
    const float* const removed_bind = h.removed_bind;
    const uint16_t* const removed = h.removed;
    const uint16_t* const compact = h.compact;
    const uint16_t* const merge = h.merge;
    float* const palette = h.palette;
    const uint32_t count = h.count;
    const bool copy_merged = h.copy_merged;
    uint32_t loaded = ~0u;
    typename Ops::Left m{};
    for (uint32_t i = 0; i < count; ++i) {
        const uint32_t r = removed[i];
        float* out = palette + kFloats * r;
        if (merge[r] != r) {
            if (copy_merged) std::memcpy(out, palette + kFloats * merge[r], kFloats * sizeof(float));
            continue;
        }
        const uint32_t a = compact[r];
        if (a != loaded) m = Ops::left(model + kFloats * a), loaded = a;
        const float* b = removed_bind + kFloats * r;
        if (Ops::affine(b)) Ops::affineMul(m, b, out);
        else Ops::mul4(m, b, out);
    }
}

template <class Ops>
constexpr PoseProducts table() noexcept {
    return PoseProducts{&palette<Ops>, &held<Ops>};
}

}  // namespace
}  // namespace mlod::simd::pose_loops
