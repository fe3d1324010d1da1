// Writing and loading the LoD cache file: the 64-byte header (magic, versions, sizes,
// checksums), then the payload the visitor of cache_fields.hpp encodes.
#include "mlod/offline/type_cache.hpp"

#include <cstdio>
#include <cstring>
#include <vector>

#include "core/file_bytes.hpp"
#include "offline/cache_fields.hpp"

namespace mlod {
namespace {

// Header layout (little-endian), docs/cache_format.md.
constexpr size_t kOffMagic = 0, kOffVersion = 8, kOffHeaderBytes = 12, kOffFingerprint = 16, kOffPayloadBytes = 24,
                 kOffPayloadChecksum = 32, kOffHeaderChecksum = 56;

void put32(unsigned char* p, uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
void put64(unsigned char* p, uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
uint32_t get32(const unsigned char* p) noexcept {
    uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}
uint64_t get64(const unsigned char* p) noexcept {
    uint64_t v = 0;
    for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
    return v;
}

// Constants the encoding assumes besides the visited layout.
uint64_t computeFingerprint() {
    CacheSchema schema;
    CharacterType probe;
    schema(probe);
    const uint64_t constants[4] = {schema.hash, kMaxInfluences, kSkinAttributeFloats, sizeof(Transform)};
    return hash64(constants, sizeof constants);
}

void seal(unsigned char* data, size_t payload_bytes) noexcept {
    put64(data + kOffPayloadChecksum, hash64(data + kTypeCacheHeaderBytes, payload_bytes));
    put64(data + kOffHeaderChecksum, hash64(data, kOffHeaderChecksum));
}

}  // namespace

uint64_t typeCacheLayoutFingerprint() {
    static const uint64_t fingerprint = computeFingerprint();
    return fingerprint;
}

bool isTypeCache(const unsigned char* data, size_t size) noexcept {
    return data && size >= sizeof kTypeCacheMagic && std::memcmp(data, kTypeCacheMagic, sizeof kTypeCacheMagic) == 0;
}

size_t typeCacheSize(const CharacterType& type) {
    CacheWriter sizer(nullptr);
    sizer(const_cast<CharacterType&>(type));
    return kTypeCacheHeaderBytes + sizer.size();
}

Result writeTypeCache(const CharacterType& type, unsigned char* out, size_t capacity, const Logger& log) {
    if (!type.built()) return fail(log, Result::InvalidArgument, "cache file: the character type is not built");
    const size_t size = typeCacheSize(type);
    if (!out || capacity < size)
        return fail(log, Result::InvalidArgument, "%s: cache file: %zu bytes needed, the buffer has %zu", type.name(),
                    size, out ? capacity : size_t(0));
    std::memset(out, 0, kTypeCacheHeaderBytes);
    std::memcpy(out + kOffMagic, kTypeCacheMagic, sizeof kTypeCacheMagic);
    put32(out + kOffVersion, kTypeCacheFormatVersion);
    put32(out + kOffHeaderBytes, static_cast<uint32_t>(kTypeCacheHeaderBytes));
    put64(out + kOffFingerprint, typeCacheLayoutFingerprint());
    put64(out + kOffPayloadBytes, size - kTypeCacheHeaderBytes);
    CacheWriter writer(out + kTypeCacheHeaderBytes);
    writer(const_cast<CharacterType&>(type));
    seal(out, size - kTypeCacheHeaderBytes);
    return Result::Ok;
}

bool resealTypeCache(unsigned char* data, size_t size) noexcept {
    if (!data || size < kTypeCacheHeaderBytes) return false;
    put64(data + kOffPayloadBytes, size - kTypeCacheHeaderBytes);
    seal(data, size - kTypeCacheHeaderBytes);
    return true;
}

Result saveTypeCache(const CharacterType& type, const char* path, const Logger& log) {
    if (!path) return fail(log, Result::InvalidArgument, "cache file: the path is NULL");
    if (!type.built()) return fail(log, Result::InvalidArgument, "%s: cache file: the character type is not built", path);
    Array<unsigned char> bytes(typeCacheSize(type), 0, type.mesh().triangles.get_allocator());
    Result r = writeTypeCache(type, bytes.data(), bytes.size(), log);
    if (!ok(r)) return r;
    String temp(path, type.mesh().triangles.get_allocator());
    temp += ".partial";
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (!f) return fail(log, Result::IoError, "%s: cannot create the file", temp.c_str());
    const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    const bool closed = std::fclose(f) == 0;
    if (!written || !closed || std::rename(temp.c_str(), path) != 0) {
        std::remove(temp.c_str());
        return fail(log, Result::IoError, "%s: cannot write the file", path);
    }
    return Result::Ok;
}

Result loadTypeCache(const unsigned char* data, size_t size, const InputLimits& limits, const char* context,
                     const Logger& log, CharacterType& out) {
    if (!context) context = "cache file";
    if (!data) return fail(log, Result::InvalidArgument, "%s: cache file: no bytes", context);
    if (!isTypeCache(data, size))
        return fail(log, Result::InvalidFormat, "%s: not an mlod cache file (no MLODTYPE magic)", context);
    if (size < kTypeCacheHeaderBytes)
        return fail(log, Result::InvalidFormat, "%s: cache file: truncated header (%zu of %zu bytes)", context, size,
                    kTypeCacheHeaderBytes);
    const uint32_t version = get32(data + kOffVersion);
    if (version != kTypeCacheFormatVersion)
        return fail(log, Result::VersionMismatch,
                    "%s: cache file format version %u, this library reads version %u (cook it again)", context, version,
                    kTypeCacheFormatVersion);
    if (get64(data + kOffHeaderChecksum) != hash64(data, kOffHeaderChecksum))
        return fail(log, Result::InvalidFormat, "%s: cache file: header checksum mismatch (corrupt file)", context);
    if (get32(data + kOffHeaderBytes) != kTypeCacheHeaderBytes)
        return fail(log, Result::InvalidFormat, "%s: cache file: header of %u bytes (expected %zu)", context,
                    get32(data + kOffHeaderBytes), kTypeCacheHeaderBytes);
    for (size_t i = 40; i < kOffHeaderChecksum; ++i)
        if (data[i] != 0) return fail(log, Result::InvalidFormat, "%s: cache file: reserved header byte %zu is set", context, i);
    if (get64(data + kOffFingerprint) != typeCacheLayoutFingerprint())
        return fail(log, Result::VersionMismatch,
                    "%s: cache file written by a build of another data layout (fingerprint %016llx, this build %016llx): "
                    "cook it again",
                    context, static_cast<unsigned long long>(get64(data + kOffFingerprint)),
                    static_cast<unsigned long long>(typeCacheLayoutFingerprint()));
    const uint64_t payload = get64(data + kOffPayloadBytes);
    if (payload != size - kTypeCacheHeaderBytes)
        return fail(log, Result::InvalidFormat, "%s: cache file: %llu payload bytes announced, %zu present (truncated?)",
                    context, static_cast<unsigned long long>(payload), size - kTypeCacheHeaderBytes);
    if (get64(data + kOffPayloadChecksum) != hash64(data + kTypeCacheHeaderBytes, static_cast<size_t>(payload)))
        return fail(log, Result::InvalidFormat, "%s: cache file: payload checksum mismatch (corrupt file)", context);
    CacheReader reader(data + kTypeCacheHeaderBytes, static_cast<size_t>(payload));
    reader(out);
    if (reader.failed()) return fail(log, reader.result(), "%s: cache file: %s", context, reader.message());
    if (reader.position() != payload)
        return fail(log, Result::InvalidFormat, "%s: cache file: %llu bytes after the type", context,
                    static_cast<unsigned long long>(payload - reader.position()));
    const Result valid = CacheAccess::validate(out, limits, context, log);
    if (!ok(valid)) return valid;
    CacheAccess::markLoaded(out, context);
    return Result::Ok;
}

Result loadTypeCacheFile(const char* path, const InputLimits& limits, const Logger& log, CharacterType& out) {
    if (!path) return fail(log, Result::InvalidArgument, "cache file: the path is NULL");
    std::vector<unsigned char> bytes;
    const Result r = readFileBytes(path, limits.max_file_bytes, log, bytes);
    if (!ok(r)) return r;
    return loadTypeCache(bytes.data(), bytes.size(), limits, path, log, out);
}

}  // namespace mlod
