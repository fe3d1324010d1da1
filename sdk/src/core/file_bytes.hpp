// Reading an input file whole (bounded by InputLimits::max_file_bytes before and while
// reading), and telling its kind by its first bytes rather than by its name.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mlod/core/log.hpp"

namespace mlod {

enum class FileKind { Glb, GltfJson, Bvh, Unknown };

// GLB: the magic "glTF". glTF JSON: '{' first (after a UTF-8 byte-order mark and white
// space). BVH: the keyword HIERARCHY first (same skipping). Needs no more than 64 bytes.
FileKind sniffFileKind(const unsigned char* data, size_t size) noexcept;
const char* fileKindName(FileKind kind) noexcept;

// FileNotFound (missing, a directory), LimitExceeded (larger than max_bytes), InvalidFormat
// (empty), IoError; each logged with the path. Reads in chunks: pipes report no size.
Result readFileBytes(const char* path, uint64_t max_bytes, const Logger& log, std::vector<unsigned char>& out);
// The first bytes of the file (up to `capacity`), for sniffing; same errors.
Result readFileHead(const char* path, uint64_t max_bytes, const Logger& log, unsigned char* out, size_t capacity,
                    size_t* out_size);

}  // namespace mlod
