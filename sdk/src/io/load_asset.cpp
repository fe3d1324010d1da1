#include <cctype>
#include <cstring>

#include "core/file_bytes.hpp"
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
    unsigned char head[64];
    size_t size = 0;
    const Result r = readFileHead(path, options.limits.max_file_bytes, log, head, sizeof head, &size);
    if (!ok(r)) return r;
    switch (sniffFileKind(head, size)) {
        case FileKind::Glb:
        case FileKind::GltfJson: return importGltf(path, options, log, out);
        case FileKind::Bvh: return importBvh(path, options, log, out);
        case FileKind::Unknown: break;
    }
    // Unrecognised bytes under a known name: that importer says what is wrong (a bad GLB magic...).
    if (endsWith(path, ".gltf") || endsWith(path, ".glb")) return importGltf(path, options, log, out);
    if (endsWith(path, ".bvh")) return importBvh(path, options, log, out);
    return fail(log, Result::Unsupported,
                "%s: unknown file type: neither binary glTF (magic 'glTF'), glTF JSON ('{') nor BVH ('HIERARCHY')",
                path);
}

}  // namespace mlod
