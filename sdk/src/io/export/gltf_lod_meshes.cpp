// One glTF mesh per LoD level over shared vertex accessors, chained with MSFT_lod: the
// full-detail node carries extensions.MSFT_lod.ids (the coarser nodes, finest first) and
// extras.MSFT_screencoverage (one switch threshold per level), as the extension's spec says.
#include <map>
#include <string>
#include <vector>

#include "io/export/gltf_builder.hpp"

namespace mlod::exporter {
namespace {

struct SharedAttributes {
    std::map<std::string, int> accessors;
};

SharedAttributes addVertexAttributes(GltfBuilder& b, const LodExportData& lods, uint32_t joint_count,
                                     const ExportOptions& options) {
    SharedAttributes s;
    const size_t n = lods.vertexCount();
    s.accessors["POSITION"] = b.addVec3(lods.positions.data(), n, TINYGLTF_TARGET_ARRAY_BUFFER, true);
    if (options.write_normals && !lods.normals.empty()) {
        // glTF-Validator wants unit normals to the float ulp; the input is unit within 1e-3.
        std::vector<Vec3> normals(lods.normals.begin(), lods.normals.end());
        for (Vec3& nrm : normals) nrm = glm::normalize(nrm);
        s.accessors["NORMAL"] = b.addVec3(normals.data(), n, TINYGLTF_TARGET_ARRAY_BUFFER, false);
    }
    if (options.write_uv0 && !lods.uv0.empty())
        s.accessors["TEXCOORD_0"] = b.addVec2(lods.uv0.data(), n, TINYGLTF_TARGET_ARRAY_BUFFER);
    s.accessors["JOINTS_0"] = b.addJoints(lods.joints.data(), n, joint_count <= 256);
    std::vector<float> weights(lods.weights.begin(), lods.weights.end());
    for (size_t v = 0; v < n; ++v) normalizeExportWeights(&weights[v * kExportInfluences]);
    s.accessors["WEIGHTS_0"] = b.addVec4(weights.data(), n, TINYGLTF_TARGET_ARRAY_BUFFER);
    return s;
}

// Source material indices are kept: glTF materials 0..max are made (empty, named
// "material_<i>"), since the writer has no material data of its own; -1 stays none.
int materialFor(tinygltf::Model& m, int32_t source) {
    if (source < 0) return -1;
    while (m.materials.size() <= static_cast<size_t>(source)) {
        tinygltf::Material mat;
        mat.name = "material_" + std::to_string(m.materials.size());
        m.materials.push_back(std::move(mat));
    }
    return source;
}

int addLevelMesh(GltfBuilder& b, const LodExportLevel& level, size_t level_index, const SharedAttributes& shared) {
    tinygltf::Mesh mesh;
    mesh.name = "lod" + std::to_string(level_index);
    const uint32_t triangles = static_cast<uint32_t>(level.indices.size() / 3);
    std::vector<MaterialRange> ranges(level.materials.begin(), level.materials.end());
    if (ranges.empty()) ranges.push_back(MaterialRange{0, triangles, -1});
    for (const MaterialRange& r : ranges) {
        if (r.triangle_count == 0) continue;  // glTF accessors hold at least one element
        tinygltf::Primitive p;
        p.mode = TINYGLTF_MODE_TRIANGLES;
        p.attributes = shared.accessors;
        p.indices = b.addIndices(level.indices.data() + static_cast<size_t>(r.first_triangle) * 3,
                                 static_cast<size_t>(r.triangle_count) * 3);
        p.material = materialFor(b.model(), r.material);
        mesh.primitives.push_back(std::move(p));
    }
    b.model().meshes.push_back(std::move(mesh));
    return static_cast<int>(b.model().meshes.size() - 1);
}

}  // namespace

int addLodMeshes(GltfBuilder& b, const LodExportData& lods, uint32_t joint_count, int skin,
                 const ExportOptions& options) {
    tinygltf::Model& m = b.model();
    const SharedAttributes shared = addVertexAttributes(b, lods, joint_count, options);
    std::vector<int> level_nodes;
    for (size_t i = 0; i < lods.levels.size(); ++i) {
        tinygltf::Node node;
        node.name = "lod" + std::to_string(i);
        node.mesh = addLevelMesh(b, lods.levels[i], i, shared);
        node.skin = skin;
        tinygltf::Value::Object extras;
        extras["mlod_ratio"] = tinygltf::Value(static_cast<double>(lods.levels[i].ratio));
        if (lods.levels[i].max_error_m >= 0.0f)
            extras["mlod_max_error_m"] = tinygltf::Value(static_cast<double>(lods.levels[i].max_error_m));
        node.extras = tinygltf::Value(std::move(extras));
        m.nodes.push_back(std::move(node));
        level_nodes.push_back(static_cast<int>(m.nodes.size() - 1));
    }
    tinygltf::Node& top = m.nodes[level_nodes[0]];
    if (level_nodes.size() > 1) {
        tinygltf::Value::Array ids, coverage;
        for (size_t i = 1; i < level_nodes.size(); ++i) ids.emplace_back(level_nodes[i]);
        for (const LodExportLevel& level : lods.levels)
            coverage.emplace_back(static_cast<double>(level.screen_coverage));
        tinygltf::Value::Object lod;
        lod["ids"] = tinygltf::Value(std::move(ids));
        top.extensions["MSFT_lod"] = tinygltf::Value(std::move(lod));
        tinygltf::Value::Object extras = top.extras.Get<tinygltf::Value::Object>();
        extras["MSFT_screencoverage"] = tinygltf::Value(std::move(coverage));
        top.extras = tinygltf::Value(std::move(extras));
        m.extensionsUsed.push_back("MSFT_lod");
    }
    return level_nodes[0];
}

}  // namespace mlod::exporter
