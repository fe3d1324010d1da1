// VRM avatars (a VRM is a GLB): the references of the VRM 0.x "VRM" and VRM 1.0 "VRMC_vrm"
// root extensions that point at meshes or at mesh nodes follow the LoD chain. Everything
// else they (and VRMC_springBone, VRMC_node_constraint, VRMC_materials_mtoon) refer to is a
// node, material, texture or image, whose indices bake keeps.
#include <set>

#include "io/export/gltf_keep_parts.hpp"

namespace mlod::exporter {
namespace {

// A source mesh reference: level 0's mesh for a rewritten mesh, the kept copy's index, or -1.
int meshFor(const json& ref, const VrmRemap& m) {
    size_t mesh = 0;
    if (!indexIn(ref, m.mesh.size(), mesh)) return -1;
    if (m.mesh[mesh] >= 0) return m.mesh[mesh];
    return m.mesh_rewritten[mesh] ? m.lod_mesh : -1;
}

bool nodeRewritten(const json& ref, const VrmRemap& m) {
    size_t node = 0;
    return indexIn(ref, m.node_rewritten.size(), node) && m.node_rewritten[node];
}

// Keeps the entries of `list` that `keep` accepts (it may rewrite them); returns how many went.
template <typename Keep>
size_t filter(json& list, Keep keep) {
    if (!list.is_array()) return 0;
    json kept = json::array();
    size_t dropped = 0;
    for (json& e : list) {
        if (keep(e)) kept.push_back(std::move(e));
        else ++dropped;
    }
    list = std::move(kept);
    return dropped;
}

// VRM 0.x: firstPerson.meshAnnotations[].mesh, blendShapeMaster.blendShapeGroups[].binds[].mesh.
void remapVrm0(json& vrm, const VrmRemap& m, const char* path, const Logger& log) {
    if (!vrm.is_object()) return;
    if (vrm.contains("firstPerson") && vrm["firstPerson"].is_object() &&
        vrm["firstPerson"].contains("meshAnnotations")) {
        std::set<int> seen;  // several merged meshes become one: its first annotation holds
        const size_t gone = filter(vrm["firstPerson"]["meshAnnotations"], [&](json& a) {
            if (!a.is_object() || !a.contains("mesh")) return true;
            const int mesh = meshFor(a["mesh"], m);
            if (mesh < 0 || !seen.insert(mesh).second) return false;
            a["mesh"] = mesh;
            return true;
        });
        if (gone > 0)
            logf(log, LogLevel::Warning, "%s: VRM firstPerson: %zu mesh annotations dropped (their meshes were merged)",
                 path, gone);
    }
    size_t binds = 0;
    if (vrm.contains("blendShapeMaster") && vrm["blendShapeMaster"].is_object() &&
        vrm["blendShapeMaster"].contains("blendShapeGroups") && vrm["blendShapeMaster"]["blendShapeGroups"].is_array())
        for (json& group : vrm["blendShapeMaster"]["blendShapeGroups"])
            if (group.is_object() && group.contains("binds"))
                binds += filter(group["binds"], [&](json& bind) {
                    if (!bind.is_object() || !bind.contains("mesh")) return true;
                    size_t mesh = 0;
                    if (!indexIn(bind["mesh"], m.mesh.size(), mesh) || m.mesh[mesh] < 0) return false;
                    bind["mesh"] = m.mesh[mesh];
                    return true;
                });
    if (binds > 0)
        logf(log, LogLevel::Warning,
             "%s: VRM blendShapeMaster: %zu morph-target binds dropped (the LoD meshes have no morph targets)", path,
             binds);
}

// VRM 1.0: firstPerson.meshAnnotations[].node, expressions.{preset,custom}.*.morphTargetBinds[].node.
void remapVrm1(json& vrm, const VrmRemap& m, const char* path, const Logger& log) {
    if (!vrm.is_object()) return;
    if (vrm.contains("firstPerson") && vrm["firstPerson"].is_object() &&
        vrm["firstPerson"].contains("meshAnnotations")) {
        bool lod_annotated = false;
        const size_t gone = filter(vrm["firstPerson"]["meshAnnotations"], [&](json& a) {
            if (!a.is_object() || !a.contains("node") || !nodeRewritten(a["node"], m)) return true;
            if (lod_annotated) return false;
            lod_annotated = true;
            a["node"] = m.lod_node;
            return true;
        });
        if (gone > 0)
            logf(log, LogLevel::Warning,
                 "%s: VRMC_vrm firstPerson: %zu mesh annotations dropped (their nodes' meshes were merged)", path, gone);
    }
    size_t binds = 0;
    if (vrm.contains("expressions") && vrm["expressions"].is_object())
        for (const char* kind : {"preset", "custom"}) {
            json& set = vrm["expressions"][kind];
            if (!set.is_object()) {
                if (set.is_null()) vrm["expressions"].erase(kind);
                continue;
            }
            for (auto& expression : set.items())
                if (expression.value().is_object() && expression.value().contains("morphTargetBinds"))
                    binds += filter(expression.value()["morphTargetBinds"], [&](json& bind) {
                        return !(bind.is_object() && bind.contains("node") && nodeRewritten(bind["node"], m));
                    });
        }
    if (binds > 0)
        logf(log, LogLevel::Warning,
             "%s: VRMC_vrm expressions: %zu morph-target binds dropped (the LoD meshes have no morph targets)", path,
             binds);
}

}  // namespace

void remapVrm(json& root_extensions, const VrmRemap& remap, const char* path, const Logger& log) {
    if (root_extensions.contains("VRM")) remapVrm0(root_extensions["VRM"], remap, path, log);
    if (root_extensions.contains("VRMC_vrm")) remapVrm1(root_extensions["VRMC_vrm"], remap, path, log);
}

}  // namespace mlod::exporter
