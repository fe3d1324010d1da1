// Private to mlod_export: the parts of ExportOptions::keep_source (gltf_keep.cpp puts them
// together). Keeper holds one composition: the source, the output JSON and buffer, and which
// source objects were copied where.
#pragma once
#include <map>
#include <set>
#include <string>
#include <vector>

#include "io/export/gltf_keep.hpp"

namespace mlod::exporter {

using json = nlohmann::json;

// --- gltf_keep_copy.cpp: JSON access and byte-for-byte copies --------------------------
// The array under `key`, or an empty one.
const json& arrayAt(const json& object, const char* key);
// A JSON integer in [0, limit).
bool indexIn(const json& v, size_t limit, size_t& out);
// A non-negative integer under `key` (`fallback` when absent); false when it is something else.
bool unsignedAt(const json& object, const char* key, uint64_t fallback, uint64_t& out);
// Removes extensions[name] (and `extensions` when it is then empty).
void eraseExtension(json& object, const char* name);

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

// The source's buffer view / accessor (with its views) / mesh (with its accessors) copied
// into the output once; `target` gets the output index. InvalidData on dangling references.
Result copyView(Keeper& k, const json& ref, const char* what, json& target);
Result copyAccessor(Keeper& k, const json& ref, const char* what, json& target);
Result copyMesh(Keeper& k, size_t mesh, json& target);
std::string percentDecoded(const std::string& s);
// RFC 4648 base64 from `at` on (white space skipped, decoding stops at '=' or a foreign byte).
std::string base64Decoded(const std::string& text, size_t at);
// An external image's URI relative to the output's directory (a URL stays as it is).
std::string relativeImageUri(Keeper& k, const std::string& uri, const std::string& out_path, size_t image);

// --- gltf_keep_animations.cpp --------------------------------------------------------
// Every animation with its accessors; morph-weight channels on rewritten nodes dropped.
Result keepAnimations(Keeper& k);

// --- gltf_keep_extensions.cpp --------------------------------------------------------
// Mesh-level extensions/extras and primitive extras/variant mappings onto the level meshes.
void keepMeshProperties(Keeper& k, size_t level_meshes);
// Removes the base color KHR_texture_transform the importer baked into uv0.
void undoAppliedTextureTransforms(Keeper& k, const std::set<long>& materials);
// extensionsUsed / extensionsRequired from what the output holds; logs every dropped one.
void settleExtensions(Keeper& k, bool kept_quantized_data);

}  // namespace mlod::exporter
