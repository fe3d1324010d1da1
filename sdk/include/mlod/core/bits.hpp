// Bit sets as arrays of 64-bit words (bit i is bit i % 64 of word i / 64): the lowest set
// bit of a word, and a visit of every set bit in ascending order.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mlod {

inline size_t bitWords(size_t bits) noexcept { return (bits + 63) / 64; }

// Index of the lowest set bit of w (w != 0).
inline uint32_t lowestSetBit(uint64_t w) noexcept {
#if defined(__GNUC__) || defined(__clang__)
    return static_cast<uint32_t>(__builtin_ctzll(w));
#else
    uint32_t n = 0;
    while (!(w & 1u)) {
        w >>= 1;
        ++n;
    }
    return n;
#endif
}

// Calls f(i) for every set bit i of words[0 .. word_count), ascending.
template <class F>
inline void forEachSetBit(const uint64_t* words, size_t word_count, F&& f) {
    for (size_t w = 0; w < word_count; ++w)
        for (uint64_t b = words[w]; b; b &= b - 1) f(static_cast<uint32_t>(w * 64 + lowestSetBit(b)));
}

}  // namespace mlod
