// exportLodGltf: checks the input, builds the glTF model and writes it (.glb or .gltf + .bin).
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/export/gltf_builder.hpp"
#include "mlod/io/export.hpp"

namespace mlod {
namespace {

bool endsWithNoCase(const std::string& s, const char* suffix) {
    const size_t m = std::strlen(suffix);
    if (s.size() < m) return false;
    for (size_t i = 0; i < m; ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - m + i])) != suffix[i]) return false;
    return true;
}

// Writes `bytes` to `path` whole, or removes what it began and says why.
Result writeFile(const std::string& path, const void* bytes, size_t size, const Logger& log) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return fail(log, Result::IoError, "%s: cannot write: %s", path.c_str(), std::strerror(errno));
    const bool written = std::fwrite(bytes, 1, size, f) == size;
    const int write_errno = errno;
    const bool closed = std::fclose(f) == 0;
    if (written && closed) return Result::Ok;
    std::remove(path.c_str());
    return fail(log, Result::IoError, "%s: writing failed: %s", path.c_str(),
                std::strerror(written ? errno : write_errno));
}

// The .gltf's JSON with its buffer in the file `bin_uri` (tinygltf's stream writer would inline
// it as a data URI, and its file writer cannot report why a write failed).
Result gltfJson(tinygltf::Model& model, const std::string& bin_uri, bool pretty, std::string& out) {
    std::vector<unsigned char> data;
    data.swap(model.buffers[0].data);
    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    const bool written = writer.WriteGltfSceneToStream(&model, stream, false, false);
    data.swap(model.buffers[0].data);
    if (!written) return Result::Internal;
    nlohmann::json json = nlohmann::json::parse(stream.str(), nullptr, false);
    if (json.is_discarded() || !json.contains("buffers")) return Result::Internal;
    json["buffers"][0]["uri"] = bin_uri;
    json["buffers"][0]["byteLength"] = model.buffers[0].data.size();
    out = json.dump(pretty ? 2 : -1);
    return Result::Ok;
}

Result writeModel(tinygltf::Model& model, const std::string& path, bool binary, const ExportOptions& options,
                  const Logger& log) {
    if (binary) {
        std::ostringstream glb;
        tinygltf::TinyGLTF writer;
        if (!writer.WriteGltfSceneToStream(&model, glb, false, true))
            return fail(log, Result::Internal, "%s: tinygltf could not serialize the model", path.c_str());
        const std::string bytes = glb.str();
        return writeFile(path, bytes.data(), bytes.size(), log);
    }
    const size_t slash = path.find_last_of('/');
    const size_t name_at = slash == std::string::npos ? 0 : slash + 1;
    // The .bin's URI must need no percent-encoding (tinygltf 2.7 does not decode URIs), so
    // characters outside [A-Za-z0-9._-] in the base name become '_'.
    std::string bin_uri = path.substr(name_at, path.size() - 5 - name_at);
    for (char& ch : bin_uri)
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '_' && ch != '-') ch = '_';
    bin_uri += ".bin";
    const std::string bin_path = path.substr(0, name_at) + bin_uri;
    std::string json;
    if (!ok(gltfJson(model, bin_uri, options.pretty_json, json)))
        return fail(log, Result::Internal, "%s: tinygltf could not serialize the model", path.c_str());
    const std::vector<unsigned char>& data = model.buffers[0].data;
    Result r = writeFile(bin_path, data.data(), data.size(), log);
    if (!ok(r)) return r;
    r = writeFile(path, json.data(), json.size(), log);
    if (!ok(r)) std::remove(bin_path.c_str());
    return r;
}

}  // namespace

Result exportLodGltf(const char* path, const Asset& asset, const LodExportData& lods, const ExportOptions& options,
                     const Logger& log) {
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): an output path is required");
    const std::string out = path;
    const bool binary = endsWithNoCase(out, ".glb");
    if (!binary && !endsWithNoCase(out, ".gltf"))
        return fail(log, Result::InvalidArgument, "%s: unknown output type (expected .glb or .gltf)", path);
    if (!ok(validateAsset(asset, path, log)))
        return fail(log, Result::InvalidArgument, "%s: the asset to export is not valid (see above)", path);
    Result r = validateLodExportData(lods, asset.skeleton.jointCount(), path, log);
    if (!ok(r)) return r;
    // tinygltf and nlohmann::json throw on allocation failure (and nlohmann on bad UTF-8, which
    // utf8Sanitized rules out); nothing of ours throws, and nothing may escape to the caller.
    try {
        exporter::GltfBuilder builder;
        std::vector<int> scene_roots;
        const int skin = exporter::addSkin(builder, asset.skeleton, scene_roots);
        const int top = exporter::addLodMeshes(builder, lods, asset.skeleton.jointCount(), skin, options);
        // Skinned mesh nodes are scene roots: parent transforms do not move a skinned mesh.
        scene_roots.push_back(top);
        if (options.write_clips) exporter::addAnimations(builder, asset, options);
        tinygltf::Model& model = builder.model();
        tinygltf::Scene scene;
        scene.name = "mlod";
        scene.nodes = scene_roots;
        model.scenes.push_back(std::move(scene));
        model.defaultScene = 0;
        return writeModel(model, out, binary, options, log);
    } catch (const std::bad_alloc&) {
        return fail(log, Result::OutOfMemory, "%s: out of memory while building the glTF", path);
    } catch (...) {
        return fail(log, Result::Internal, "%s: the glTF serializer failed", path);
    }
}

}  // namespace mlod
