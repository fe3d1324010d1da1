// exportLodGltf: checks the input, builds the glTF model and writes it (.glb or .gltf + .bin).
#include <cctype>
#include <cstring>
#include <new>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/export/gltf_builder.hpp"
#include "io/export/gltf_keep.hpp"
#include "io/export/gltf_write.hpp"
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

}  // namespace

namespace exporter {

Result modelJson(tinygltf::Model& model, const std::string& bin_uri, bool pretty, nlohmann::json& out) {
    std::vector<unsigned char> data;
    data.swap(model.buffers[0].data);
    std::ostringstream stream;
    tinygltf::TinyGLTF writer;
    const bool written = writer.WriteGltfSceneToStream(&model, stream, pretty, false);
    data.swap(model.buffers[0].data);
    if (!written) return Result::Internal;
    out = nlohmann::json::parse(stream.str(), nullptr, false);
    if (out.is_discarded() || !out.contains("buffers")) return Result::Internal;
    nlohmann::json& buffer = out["buffers"][0];
    buffer.erase("uri");
    if (!bin_uri.empty()) buffer["uri"] = bin_uri;
    buffer["byteLength"] = model.buffers[0].data.size();
    return Result::Ok;
}

Result writeDocument(const nlohmann::json& document, const std::vector<unsigned char>& bin, const std::string& path,
                     bool binary, bool pretty, const Logger& log) {
    const std::string json = document.dump(binary || !pretty ? -1 : 2);
    return binary ? writeGlb(path, json, bin, log) : writeGltfAndBin(path, json, bin, log);
}

}  // namespace exporter

namespace {

Result writeModel(tinygltf::Model& model, const std::string& path, bool binary, const ExportOptions& options,
                  const Logger& log) {
    nlohmann::json json;
    if (!ok(exporter::modelJson(model, binary ? std::string() : exporter::binUriFor(path), options.pretty_json, json)))
        return fail(log, Result::Internal, "%s: tinygltf could not serialize the model", path.c_str());
    return exporter::writeDocument(json, model.buffers[0].data, path, binary, options.pretty_json, log);
}

}  // namespace

Result exportLodGltf(const char* path, const Asset& asset, const LodExportData& lods, const ExportOptions& options,
                     const Logger& log) {
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): an output path is required");
    const std::string out = path;
    const bool binary = endsWithNoCase(out, ".glb") || endsWithNoCase(out, ".vrm");
    if (!binary && !endsWithNoCase(out, ".gltf"))
        return fail(log, Result::InvalidArgument, "%s: unknown output type (expected .glb, .vrm or .gltf)", path);
    if (!ok(validateAsset(asset, path, log)))
        return fail(log, Result::InvalidArgument, "%s: the asset to export is not valid (see above)", path);
    Result r = validateLodExportData(lods, asset.skeleton.jointCount(), path, log);
    if (!ok(r)) return r;
    // tinygltf and nlohmann::json throw on allocation failure (and nlohmann on bad UTF-8, which
    // utf8Sanitized rules out); nothing of ours throws, and nothing may escape to the caller.
    try {
        if (options.keep_source) {
            nlohmann::json document;
            std::vector<unsigned char> bin;
            r = exporter::buildKeptDocument(out, binary, asset, lods, options, log, document, bin);
            if (!ok(r)) return r;
            return exporter::writeDocument(document, bin, out, binary, options.pretty_json, log);
        }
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
