#include "core/file_bytes.hpp"

#include <cstdio>
#include <cstring>
#include <sys/stat.h>

#include "mlod/core/limits.hpp"

namespace mlod {
namespace {

size_t skipBomAndSpace(const unsigned char* data, size_t size) noexcept {
    size_t at = size >= 3 && data[0] == 0xEF && data[1] == 0xBB && data[2] == 0xBF ? 3 : 0;
    while (at < size && (data[at] == ' ' || data[at] == '\t' || data[at] == '\r' || data[at] == '\n')) ++at;
    return at;
}

// The path names a readable regular file no larger than max_bytes.
Result checkFile(const char* path, uint64_t max_bytes, const Logger& log) {
    struct stat st;
    if (stat(path, &st) != 0) return fail(log, Result::FileNotFound, "%s: no such file", path);
    if (S_ISDIR(st.st_mode)) return fail(log, Result::FileNotFound, "%s: is a directory, not a file", path);
    if (S_ISREG(st.st_mode) && st.st_size == 0) return fail(log, Result::InvalidFormat, "%s: the file is empty", path);
    if (S_ISREG(st.st_mode))
        return checkLimit(log, path, "bytes", static_cast<double>(st.st_size), static_cast<double>(max_bytes),
                          "max_file_bytes");
    return Result::Ok;
}

}  // namespace

FileKind sniffFileKind(const unsigned char* data, size_t size) noexcept {
    if (size >= 4 && std::memcmp(data, "glTF", 4) == 0) return FileKind::Glb;
    const size_t at = skipBomAndSpace(data, size);
    if (at < size && data[at] == '{') return FileKind::GltfJson;
    if (size - at >= 9 && std::memcmp(data + at, "HIERARCHY", 9) == 0) return FileKind::Bvh;
    return FileKind::Unknown;
}

const char* fileKindName(FileKind kind) noexcept {
    switch (kind) {
        case FileKind::Glb: return "binary glTF";
        case FileKind::GltfJson: return "glTF JSON";
        case FileKind::Bvh: return "BVH";
        case FileKind::Unknown: break;
    }
    return "unknown";
}

Result readFileBytes(const char* path, uint64_t max_bytes, const Logger& log, std::vector<unsigned char>& out) {
    out.clear();
    Result r = checkFile(path, max_bytes, log);
    if (!ok(r)) return r;
    std::FILE* f = std::fopen(path, "rb");
    if (!f) return fail(log, Result::IoError, "%s: cannot open the file", path);
    unsigned char chunk[65536];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) {
        if (out.size() + n > max_bytes) {  // a file that grew, or a pipe
            std::fclose(f);
            out.clear();
            return checkLimit(log, path, "bytes or more", static_cast<double>(max_bytes) + 1.0,
                              static_cast<double>(max_bytes), "max_file_bytes");
        }
        out.insert(out.end(), chunk, chunk + n);
    }
    const bool read_error = std::ferror(f) != 0;
    std::fclose(f);
    if (read_error) return fail(log, Result::IoError, "%s: read error", path);
    if (out.empty()) return fail(log, Result::InvalidFormat, "%s: the file is empty", path);
    return Result::Ok;
}

Result readFileHead(const char* path, uint64_t max_bytes, const Logger& log, unsigned char* out, size_t capacity,
                    size_t* out_size) {
    *out_size = 0;
    Result r = checkFile(path, max_bytes, log);
    if (!ok(r)) return r;
    std::FILE* f = std::fopen(path, "rb");
    if (!f) return fail(log, Result::IoError, "%s: cannot open the file", path);
    const size_t n = std::fread(out, 1, capacity, f);
    const bool read_error = std::ferror(f) != 0;
    std::fclose(f);
    if (read_error) return fail(log, Result::IoError, "%s: read error", path);
    if (n == 0) return fail(log, Result::InvalidFormat, "%s: the file is empty", path);
    *out_size = n;
    return Result::Ok;
}

}  // namespace mlod
