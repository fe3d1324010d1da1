// The source document for ExportOptions::keep_source: its JSON as written (nlohmann keeps
// every extension and extra) and its buffers' bytes (tinygltf resolves GLB, data URIs and
// external files; images are not decoded).
#include <cstring>
#include <new>

#include "core/file_bytes.hpp"
#include "io/export/gltf_keep.hpp"

namespace mlod::exporter {
namespace {

uint32_t readU32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

}  // namespace

Result loadSourceDocument(const char* path, const Logger& log, SourceDocument& out) {
    std::vector<unsigned char> bytes;
    Result r = readFileBytes(path, 0xFFFFFFFFull, log, bytes);
    if (!ok(r)) return r;
    out.path = path;
    const char* slash = std::strrchr(path, '/');
    out.dir = slash ? std::string(path, static_cast<size_t>(slash - path)) : std::string(".");
    const bool binary = sniffFileKind(bytes.data(), bytes.size()) == FileKind::Glb;
    const char* text = reinterpret_cast<const char*>(bytes.data());
    size_t text_size = bytes.size();
    uint32_t glb_length = 0;
    if (binary) {
        // The importer checked the container already; these bounds keep this read safe on its own.
        glb_length = bytes.size() >= 20 ? readU32(&bytes[8]) : 0;
        text_size = bytes.size() >= 20 ? readU32(&bytes[12]) : 0;
        if (bytes.size() < 20 || glb_length > bytes.size() || text_size > glb_length - 20)
            return fail(log, Result::InvalidFormat, "%s: corrupt GLB container", path);
        text += 20;
    }
    out.json = nlohmann::json::parse(text, text + text_size, nullptr, false);
    if (out.json.is_discarded() || !out.json.is_object())
        return fail(log, Result::InvalidFormat, "%s: the glTF JSON does not parse as an object", path);

    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    std::string err, warn;
    const bool loaded = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), glb_length, out.dir)
                               : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                            static_cast<unsigned int>(bytes.size()), out.dir);
    if (!loaded)
        return fail(log, Result::InvalidFormat, "%s: cannot read the file's buffers: %s", path,
                    err.substr(0, err.find('\n')).c_str());
    out.buffers.clear();
    for (tinygltf::Buffer& b : model.buffers) out.buffers.push_back(std::move(b.data));
    return Result::Ok;
}

}  // namespace mlod::exporter
