// importGltf: file -> required extensions -> node hierarchy (+ MSFT_lod levels) ->
// skeleton -> mesh -> clips -> validation. Any failure leaves the asset empty.
#include <new>

#include "io/gltf/gltf_internal.hpp"

namespace mlod {
namespace {

Result importInto(const char* path, const ImportOptions& options, const Logger& log, Asset& out) {
    tinygltf::Model model;
    Result r = gltf::loadModel(path, log, model);
    if (!ok(r)) return r;
    gltf::Context c{path, log, model, options.only_mesh, {}};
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
    r = gltf::buildMesh(c, graph, skins, out.skeleton, out.mesh, out.source);
    if (!ok(r)) return r;
    r = gltf::buildClips(c, graph, out.skeleton, options, out);
    if (!ok(r)) return r;
    out.source_path = path;
    return validateAsset(out, path, log);
}

}  // namespace

Result importGltf(const char* path, const ImportOptions& options, const Logger& log, Asset& out) {
    clearAsset(out);
    if (!path || !*path) return fail(log, Result::InvalidArgument, "(no path): a file path is required");
    Result r;
    try {
        r = importInto(path, options, log, out);
    } catch (const std::bad_alloc&) {
        r = fail(log, Result::OutOfMemory, "%s: out of memory while importing", path);
    } catch (...) {
        r = fail(log, Result::Internal, "%s: unexpected failure while importing", path);
    }
    if (!ok(r)) clearAsset(out);
    return r;
}

}  // namespace mlod
