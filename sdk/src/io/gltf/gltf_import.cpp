// importGltf: file -> required extensions -> node hierarchy (+ MSFT_lod levels) ->
// skeleton -> mesh -> clips -> validation. Any failure leaves the asset empty.
#include <new>

#include "io/gltf/gltf_internal.hpp"

namespace mlod {
namespace {

// What a writer needs to keep the rest of the file (Asset::material_names and the source maps).
void recordSource(const tinygltf::Model& model, const gltf::NodeGraph& graph, const std::vector<bool>& lod_hidden,
                  const std::vector<int>& merged_nodes, Asset& out) {
    out.source.materials = static_cast<uint32_t>(model.materials.size());
    out.source.textures = static_cast<uint32_t>(model.textures.size());
    out.source.images = static_cast<uint32_t>(model.images.size());
    out.source.samplers = static_cast<uint32_t>(model.samplers.size());
    for (const tinygltf::Material& m : model.materials) out.material_names.emplace_back(m.name.c_str());
    for (int node : graph.node_of_joint) {
        out.source_joint_nodes.push_back(node);
        out.source_joint_named.push_back(!model.nodes[static_cast<size_t>(node)].name.empty());
    }
    // The mesh stands for the merged nodes and for every coarser MSFT_lod level of them.
    size_t next = 0;
    for (size_t n = 0; n < model.nodes.size(); ++n) {
        const bool merged = next < merged_nodes.size() && merged_nodes[next] == static_cast<int>(n);
        if (merged) ++next;
        const bool coarser = n < lod_hidden.size() && lod_hidden[n] && model.nodes[n].mesh >= 0;
        if (merged || coarser) out.source_mesh_nodes.push_back(static_cast<int32_t>(n));
    }
}

Result importModel(const tinygltf::Model& model, const char* path, const ImportOptions& options, const Logger& log,
                   Asset& out) {
    Result r;
    gltf::Context c{path, log, model, options.only_mesh, {}, options.limits};
    r = gltf::checkRequiredExtensions(path, log, model.extensionsRequired);
    if (!ok(r)) return r;
    gltf::NodeGraph graph;
    r = gltf::buildNodeGraph(c, graph);
    if (!ok(r)) return r;
    r = gltf::findCoarserLodNodes(c, graph, c.lod_hidden);
    if (!ok(r)) return r;
    std::vector<gltf::SkinBinding> skins;
    r = gltf::buildSkeleton(c, graph, out.skeleton, skins);
    if (!ok(r)) return r;
    std::vector<int> merged_nodes;
    r = gltf::buildMesh(c, graph, skins, out.skeleton, out.mesh, out.source, merged_nodes);
    if (!ok(r)) return r;
    recordSource(model, graph, c.lod_hidden, merged_nodes, out);
    r = gltf::buildClips(c, graph, out.skeleton, options, out);
    if (!ok(r)) return r;
    out.source_path = path;
    out.unit_metres = 1.0f;  // glTF 2.0 3.5.1: metres
    return validateAsset(out, path, log, options.limits);
}

// Options, then the model from `load`, then the asset; any failure leaves the asset empty,
// also when an allocation throws (the exception goes on to the caller: the C boundary and the
// CLI catch, nothing in the SDK does; the tinygltf parse itself is caught in gltf_file.cpp).
template <typename LoadModel>
Result importWith(const char* path, const ImportOptions& options, const Logger& log, Asset& out, LoadModel load) {
    clearAsset(out);
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): a file path is required");
    Result r = checkImportOptions(options, path, log);
    if (!ok(r)) return r;
    struct ClearUnlessOk {
        Asset& asset;
        const Result& result;
        ~ClearUnlessOk() {
            if (!ok(result)) clearAsset(asset);
        }
    } clear_unless_ok{out, r};
    r = Result::Internal;  // until the import below returns
    tinygltf::Model model;
    r = load(model);
    if (ok(r)) r = importModel(model, path, options, log, out);
    return r;
}

}  // namespace

Result importGltf(const char* path, const ImportOptions& options, const Logger& log, Asset& out) {
    return importWith(path, options, log, out,
                      [&](tinygltf::Model& model) { return gltf::loadModel(path, options.limits, log, model); });
}

namespace gltf {

Result importBytes(const unsigned char* data, size_t size, const char* path, const ImportOptions& options,
                   const Logger& log, Asset& out) {
    return importWith(path, options, log, out, [&](tinygltf::Model& model) {
        const Result r = checkLimit(log, path, "bytes", static_cast<double>(size),
                                    static_cast<double>(options.limits.max_file_bytes), "max_file_bytes");
        if (!ok(r)) return r;
        if (size == 0) return fail(log, Result::InvalidFormat, "%s: the file is empty", path);
        const std::vector<unsigned char> bytes(data, data + size);
        return parseModel(bytes, path, "/nonexistent", log, model);
    });
}

}  // namespace gltf

}  // namespace mlod
