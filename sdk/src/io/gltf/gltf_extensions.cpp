// glTF extensions: which required ones we can honour, MSFT_lod level selection, and
// KHR_texture_transform on uv0 (the dequantization of quantized texture coordinates).
#include <cmath>
#include <cstring>

#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

// Extensions that change nothing we read (we never decode images nor use materials),
// or that we implement.
bool isSupportedExtension(const std::string& name) {
    static const char* const kSupported[] = {
        "KHR_mesh_quantization", "KHR_texture_transform", "KHR_texture_basisu", "EXT_texture_webp",
        "EXT_texture_avif",      "MSFT_lod",              "MSFT_texture_dds",
    };
    for (const char* s : kSupported)
        if (name == s) return true;
    return name.compare(0, 14, "KHR_materials_") == 0;
}

const char* unsupportedHint(const std::string& name) {
    if (name == "EXT_meshopt_compression" || name == "KHR_meshopt_compression")
        return " (meshopt-compressed buffers, e.g. gltfpack -c: re-run gltfpack without -c)";
    if (name == "KHR_draco_mesh_compression") return " (Draco-compressed geometry: export it uncompressed)";
    return "";
}

bool readIndex(const tinygltf::Value& v, size_t limit, size_t& out) {
    if (!v.IsNumber()) return false;
    const double d = v.GetNumberAsDouble();
    if (!(d >= 0.0) || d >= static_cast<double>(limit) || d != std::floor(d)) return false;
    out = static_cast<size_t>(d);
    return true;
}

// Reads a number array of `n` entries into `out`, keeping `out` when the key is absent.
bool readNumbers(const tinygltf::Value& object, const char* key, int n, double* out) {
    if (!object.Has(key)) return true;
    const tinygltf::Value& a = object.Get(key);
    if (!a.IsArray() || a.ArrayLen() != static_cast<size_t>(n)) return false;
    for (int k = 0; k < n; ++k) {
        const tinygltf::Value& e = a.Get(k);
        if (!e.IsNumber() || !std::isfinite(e.GetNumberAsDouble())) return false;
        out[k] = e.GetNumberAsDouble();
    }
    return true;
}

}  // namespace

Result checkRequiredExtensions(const char* path, const Logger& log, const std::vector<std::string>& required) {
    for (const std::string& name : required)
        if (!isSupportedExtension(name))
            return fail(log, Result::Unsupported,
                        "%s: the file requires glTF extension %s, which mlod does not support%s", path, name.c_str(),
                        unsupportedHint(name));
    return Result::Ok;
}

Result findCoarserLodNodes(const Context& c, const NodeGraph& g, std::vector<bool>& hidden) {
    const tinygltf::Model& m = c.model;
    hidden.assign(m.nodes.size(), false);
    size_t listed = 0;
    for (size_t n = 0; n < m.nodes.size(); ++n) {
        const auto it = m.nodes[n].extensions.find("MSFT_lod");
        if (it == m.nodes[n].extensions.end()) continue;
        const tinygltf::Value& lod = it->second;
        const tinygltf::Value* ids = lod.IsObject() && lod.Has("ids") ? &lod.Get("ids") : nullptr;
        if (!ids || !ids->IsArray())
            return fail(c.log, Result::InvalidData,
                        "%s: node %zu ('%s') has an MSFT_lod extension without an ids array", c.path, n,
                        m.nodes[n].name.c_str());
        for (size_t k = 0; k < ids->ArrayLen(); ++k) {
            size_t id = 0;
            if (!readIndex(ids->Get(static_cast<int>(k)), m.nodes.size(), id) || id == n)
                return fail(c.log, Result::InvalidData,
                            "%s: node %zu ('%s') MSFT_lod ids entry %zu is not another node of the file", c.path, n,
                            m.nodes[n].name.c_str(), k);
            if (!hidden[id]) ++listed;
            hidden[id] = true;
        }
    }
    if (listed == 0) return Result::Ok;
    // A coarser level is its node's whole subtree (preorder: parents come first).
    for (int n : g.preorder) {
        const int p = g.parent[static_cast<size_t>(n)];
        if (p >= 0 && hidden[static_cast<size_t>(p)]) hidden[static_cast<size_t>(n)] = true;
    }
    if (c.only_mesh < 0)
        logf(c.log, LogLevel::Info,
             "%s: MSFT_lod: loading level 0 only; %zu coarser level nodes are skipped (ImportOptions::only_mesh "
             "picks one level's mesh)",
             c.path, listed);
    return Result::Ok;
}

bool loadsMeshNode(const Context& c, size_t node) {
    const int mesh = c.model.nodes[node].mesh;
    if (mesh < 0) return false;
    if (c.only_mesh >= 0) return mesh == c.only_mesh;
    return c.lod_hidden.empty() || !c.lod_hidden[node];
}

Result uvTransformOf(const Context& c, int material, UvTransform& out) {
    out = UvTransform{};
    if (material < 0 || static_cast<size_t>(material) >= c.model.materials.size()) return Result::Ok;
    const tinygltf::Material& mat = c.model.materials[static_cast<size_t>(material)];
    const tinygltf::TextureInfo& base = mat.pbrMetallicRoughness.baseColorTexture;
    if (base.index < 0) return Result::Ok;
    const auto it = base.extensions.find("KHR_texture_transform");
    if (it == base.extensions.end()) return Result::Ok;
    const tinygltf::Value& t = it->second;
    int tex_coord = base.texCoord;
    if (t.IsObject() && t.Has("texCoord")) {
        const tinygltf::Value& v = t.Get("texCoord");
        tex_coord = v.IsNumber() && v.GetNumberAsDouble() == 0.0 ? 0 : -1;  // only set 0 matters
    }
    if (tex_coord != 0) return Result::Ok;  // it transforms another uv set
    double offset[2] = {0.0, 0.0}, scale[2] = {1.0, 1.0}, rotation = 0.0;
    bool valid = t.IsObject() && readNumbers(t, "offset", 2, offset) && readNumbers(t, "scale", 2, scale);
    if (valid && t.Has("rotation")) {
        const tinygltf::Value& r = t.Get("rotation");
        valid = r.IsNumber() && std::isfinite(r.GetNumberAsDouble());
        if (valid) rotation = r.GetNumberAsDouble();
    }
    if (!valid)
        return fail(c.log, Result::InvalidData,
                    "%s: material %d base color KHR_texture_transform has a malformed offset, rotation or scale",
                    c.path, material);
    // uv' = T(offset) * R(rotation) * S(scale) * uv with the ratified spec's column-major
    // R = mat3(cos, -sin, 0, sin, cos, 0, 0, 0, 1): u' = cos u + sin v, v' = -sin u + cos v.
    const double cr = std::cos(rotation), sr = std::sin(rotation);
    out.u = Vec3(static_cast<float>(cr * scale[0]), static_cast<float>(sr * scale[1]), static_cast<float>(offset[0]));
    out.v = Vec3(static_cast<float>(-sr * scale[0]), static_cast<float>(cr * scale[1]), static_cast<float>(offset[1]));
    out.identity = false;
    return Result::Ok;
}

}  // namespace mlod::gltf
