// File stage: read the bytes, check a GLB container ourselves (tinygltf trusts its
// header more than it should), then let tinygltf parse JSON and resolve buffers.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/file_bytes.hpp"
#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kChunkJson = 0x4E4F534A;     // "JSON"
constexpr uint32_t kChunkBin = 0x004E4942;      // "BIN\0"
constexpr uint64_t kMaxFileBytes = 0xFFFFFFFFull;  // tinygltf takes 32-bit lengths, whatever the limits say

uint32_t readU32(const unsigned char* p) {
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

bool endsWithGlb(const char* path) {
    const size_t n = std::strlen(path);
    if (n < 4) return false;
    const char* e = path + n - 4;
    return e[0] == '.' && (e[1] | 0x20) == 'g' && (e[2] | 0x20) == 'l' && (e[3] | 0x20) == 'b';
}

std::string directoryOf(const char* path) {
    const char* slash = std::strrchr(path, '/');
    return slash ? std::string(path, static_cast<size_t>(slash - path)) : std::string(".");
}

// GLB layout: 12-byte header, a JSON chunk, then an optional BIN chunk (glTF 2.0 section 4.4).
Result checkGlbContainer(const char* path, const Logger& log, const std::vector<unsigned char>& bytes,
                         uint32_t& glb_length) {
    const uint64_t size = bytes.size();
    if (size < 12) return fail(log, Result::InvalidFormat, "%s: %llu bytes, too short for a GLB header", path,
                               static_cast<unsigned long long>(size));
    const uint32_t magic = readU32(&bytes[0]), version = readU32(&bytes[4]), length = readU32(&bytes[8]);
    if (magic != kGlbMagic) return fail(log, Result::InvalidFormat, "%s: bad GLB magic (expected 'glTF')", path);
    if (version != 2)
        return fail(log, Result::Unsupported, "%s: GLB version %u (only glTF 2 is supported)", path, version);
    if (length > size)
        return fail(log, Result::InvalidFormat, "%s: truncated GLB: header says %u bytes, the file has %llu", path,
                    length, static_cast<unsigned long long>(size));
    if (length < size)
        logf(log, LogLevel::Warning, "%s: %llu bytes after the GLB's declared length %u are ignored", path,
             static_cast<unsigned long long>(size - length), length);
    uint64_t at = 12;
    for (uint32_t chunk = 0; at < length; ++chunk) {
        if (length - at < 8)
            return fail(log, Result::InvalidFormat, "%s: corrupt GLB: chunk %u header runs past the end", path, chunk);
        const uint32_t chunk_length = readU32(&bytes[at]), type = readU32(&bytes[at + 4]);
        if (chunk_length > length - at - 8)
            return fail(log, Result::InvalidFormat,
                        "%s: corrupt GLB: chunk %u length %u runs past the end of the file", path, chunk, chunk_length);
        if (chunk_length % 4 != 0)
            return fail(log, Result::InvalidFormat, "%s: corrupt GLB: chunk %u length %u is not a multiple of 4",
                        path, chunk, chunk_length);
        if (chunk == 0 && (type != kChunkJson || chunk_length == 0))
            return fail(log, Result::InvalidFormat, "%s: corrupt GLB: the first chunk is not a JSON chunk", path);
        if (chunk == 1 && type != kChunkBin)
            return fail(log, Result::InvalidFormat, "%s: corrupt GLB: the second chunk is not a BIN chunk", path);
        at += 8ull + chunk_length;
    }
    if (at == 12) return fail(log, Result::InvalidFormat, "%s: corrupt GLB: no JSON chunk", path);
    glb_length = length;
    return Result::Ok;
}

// We never need pixels: keep the image record, skip decoding, never fail.
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

// The string entries of the first "extensionsRequired" array in raw JSON text. Only used
// once tinygltf has refused a file: an extension we lack (meshopt's compressed buffers
// break tinygltf's buffer checks) is then the better explanation.
std::vector<std::string> scanRequiredExtensions(const char* text, size_t size) {
    std::vector<std::string> names;
    static const char kKey[] = "\"extensionsRequired\"";
    const std::string json(text, size);
    size_t at = json.find(kKey);
    if (at == std::string::npos) return names;
    at += sizeof kKey - 1;
    while (at < json.size() && (json[at] == ' ' || json[at] == '\t' || json[at] == '\r' || json[at] == '\n' ||
                                json[at] == ':'))
        ++at;
    if (at >= json.size() || json[at] != '[') return names;
    const size_t end = json.find(']', at);
    if (end == std::string::npos) return names;
    for (size_t q = json.find('"', at); q != std::string::npos && q < end; q = json.find('"', q + 1)) {
        const size_t close = json.find('"', q + 1);
        if (close == std::string::npos || close > end) break;
        names.push_back(json.substr(q + 1, close - q - 1));
        q = close;
    }
    return names;
}

std::string firstLine(const std::string& s) {
    std::string line = s.substr(0, s.find('\n'));
    if (line.size() > 300) line.resize(300);
    return line;
}

}  // namespace

Result loadModel(const char* path, const InputLimits& limits, const Logger& log, tinygltf::Model& model) {
    std::vector<unsigned char> bytes;
    const Result r = readFileBytes(path, std::min(limits.max_file_bytes, kMaxFileBytes), log, bytes);
    if (!ok(r)) return r;
    return parseModel(bytes, path, directoryOf(path), log, model);
}

Result parseModel(const std::vector<unsigned char>& bytes, const char* path, const std::string& base_dir,
                  const Logger& log, tinygltf::Model& model) {
    // By content, not by name (.vrm avatars are GLB files); a .glb that is not JSON either is
    // read as a GLB, so its header is what the message is about.
    const FileKind kind = sniffFileKind(bytes.data(), bytes.size());
    const bool binary = kind == FileKind::Glb || (kind != FileKind::GltfJson && endsWithGlb(path));
    uint32_t glb_length = 0;
    if (binary) {
        const Result r = checkGlbContainer(path, log, bytes, glb_length);
        if (!ok(r)) return r;
    }

    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skipImage, nullptr);
    std::string err, warn;
    bool loaded = false;
    try {
        loaded = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), glb_length, base_dir)
                        : loader.LoadASCIIFromString(&model, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                     static_cast<unsigned int>(bytes.size()), base_dir);
    } catch (const std::bad_alloc&) {
        return fail(log, Result::OutOfMemory, "%s: out of memory while parsing", path);
    } catch (...) {
        return fail(log, Result::InvalidFormat, "%s: the glTF parser rejected the file", path);
    }
    if (!warn.empty()) logf(log, LogLevel::Warning, "%s: tinygltf: %s", path, firstLine(warn).c_str());
    if (!loaded) {
        if (!bytes.empty()) {
            const size_t json_offset = binary ? 20 : 0;
            const size_t json_size = binary ? readU32(&bytes[12]) : bytes.size();
            const Result unsupported = checkRequiredExtensions(
                path, log, scanRequiredExtensions(reinterpret_cast<const char*>(bytes.data()) + json_offset, json_size));
            if (!ok(unsupported)) return unsupported;
        }
        // tinygltf reports a missing external buffer as "File not found : <uri>".
        const size_t missing = err.find("File not found : ");
        if (missing != std::string::npos)
            return fail(log, Result::FileNotFound, "%s: external buffer file '%s' is missing", path,
                        firstLine(err.substr(missing + 17)).c_str());
        return fail(log, Result::InvalidFormat, "%s: not a valid glTF file: %s", path,
                    err.empty() ? "parse error" : firstLine(err).c_str());
    }
    return Result::Ok;
}

}  // namespace mlod::gltf
