// keep_source's extensions: what the level meshes take over from the meshes they replace, the
// texture transform the importer applied, and extensionsUsed / extensionsRequired.
#include "io/export/gltf_keep_parts.hpp"

namespace mlod::exporter {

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

namespace {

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

}  // namespace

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

}  // namespace mlod::exporter
