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
#include "io/export/gltf_keep.hpp"
#include "io/export/gltf_write.hpp"

namespace mlod::exporter {
namespace {

using json = nlohmann::json;

const json& arrayAt(const json& object, const char* key) {
    static const json empty = json::array();
    const auto it = object.find(key);
    return it != object.end() && it->is_array() ? *it : empty;
}

bool indexIn(const json& v, size_t limit, size_t& out) {
    if (!v.is_number_unsigned() && !v.is_number_integer()) return false;
    const int64_t i = v.get<int64_t>();
    if (i < 0 || static_cast<uint64_t>(i) >= limit) return false;
    out = static_cast<size_t>(i);
    return true;
}

bool unsignedAt(const json& object, const char* key, uint64_t fallback, uint64_t& out) {
    const auto it = object.find(key);
    if (it == object.end()) {
        out = fallback;
        return true;
    }
    if (!it->is_number_unsigned() && !(it->is_number_integer() && it->get<int64_t>() >= 0)) return false;
    out = it->get<uint64_t>();
    return true;
}

void eraseExtension(json& object, const char* name) {
    const auto it = object.find("extensions");
    if (it == object.end() || !it->is_object()) return;
    it->erase(name);
    if (it->empty()) object.erase("extensions");
}

struct Keeper {
    const SourceDocument& src;
    const Logger& log;
    json& out;
    std::vector<unsigned char>& bin;
    std::vector<int> view_map, accessor_map, mesh_map;
    std::vector<bool> node_rewritten, mesh_rewritten;
    std::map<std::string, std::string> dropped;  // extension -> why (first reason wins)

    const char* path() const { return src.path.c_str(); }
    void drop(const std::string& name, const std::string& why) { dropped.emplace(name, why); }
};

Result copyView(Keeper& k, const json& ref, const char* what, json& target) {
    const json& views = arrayAt(k.src.json, "bufferViews");
    size_t v = 0;
    if (!indexIn(ref, views.size(), v))
        return fail(k.log, Result::InvalidData, "%s: %s refers to buffer view %s, which does not exist", k.path(), what,
                    ref.dump().c_str());
    if (k.view_map[v] < 0) {
        const json& sv = views[v];
        size_t buffer = 0;
        uint64_t offset = 0, length = 0;
        if (!sv.is_object() || !sv.contains("buffer") || !indexIn(sv["buffer"], k.src.buffers.size(), buffer) ||
            !unsignedAt(sv, "byteOffset", 0, offset) || !unsignedAt(sv, "byteLength", 0, length) ||
            offset > k.src.buffers[buffer].size() || length > k.src.buffers[buffer].size() - offset)
            return fail(k.log, Result::InvalidData, "%s: buffer view %zu lies outside its buffer", k.path(), v);
        // Same offset modulo 4 as in the source, so every accessor inside stays aligned.
        size_t at = (k.bin.size() + 3) & ~size_t(3);
        at += offset % 4;
        k.bin.resize(at, 0);
        const unsigned char* bytes = k.src.buffers[buffer].data() + offset;
        k.bin.insert(k.bin.end(), bytes, bytes + length);
        json nv = sv;
        nv["buffer"] = 0;
        nv["byteOffset"] = at;
        for (const char* meshopt : {"EXT_meshopt_compression", "KHR_meshopt_compression"}) {
            if (nv.contains("extensions") && nv["extensions"].contains(meshopt)) {
                eraseExtension(nv, meshopt);
                k.drop(meshopt, "its compressed views refer to the input's buffers; the uncompressed fallback is kept");
            }
        }
        k.out["bufferViews"].push_back(std::move(nv));
        k.view_map[v] = static_cast<int>(k.out["bufferViews"].size() - 1);
    }
    target = k.view_map[v];
    return Result::Ok;
}

Result copyAccessor(Keeper& k, const json& ref, const char* what, json& target) {
    const json& accessors = arrayAt(k.src.json, "accessors");
    size_t a = 0;
    if (!indexIn(ref, accessors.size(), a))
        return fail(k.log, Result::InvalidData, "%s: %s refers to accessor %s, which does not exist", k.path(), what,
                    ref.dump().c_str());
    if (k.accessor_map[a] < 0) {
        json na = accessors[a];
        if (!na.is_object()) return fail(k.log, Result::InvalidData, "%s: accessor %zu is not an object", k.path(), a);
        Result r = Result::Ok;
        if (na.contains("bufferView")) r = copyView(k, na["bufferView"], "an accessor", na["bufferView"]);
        if (ok(r) && na.contains("sparse") && na["sparse"].is_object()) {
            json& sparse = na["sparse"];
            for (const char* part : {"indices", "values"})
                if (ok(r) && sparse.contains(part) && sparse[part].is_object() && sparse[part].contains("bufferView"))
                    r = copyView(k, sparse[part]["bufferView"], "a sparse accessor", sparse[part]["bufferView"]);
        }
        if (!ok(r)) return r;
        k.out["accessors"].push_back(std::move(na));
        k.accessor_map[a] = static_cast<int>(k.out["accessors"].size() - 1);
    }
    target = k.accessor_map[a];
    return Result::Ok;
}

// A mesh used by a node we keep: copied with its accessors (materials keep their indices).
Result copyMesh(Keeper& k, size_t m, json& target) {
    if (k.mesh_map[m] < 0) {
        json nm = arrayAt(k.src.json, "meshes")[m];
        if (nm.contains("primitives") && nm["primitives"].is_array()) {
            for (json& p : nm["primitives"]) {
                Result r = Result::Ok;
                if (p.contains("attributes") && p["attributes"].is_object())
                    for (auto& attribute : p["attributes"].items())
                        if (ok(r)) r = copyAccessor(k, attribute.value(), "a kept mesh attribute", attribute.value());
                if (ok(r) && p.contains("indices")) r = copyAccessor(k, p["indices"], "kept mesh indices", p["indices"]);
                if (ok(r) && p.contains("targets") && p["targets"].is_array())
                    for (json& t : p["targets"])
                        if (t.is_object())
                            for (auto& attribute : t.items())
                                if (ok(r)) r = copyAccessor(k, attribute.value(), "a morph target", attribute.value());
                if (!ok(r)) return r;
                if (p.contains("extensions") && p["extensions"].contains("KHR_draco_mesh_compression")) {
                    eraseExtension(p, "KHR_draco_mesh_compression");
                    k.drop("KHR_draco_mesh_compression",
                           "its compressed views refer to the input's buffers; the uncompressed attributes are kept");
                }
            }
        }
        k.out["meshes"].push_back(std::move(nm));
        k.mesh_map[m] = static_cast<int>(k.out["meshes"].size() - 1);
    }
    target = k.mesh_map[m];
    return Result::Ok;
}

std::string percentDecoded(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
            out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
            i += 2;
        } else {
            out.push_back(s[i]);
        }
    }
    return out;
}

