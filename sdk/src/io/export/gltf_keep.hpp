// Private to mlod_export: ExportOptions::keep_source. The output is the source glTF with the
// meshes the asset's mesh stands for replaced by the LoD chain; everything else is kept at
// the JSON level (so unknown extensions and extras survive untouched), with node, material,
// texture, image, sampler and camera indices unchanged (docs/export.md).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include "mlod/io/export.hpp"

namespace mlod::exporter {

// The source file as raw JSON plus every buffer's bytes (GLB BIN chunk, data URIs and
// external files resolved by tinygltf).
struct SourceDocument {
    nlohmann::json json;
    std::vector<std::vector<unsigned char>> buffers;
    std::string path;
    std::string dir;  // for external image URIs
};
Result loadSourceDocument(const char* path, const Logger& log, SourceDocument& out);

// The model's JSON without its buffer data; buffer 0 gets `bin_uri` (none when empty).
Result modelJson(tinygltf::Model& model, const std::string& bin_uri, bool pretty, nlohmann::json& out);

// The whole output document and its one buffer.
Result buildKeptDocument(const std::string& out_path, bool binary, const Asset& asset, const LodExportData& lods,
                         const ExportOptions& options, const Logger& log, nlohmann::json& out,
                         std::vector<unsigned char>& bin);

// Writes a finished document (gltf_export.cpp).
Result writeDocument(const nlohmann::json& document, const std::vector<unsigned char>& bin, const std::string& path,
                     bool binary, bool pretty, const Logger& log);

// VRM 0.x ("VRM") and VRM 1.0 ("VRMC_vrm") root extensions: their mesh references and their
// references to rewritten mesh nodes follow the new meshes; morph-target binds on rewritten
// meshes are dropped (the levels have no morph targets). Node, material, texture and image
// references need nothing: those indices are kept.
struct VrmRemap {
    std::vector<int> mesh;             // per source mesh: the output mesh, or -1 when gone
    std::vector<bool> mesh_rewritten;  // per source mesh: replaced by the LoD chain
    std::vector<bool> node_rewritten;  // per source node: its mesh was replaced
    int lod_mesh = 0;                  // level 0's mesh
    int lod_node = 0;                  // level 0's node
};
void remapVrm(nlohmann::json& root_extensions, const VrmRemap& remap, const char* path, const Logger& log);

}  // namespace mlod::exporter
