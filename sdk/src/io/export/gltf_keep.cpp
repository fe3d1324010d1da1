// ExportOptions::keep_source: the source glTF's JSON with the LoD chain in place of the meshes
// the asset's mesh stands for. Indices of nodes, materials, textures, images, samplers and
// cameras are kept, so any extension that refers to them stays right without our knowing it;
// buffer views, accessors, meshes, skins and animations are renumbered (only what is still
// referenced is copied, byte for byte).
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>

#include "io/export/gltf_builder.hpp"
#include "io/export/gltf_keep_parts.hpp"
#include "io/export/gltf_write.hpp"

namespace mlod::exporter {
namespace {

// The nodes at the roots of the trees holding a rewritten node.
std::set<size_t> rootsHoldingRewritten(const json& nodes, const std::vector<bool>& rewritten) {
    std::vector<long> parent(nodes.size(), -1);
    for (size_t n = 0; n < nodes.size(); ++n)
        for (const json& c : arrayAt(nodes[n], "children")) {
            size_t child = 0;
            if (indexIn(c, nodes.size(), child) && parent[child] < 0) parent[child] = static_cast<long>(n);
        }
    std::set<size_t> roots;
    for (size_t n = 0; n < nodes.size(); ++n) {
        if (!rewritten[n]) continue;
        size_t at = n;
        for (size_t steps = 0; parent[at] >= 0 && steps < nodes.size(); ++steps) at = static_cast<size_t>(parent[at]);
        roots.insert(at);
    }
    return roots;
}

// Our skin: the asset's joints are the source's nodes, with the asset's inverse binds (the
// vertices are in the bind space they belong to).
void addKeptSkin(GltfBuilder& b, const Asset& asset) {
    tinygltf::Skin skin;
    skin.name = "skin";
    uint32_t roots = 0, root = 0;
    for (uint32_t j = 0; j < asset.skeleton.jointCount(); ++j) {
        skin.joints.push_back(asset.source_joint_nodes[j]);
        if (asset.skeleton.parents[j] == kNoParent) {
            ++roots;
            root = j;
        }
    }
    if (roots == 1) skin.skeleton = asset.source_joint_nodes[root];
    skin.inverseBindMatrices = addInverseBinds(b, asset.skeleton);
    b.model().skins.push_back(std::move(skin));
}

Result checkAssetMatchesSource(const Asset& asset, const LodExportData& lods, const json& s, const char* path,
                               const Logger& log) {
    const size_t nodes = arrayAt(s, "nodes").size(), materials = arrayAt(s, "materials").size();
    if (asset.source_joint_nodes.size() != asset.skeleton.jointCount() || asset.source_mesh_nodes.empty())
        return fail(log, Result::InvalidArgument,
                    "%s: the asset has no node map of this file (import it with loadAsset to keep the source)", path);
    for (int32_t n : asset.source_joint_nodes)
        if (n < 0 || static_cast<size_t>(n) >= nodes)
            return fail(log, Result::InvalidArgument, "%s: the asset's joint node %d is not a node of this file", path, n);
    for (int32_t n : asset.source_mesh_nodes)
        if (n < 0 || static_cast<size_t>(n) >= nodes || !arrayAt(s, "nodes")[static_cast<size_t>(n)].contains("mesh"))
            return fail(log, Result::InvalidArgument, "%s: the asset's mesh node %d is not a mesh node of this file",
                        path, n);
    for (const LodExportLevel& level : lods.levels)
        for (const MaterialRange& r : level.materials)
            if (r.material >= 0 && static_cast<size_t>(r.material) >= materials)
                return fail(log, Result::InvalidArgument, "%s: material %d is not one of the file's %zu materials", path,
                            r.material, materials);
    return Result::Ok;
}

bool sameFile(const std::string& a, const std::string& b) {
    std::error_code ec;
    const bool same = std::filesystem::equivalent(a, b, ec);
    return !ec && same;
}

// The output (and a .gltf's .bin) must not be the input nor a file it refers to.
Result checkNoClobber(const SourceDocument& src, const std::string& out_path, bool binary, const Logger& log) {
    const std::string bin_path = binary ? std::string() : binPathFor(out_path);
    auto clobbers = [&](const std::string& file) {
        return sameFile(file, out_path) || (!binary && sameFile(file, bin_path));
    };
    if (clobbers(src.path))
        return fail(log, Result::InvalidArgument, "%s: the output %s would overwrite the input: refused",
                    src.path.c_str(), out_path.c_str());
    for (const char* kind : {"buffers", "images"})
        for (const json& e : arrayAt(src.json, kind)) {
            if (!e.is_object() || !e.contains("uri") || !e["uri"].is_string()) continue;
            const std::string uri = e["uri"].get<std::string>();
            if (uri.find(':') != std::string::npos) continue;
            if (clobbers(src.dir + "/" + percentDecoded(uri)))
                return fail(log, Result::InvalidArgument, "%s: the output %s would overwrite the input's file %s: refused",
                            src.path.c_str(), out_path.c_str(), uri.c_str());
        }
    return Result::Ok;
}

}  // namespace

Result buildKeptDocument(const std::string& out_path, bool binary, const Asset& asset, const LodExportData& lods,
                         const ExportOptions& options, const Logger& log, json& out, std::vector<unsigned char>& bin) {
    SourceDocument src;
    Result r = loadSourceDocument(options.keep_source, log, src);
    if (!ok(r)) return r;
    const json& s = src.json;
    r = checkNoClobber(src, out_path, binary, log);
    if (!ok(r)) return r;
    r = checkAssetMatchesSource(asset, lods, s, src.path.c_str(), log);
    if (!ok(r)) return r;
    const json& source_nodes = arrayAt(s, "nodes");
    const size_t node_count = source_nodes.size(), mesh_count = arrayAt(s, "meshes").size();

    // Our part, indexed as in the output: level meshes first, LoD nodes after the source's.
    GltfBuilder b;
    b.model().nodes.resize(node_count);
    addKeptSkin(b, asset);
    const int top = addLodMeshes(b, lods, asset.skeleton.jointCount(), 0, options);
    json ours;
    if (!ok(modelJson(b.model(), std::string(), false, ours)))
        return fail(log, Result::Internal, "%s: tinygltf could not serialize the LoD meshes", out_path.c_str());
    bin.swap(b.model().buffers[0].data);

    out = json::object();
    static const char* const kRebuilt[] = {"buffers", "bufferViews", "accessors", "meshes", "skins", "nodes",
                                           "animations", "scenes", "images", "extensionsUsed", "extensionsRequired"};
    for (auto it = s.begin(); it != s.end(); ++it)
        if (std::none_of(std::begin(kRebuilt), std::end(kRebuilt), [&](const char* key) { return it.key() == key; }))
            out[it.key()] = it.value();
    if (!out.contains("asset") || !out["asset"].is_object()) out["asset"] = json::object();
    out["asset"]["version"] = "2.0";
    out["asset"]["generator"] = "mlod";
    out["bufferViews"] = ours["bufferViews"];
    out["accessors"] = ours["accessors"];
    out["meshes"] = ours["meshes"];
    out["skins"] = ours["skins"];
    const size_t level_meshes = out["meshes"].size();

    Keeper k{src, log, out, bin, {}, {}, {}, {}, {}, {}};
    k.view_map.assign(arrayAt(s, "bufferViews").size(), -1);
    k.accessor_map.assign(arrayAt(s, "accessors").size(), -1);
    k.mesh_map.assign(mesh_count, -1);
    k.node_rewritten.assign(node_count, false);
    k.mesh_rewritten.assign(mesh_count, false);
    std::set<long> rewritten_materials;
    for (const LodExportLevel& level : lods.levels)
        for (const MaterialRange& range : level.materials) rewritten_materials.insert(range.material);
    for (int32_t n : asset.source_mesh_nodes) {
        k.node_rewritten[static_cast<size_t>(n)] = true;
        size_t m = 0;
        if (indexIn(source_nodes[static_cast<size_t>(n)]["mesh"], mesh_count, m)) k.mesh_rewritten[m] = true;
    }

    // Nodes: the source's, in place; rewritten ones lose mesh, skin and morph weights.
    json nodes = json::array();
    for (size_t n = 0; n < node_count; ++n) {
        json node = source_nodes[n];
        if (!node.is_object()) return fail(log, Result::InvalidData, "%s: node %zu is not an object", k.path(), n);
        if (k.node_rewritten[n]) {
            node.erase("mesh");
            node.erase("skin");
            node.erase("weights");
        } else if (node.contains("mesh")) {
            size_t m = 0;
            if (!indexIn(node["mesh"], mesh_count, m))
                return fail(log, Result::InvalidData, "%s: node %zu refers to a mesh that does not exist", k.path(), n);
            r = copyMesh(k, m, node["mesh"]);
            if (!ok(r)) return r;
            if (node.contains("skin")) {
                node.erase("skin");
                logf(log, LogLevel::Warning, "%s: node %zu keeps its mesh without its skin (only the merged mesh is skinned)",
                     k.path(), n);
            }
        }
        if (node.contains("extensions") && node["extensions"].is_object() && node["extensions"].contains("MSFT_lod")) {
            eraseExtension(node, "MSFT_lod");
            if (node.contains("extras") && node["extras"].is_object()) node["extras"].erase("MSFT_screencoverage");
            logf(log, LogLevel::Warning, "%s: node %zu: the input's MSFT_lod chain is replaced by the new levels",
                 k.path(), n);
        }
        nodes.push_back(std::move(node));
    }
    for (size_t n = node_count; n < ours["nodes"].size(); ++n) nodes.push_back(ours["nodes"][n]);
    // Children that name a rewritten coarser MSFT_lod level keep it (as an empty node).
    const std::set<size_t> lod_roots = rootsHoldingRewritten(source_nodes, k.node_rewritten);
    out["nodes"] = std::move(nodes);

    // Images: embedded ones copied byte for byte, data URIs as they are, external files as
    // references relative to the output.
    json images = json::array();
    const json& source_images = arrayAt(s, "images");
    for (size_t i = 0; i < source_images.size(); ++i) {
        json image = source_images[i];
        if (image.contains("bufferView")) {
            r = copyView(k, image["bufferView"], "an image", image["bufferView"]);
            if (!ok(r)) return r;
        } else if (image.contains("uri") && image["uri"].is_string()) {
            const std::string uri = image["uri"].get<std::string>();
            const size_t comma = uri.find(',');
            if (binary && uri.compare(0, 5, "data:") == 0 && comma != std::string::npos &&
                uri.compare(comma - 7, 7, ";base64") == 0) {
                // A GLB keeps its images in its BIN chunk (glTF-Validator warns about data URIs in GLB).
                const std::string bytes = base64Decoded(uri, comma + 1);
                bin.resize((bin.size() + 3) & ~size_t(3), 0);
                json view{{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}};
                bin.insert(bin.end(), bytes.begin(), bytes.end());
                out["bufferViews"].push_back(std::move(view));
                image.erase("uri");
                image["bufferView"] = out["bufferViews"].size() - 1;
                image["mimeType"] = uri.substr(5, comma - 7 - 5);
            } else {
                image["uri"] = relativeImageUri(k, uri, out_path, i);
            }
        }
        images.push_back(std::move(image));
    }
    if (!images.empty()) out["images"] = std::move(images);

    r = keepAnimations(k);
    if (!ok(r)) return r;

    // Scenes: the source's, with level 0's node beside every tree that held a rewritten node.
    json scenes = arrayAt(s, "scenes");
    bool placed = false;
    for (json& scene : scenes) {
        bool holds = false;
        for (const json& root : arrayAt(scene, "nodes")) {
            size_t n = 0;
            holds |= indexIn(root, node_count, n) && lod_roots.count(n) > 0;
        }
        if (holds) {
            scene["nodes"].push_back(top);
            placed = true;
        }
    }
    if (scenes.empty()) {
        json roots = json::array();
        std::vector<bool> child(node_count, false);
        for (const json& node : source_nodes)
            for (const json& c : arrayAt(node, "children")) {
                size_t n = 0;
                if (indexIn(c, node_count, n)) child[n] = true;
            }
        for (size_t n = 0; n < node_count; ++n)
            if (!child[n]) roots.push_back(n);
        roots.push_back(top);
        scenes.push_back(json{{"nodes", roots}});
        out["scene"] = 0;
        placed = true;
    }
    if (!placed) {
        size_t scene = 0;
        if (!out.contains("scene") || !indexIn(out["scene"], scenes.size(), scene)) scene = 0;
        scenes[scene]["nodes"].push_back(top);
    }
    out["scenes"] = std::move(scenes);

    keepMeshProperties(k, level_meshes);
    undoAppliedTextureTransforms(k, rewritten_materials);

    if (out.contains("extensions") && out["extensions"].is_object()) {
        VrmRemap remap;
        remap.mesh = k.mesh_map;
        remap.mesh_rewritten = k.mesh_rewritten;
        remap.node_rewritten = k.node_rewritten;
        remap.lod_mesh = 0;
        remap.lod_node = top;
        remapVrm(out["extensions"], remap, k.path(), log);
    }
    const bool kept_meshes = std::any_of(k.mesh_map.begin(), k.mesh_map.end(), [](int m) { return m >= 0; });
    settleExtensions(k, kept_meshes);

    if (bin.empty()) bin.resize(4, 0);
    bin.resize((bin.size() + 3) & ~size_t(3), 0);
    json buffer = json::object();
    buffer["byteLength"] = bin.size();
    if (!binary) buffer["uri"] = binUriFor(out_path);  // writeDocument puts the .bin there
    out["buffers"] = json::array({buffer});
    return Result::Ok;
}

}  // namespace mlod::exporter