std::string percentEncoded(const std::string& s) {
    static const char kHex[] = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
            out.push_back(static_cast<char>(c));
        } else {
            out.push_back('%');
            out.push_back(kHex[c >> 4]);
            out.push_back(kHex[c & 15]);
        }
    }
    return out;
}

// RFC 4648 base64 from `at` on (white space skipped, decoding stops at '=' or a foreign byte).
std::string base64Decoded(const std::string& text, size_t at) {
    std::string out;
    uint32_t bits = 0;
    int count = 0;
    for (size_t i = at; i < text.size(); ++i) {
        const char c = text[i];
        int v = -1;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        else if (c >= '0' && c <= '9') v = c - '0' + 52;
        else if (c == '+' || c == '-') v = 62;
        else if (c == '/' || c == '_') v = 63;
        else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        else break;
        bits = (bits << 6) | static_cast<uint32_t>(v);
        if ((count += 6) >= 8) {
            count -= 8;
            out.push_back(static_cast<char>((bits >> count) & 0xFF));
        }
    }
    return out;
}

// An external image stays a reference: its URI made relative to the output's directory.
std::string relativeImageUri(Keeper& k, const std::string& uri, const std::string& out_path, size_t image) {
    namespace fs = std::filesystem;
    if (uri.find(':') != std::string::npos) return uri;  // a URL (or data:) means the same from anywhere
    std::error_code ec;
    const fs::path file = fs::absolute(fs::path(k.src.dir) / percentDecoded(uri), ec);
    if (ec || !fs::exists(file, ec))
        logf(k.log, LogLevel::Warning, "%s: image %zu: external file '%s' is missing; the reference is kept as written",
             k.path(), image, uri.c_str());
    fs::path out_dir = fs::absolute(fs::path(out_path), ec).parent_path();
    const fs::path rel = fs::relative(file, out_dir, ec);
    if (ec || rel.empty()) return uri;
    return percentEncoded(rel.generic_string());
}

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

