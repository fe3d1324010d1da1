// The cache file's checksum: XXH64 (Yann Collet's xxHash, 64-bit, seed 0), written here
// from its published specification. A real 64-bit hash at memory speed: four 8-byte lanes.
#pragma once
#include <cstddef>
#include <cstdint>

namespace mlod {

uint64_t hash64(const void* data, size_t size, uint64_t seed = 0) noexcept;

}  // namespace mlod
