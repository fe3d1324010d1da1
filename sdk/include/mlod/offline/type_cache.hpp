// The LoD cache file: a built CharacterType written to bytes and read back, so an engine
// cooks its character types offline and loads them in a fraction of the build's time.
// Versioned, little-endian on every host, checksummed (docs/cache_format.md). Loading treats
// the bytes as untrusted: every count, offset and index is checked, then the loaded type is
// validated against the invariants the run time relies on and against InputLimits.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mlod/core/limits.hpp"
#include "mlod/offline/character_type.hpp"

namespace mlod {

constexpr char kTypeCacheMagic[8] = {'M', 'L', 'O', 'D', 'T', 'Y', 'P', 'E'};
// Bump on any change of what the file holds (a field added to cache_fields.hpp).
constexpr uint32_t kTypeCacheFormatVersion = 11;  // 11: the mesh's pose 0 palette is the bind pose skinned (was identity), bounding_radius_; 10: options.skeleton_hold, window_reduced_ (Curve holds); 9: a baked clip's key stride at most keys - 1; 7: baked palettes (baked_clips_, baked_rows_, options.baked_bytes_limit); 2: level costs, compact skinning input and attribute padding; 3: mesh reach stages (aggressive, removed_components, safe_record_count); 4: drift profiles; 5: velocity-change profiles; 6: options.compact_streams; 8: 3-float attributes in streams without normals
constexpr size_t kTypeCacheHeaderBytes = 64;

// True when `data` starts with the cache file's magic (needs 8 bytes).
bool isTypeCache(const unsigned char* data, size_t size) noexcept;

// Bytes the file of `type` takes (header included). The type must be built.
size_t typeCacheSize(const CharacterType& type);
// Writes the file into `out` (typeCacheSize bytes); InvalidArgument (logged) when `capacity`
// is smaller or the type is not built. Deterministic: the same type gives the same bytes.
Result writeTypeCache(const CharacterType& type, unsigned char* out, size_t capacity, const Logger& log);
// Writes the file at `path` (replaced whole: written to a temporary beside it, then renamed).
// IoError (logged with the path) when it cannot be written.
Result saveTypeCache(const CharacterType& type, const char* path, const Logger& log);

// Reads a type from the bytes of a cache file; `context` names it in messages. Refuses:
// InvalidFormat (not a cache file, truncated, bad checksum, malformed encoding),
// VersionMismatch (another format version, or a build of another layout), InvalidData
// (an index, count or invariant broken), LimitExceeded (past `limits`). `out` must be
// freshly constructed; it draws from its own memory resource. On failure it is unusable.
Result loadTypeCache(const unsigned char* data, size_t size, const InputLimits& limits, const char* context,
                     const Logger& log, CharacterType& out);
// The same from a file (FileNotFound, IoError and limits.max_file_bytes as for assets).
Result loadTypeCacheFile(const char* path, const InputLimits& limits, const Logger& log, CharacterType& out);

// The header's fields, for tools and tests (offsets: docs/cache_format.md).
struct TypeCacheHeader {
    uint32_t format_version = 0;
    uint32_t header_bytes = 0;
    uint64_t layout_fingerprint = 0;
    uint64_t payload_bytes = 0;
    uint64_t payload_checksum = 0;
    uint64_t header_checksum = 0;
};
// This build's layout fingerprint (what a file must carry to be read).
uint64_t typeCacheLayoutFingerprint();
// Recomputes both checksums of a file in place (tests and the fuzzer forge files whose
// structure, not checksum, is wrong). False when the bytes are too short for the header.
bool resealTypeCache(unsigned char* data, size_t size) noexcept;

}  // namespace mlod