Result keepAnimations(Keeper& k) {
    json animations = json::array();
    const json& source = arrayAt(k.src.json, "animations");
    for (size_t ai = 0; ai < source.size(); ++ai) {
        const json& a = source[ai];
        if (!a.is_object()) continue;
        const json& samplers = arrayAt(a, "samplers");
        json na = a;
        na["channels"] = json::array();
        na["samplers"] = json::array();
        std::vector<int> sampler_map(samplers.size(), -1);
        size_t morph_channels = 0;
        for (const json& ch : arrayAt(a, "channels")) {
            size_t s = 0, node = 0;
            if (!ch.is_object() || !ch.contains("sampler") || !indexIn(ch["sampler"], samplers.size(), s))
                return fail(k.log, Result::InvalidData, "%s: animation %zu has a channel without a valid sampler",
                            k.path(), ai);
            const json* target = ch.contains("target") && ch["target"].is_object() ? &ch["target"] : nullptr;
            const bool on_node = target && target->contains("node") &&
                                 indexIn((*target)["node"], k.node_rewritten.size(), node);
            if (on_node && k.node_rewritten[node] && target->value("path", std::string()) == "weights") {
                ++morph_channels;  // the levels have no morph targets to weigh
                continue;
            }
            if (sampler_map[s] < 0) {
                json ns = samplers[s];
                Result r = copyAccessor(k, ns.value("input", json()), "an animation sampler input", ns["input"]);
                if (ok(r)) r = copyAccessor(k, ns.value("output", json()), "an animation sampler output", ns["output"]);
                if (!ok(r)) return r;
                na["samplers"].push_back(std::move(ns));
                sampler_map[s] = static_cast<int>(na["samplers"].size() - 1);
            }
            json nc = ch;
            nc["sampler"] = sampler_map[s];
            na["channels"].push_back(std::move(nc));
        }
        const std::string name = a.value("name", std::string());
        if (morph_channels > 0)
            logf(k.log, LogLevel::Warning,
                 "%s: animation %zu ('%s'): %zu morph-weight channels dropped (the LoD meshes have no morph targets)",
                 k.path(), ai, name.c_str(), morph_channels);
        if (na["channels"].empty()) {
            logf(k.log, LogLevel::Warning, "%s: animation %zu ('%s') dropped: it only animated morph weights", k.path(),
                 ai, name.c_str());
            continue;
        }
        animations.push_back(std::move(na));
    }
    if (!animations.empty()) k.out["animations"] = std::move(animations);
    return Result::Ok;
}

// The levels' meshes take the mesh-level extensions and extras of the meshes they replace,
// and each primitive the extras and material-variant mappings of the first replaced primitive
// with its material; other primitive extensions describe the replaced geometry.
void keepMeshProperties(Keeper& k, size_t level_meshes) {
    const json& meshes = arrayAt(k.src.json, "meshes");
    json extensions = json::object(), extras;
    std::map<long, const json*> primitive_of_material;
    for (size_t m = 0; m < meshes.size(); ++m) {
        if (!k.mesh_rewritten[m] || !meshes[m].is_object()) continue;
        if (meshes[m].contains("extensions") && meshes[m]["extensions"].is_object())
            for (auto& e : meshes[m]["extensions"].items())
                if (!extensions.contains(e.key())) extensions[e.key()] = e.value();
        if (meshes[m].contains("extras") && extras.is_null()) {
            extras = meshes[m]["extras"];
            if (extras.is_object()) extras.erase("targetNames");  // names of the dropped morph targets
        }
        for (const json& p : arrayAt(meshes[m], "primitives")) {
            long material = -1;
            if (p.contains("material") && p["material"].is_number_integer()) material = p["material"].get<long>();
            primitive_of_material.emplace(material, &p);
            if (p.contains("extensions") && p["extensions"].is_object())
                for (auto& e : p["extensions"].items())
                    if (e.key() != "KHR_materials_variants")
                        k.drop(e.key(), "it was on a mesh primitive bake rewrites (the geometry is new)");
        }
    }
    for (size_t l = 0; l < level_meshes; ++l) {
        json& mesh = k.out["meshes"][l];
        if (!extensions.empty()) mesh["extensions"] = extensions;
        if (!extras.is_null() && !(extras.is_object() && extras.empty())) mesh["extras"] = extras;
        for (json& p : mesh["primitives"]) {
            const long material = p.contains("material") ? p["material"].get<long>() : -1;
            const auto it = primitive_of_material.find(material);
            if (it == primitive_of_material.end()) continue;
            const json& source = *it->second;
            if (source.contains("extras")) p["extras"] = source["extras"];
            if (source.contains("extensions") && source["extensions"].contains("KHR_materials_variants"))
                p["extensions"]["KHR_materials_variants"] = source["extensions"]["KHR_materials_variants"];
        }
    }
}

