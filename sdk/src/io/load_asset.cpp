#include <cctype>
#include <cstring>
#include <sys/stat.h>

#include "mlod/io/import.hpp"

namespace mlod {
namespace {

bool endsWith(const char* path, const char* suffix) {
    const size_t n = std::strlen(path), m = std::strlen(suffix);
    if (n < m) return false;
    for (size_t i = 0; i < m; ++i)
        if (std::tolower(static_cast<unsigned char>(path[n - m + i])) != suffix[i]) return false;
    return true;
}

}  // namespace

Result loadAsset(const char* path, const ImportOptions& options, const Logger& log, Asset& out) {
    clearAsset(out);
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): a file path is required");
    struct stat st;
    if (stat(path, &st) != 0) return fail(log, Result::FileNotFound, "%s: no such file", path);
    if (S_ISDIR(st.st_mode)) return fail(log, Result::FileNotFound, "%s: is a directory, not a file", path);
    if (st.st_size == 0) return fail(log, Result::InvalidFormat, "%s: the file is empty", path);
    if (endsWith(path, ".gltf") || endsWith(path, ".glb")) return importGltf(path, options, log, out);
    if (endsWith(path, ".bvh")) return importBvh(path, options, log, out);
    return fail(log, Result::Unsupported, "%s: unknown file type (expected .gltf, .glb or .bvh)", path);
}

}  // namespace mlod
