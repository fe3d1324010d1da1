// The skeleton as glTF joint nodes with their bind-pose locals, and the skin over them.
#include "io/export/gltf_builder.hpp"

namespace mlod::exporter {
namespace {

// TRS fields only where they differ from the identity, so the JSON stays small.
void setNodeTransform(tinygltf::Node& node, const Transform& t) {
    if (t.translation != Vec3(0.0f)) node.translation = {t.translation.x, t.translation.y, t.translation.z};
    if (t.rotation != Quat(1.0f, 0.0f, 0.0f, 0.0f)) {
        const Quat q = unitQuat(t.rotation);
        node.rotation = {q.x, q.y, q.z, q.w};
    }
    if (t.scale != Vec3(1.0f)) node.scale = {t.scale.x, t.scale.y, t.scale.z};
}

}  // namespace

int addInverseBinds(GltfBuilder& b, const Skeleton& skeleton) {
    // glTF wants inverse binds affine with an exact (0, 0, 0, 1) last row.
    std::vector<Mat4> inverse_bind(skeleton.inverse_bind.begin(), skeleton.inverse_bind.end());
    for (Mat4& ib : inverse_bind) {
        ib[0][3] = ib[1][3] = ib[2][3] = 0.0f;
        ib[3][3] = 1.0f;
    }
    return b.addMat4(inverse_bind.data(), inverse_bind.size());
}

int addSkin(GltfBuilder& b, const Skeleton& skeleton, std::vector<int>& out_scene_roots) {
    tinygltf::Model& m = b.model();
    const uint32_t n = skeleton.jointCount();
    std::vector<int> roots;
    for (uint32_t j = 0; j < n; ++j) {
        tinygltf::Node node;
        node.name = utf8Sanitized(skeleton.names[j].c_str());
        setNodeTransform(node, skeleton.bind_local[j]);
        m.nodes.push_back(std::move(node));
        const int32_t p = skeleton.parents[j];
        if (p == kNoParent)
            roots.push_back(static_cast<int>(j));
        else
            m.nodes[p].children.push_back(static_cast<int>(j));
    }

    tinygltf::Skin skin;
    skin.joints.resize(n);
    for (uint32_t j = 0; j < n; ++j) skin.joints[j] = static_cast<int>(j);
    skin.inverseBindMatrices = addInverseBinds(b, skeleton);

    if (roots.size() == 1) {
        skin.skeleton = roots[0];
        out_scene_roots.push_back(roots[0]);
    } else {
        // A forest has no joint that is a common root: group the roots under an identity node
        // (roots' bind locals are in model space, so the group changes nothing).
        tinygltf::Node group;
        group.name = "skeleton";
        group.children = roots;
        m.nodes.push_back(std::move(group));
        skin.skeleton = static_cast<int>(m.nodes.size() - 1);
        out_scene_roots.push_back(skin.skeleton);
    }
    skin.name = "skin";
    m.skins.push_back(std::move(skin));
    return static_cast<int>(m.skins.size() - 1);
}

}  // namespace mlod::exporter