// The importer bakes a base color KHR_texture_transform on TEXCOORD_0 into uv0 (gltfpack puts
// uv dequantization there), so the levels' uv0 is already transformed: the same transform is
// removed from every texture of that material sampling TEXCOORD_0.
void undoAppliedTextureTransforms(Keeper& k, const std::set<long>& materials) {
    if (!k.out.contains("materials") || !k.out["materials"].is_array()) return;
    for (long m : materials) {
        if (m < 0 || static_cast<size_t>(m) >= k.out["materials"].size()) continue;
        json& material = k.out["materials"][static_cast<size_t>(m)];
        const json* base = nullptr;
        if (material.contains("pbrMetallicRoughness") && material["pbrMetallicRoughness"].contains("baseColorTexture"))
            base = &material["pbrMetallicRoughness"]["baseColorTexture"];
        auto transformOnUv0 = [](const json& info) -> const json* {
            if (!info.is_object() || !info.contains("extensions") || !info["extensions"].is_object() ||
                !info["extensions"].contains("KHR_texture_transform"))
                return nullptr;
            const json& t = info["extensions"]["KHR_texture_transform"];
            const json uv = t.is_object() && t.contains("texCoord") ? t["texCoord"] : info.value("texCoord", json(0));
            return uv == json(0) ? &t : nullptr;
        };
        const json* applied = base ? transformOnUv0(*base) : nullptr;
        if (!applied) continue;
        const json transform = *applied;
        size_t differing = 0;
        // Every texture info of the material (core and extension ones): objects with an index.
        std::vector<json*> stack{&material};
        while (!stack.empty()) {
            json* v = stack.back();
            stack.pop_back();
            if (v->is_object()) {
                if (v->contains("index") && transformOnUv0(*v)) {
                    if ((*v)["extensions"]["KHR_texture_transform"] == transform)
                        eraseExtension(*v, "KHR_texture_transform");
                    else
                        ++differing;
                }
                for (auto& item : v->items())
                    if (item.key() != "extras") stack.push_back(&item.value());
            } else if (v->is_array()) {
                for (json& item : *v) stack.push_back(&item);
            }
        }
        logf(k.log, LogLevel::Info, "%s: material %ld: its base color KHR_texture_transform is applied to the levels' uv0",
             k.path(), m);
        if (differing > 0)
            logf(k.log, LogLevel::Warning,
                 "%s: material %ld: %zu textures on TEXCOORD_0 have another KHR_texture_transform than the base color "
                 "one (kept: they now sample a transformed uv0)",
                 k.path(), m, differing);
        k.drop("KHR_texture_transform", "it was applied to the levels' TEXCOORD_0 (the importer bakes it into uv0)");
    }
}

void collectExtensions(const json& v, std::set<std::string>& used) {
    if (v.is_object()) {
        for (auto it = v.begin(); it != v.end(); ++it) {
            if (it.key() == "extras") continue;
            if (it.key() == "extensions" && it->is_object())
                for (auto e = it->begin(); e != it->end(); ++e) used.insert(e.key());
            collectExtensions(*it, used);
        }
    } else if (v.is_array()) {
        for (const json& e : v) collectExtensions(e, used);
    }
}

// extensionsUsed: what the output holds (the source's order first); extensionsRequired: the
// source's required ones still used. Every extension that disappeared is named, with why.
void settleExtensions(Keeper& k, bool kept_quantized_data) {
    std::set<std::string> used;
    collectExtensions(k.out, used);
    const json& source_used = arrayAt(k.src.json, "extensionsUsed");
    const json& source_required = arrayAt(k.src.json, "extensionsRequired");
    std::set<std::string> declared;
    for (const json& e : source_used)
        if (e.is_string()) declared.insert(e.get<std::string>());
    // KHR_mesh_quantization has no extension object: it stays while a kept mesh may use it.
    if (declared.count("KHR_mesh_quantization")) {
        if (kept_quantized_data) used.insert("KHR_mesh_quantization");
        else k.drop("KHR_mesh_quantization", "the meshes bake rewrites are written as floats");
    }
    json out_used = json::array(), out_required = json::array();
    std::set<std::string> listed;
    for (const json& e : source_used) {
        if (!e.is_string()) continue;
        const std::string name = e.get<std::string>();
        if (used.count(name) && listed.insert(name).second) out_used.push_back(name);
        if (!used.count(name)) {
            const auto why = k.dropped.find(name);
            logf(k.log, LogLevel::Warning, "%s: extension %s dropped: %s", k.path(), name.c_str(),
                 why != k.dropped.end() ? why->second.c_str() : "it was only on the meshes and skins bake rewrites");
        }
    }
    for (const std::string& name : used)
        if (listed.insert(name).second) out_used.push_back(name);
    for (const json& e : source_required)
        if (e.is_string() && used.count(e.get<std::string>())) out_required.push_back(e);
    k.out.erase("extensionsUsed");
    k.out.erase("extensionsRequired");
    if (!out_used.empty()) k.out["extensionsUsed"] = std::move(out_used);
    if (!out_required.empty()) k.out["extensionsRequired"] = std::move(out_required);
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
