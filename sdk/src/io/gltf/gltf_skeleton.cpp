// Node hierarchy and joint skeleton: the hierarchy is checked to be a forest (no node
// with two parents, no cycle) before anything walks it, iteratively, so bad files cannot
// recurse forever. Joints are the distinct nodes of every skin, merged by node.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <queue>
#include <string>

#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

const char* nodeName(const tinygltf::Model& m, int n) { return m.nodes[static_cast<size_t>(n)].name.c_str(); }

Result nodeLocal(const Context& c, int index, Transform& trs, Mat4& matrix) {
    const tinygltf::Node& n = c.model.nodes[static_cast<size_t>(index)];
    const bool sizes_ok = (n.matrix.empty() || n.matrix.size() == 16) &&
                          (n.translation.empty() || n.translation.size() == 3) &&
                          (n.rotation.empty() || n.rotation.size() == 4) && (n.scale.empty() || n.scale.size() == 3);
    if (!sizes_ok)
        return fail(c.log, Result::InvalidData, "%s: node %d ('%s') has a transform of the wrong size", c.path, index,
                    n.name.c_str());
    if (n.matrix.size() == 16) {
        for (int k = 0; k < 16; ++k) matrix[k / 4][k % 4] = static_cast<float>(n.matrix[static_cast<size_t>(k)]);
        if (!isFinite(matrix))
            return fail(c.log, Result::InvalidData, "%s: node %d ('%s') has a non-finite matrix", c.path, index,
                        n.name.c_str());
        trs = fromMatrix(matrix);
        return Result::Ok;
    }
    trs = Transform{};
    if (!n.translation.empty()) trs.translation = Vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (!n.scale.empty()) trs.scale = Vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (!n.rotation.empty()) trs.rotation = Quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]));
    const float rotation_length = glm::length(trs.rotation);
    if (!isFinite(trs) || !(rotation_length > 0.0f))
        return fail(c.log, Result::InvalidData, "%s: node %d ('%s') has a non-finite or degenerate transform", c.path,
                    index, n.name.c_str());
    trs.rotation = trs.rotation / rotation_length;
    matrix = toMatrix(trs);
    return Result::Ok;
}

Result readInverseBinds(const Context& c, int skin_index, std::vector<Mat4>& out) {
    const tinygltf::Skin& skin = c.model.skins[static_cast<size_t>(skin_index)];
    out.assign(skin.joints.size(), Mat4(1.0f));
    if (skin.inverseBindMatrices < 0) return Result::Ok;
    std::vector<float> values;
    char what[64];
    std::snprintf(what, sizeof what, "skin %d inverseBindMatrices", skin_index);
    Result r = readFloats(c, skin.inverseBindMatrices, FloatFormat{16, kFloat}, what, values);
    if (!ok(r)) return r;
    if (values.size() / 16 < skin.joints.size())
        return fail(c.log, Result::InvalidData, "%s: skin %d has %zu inverse bind matrices for %zu joints", c.path,
                    skin_index, values.size() / 16, skin.joints.size());
    for (size_t j = 0; j < skin.joints.size(); ++j) {
        for (int k = 0; k < 16; ++k) out[j][k / 4][k % 4] = values[j * 16 + static_cast<size_t>(k)];
        if (!isFinite(out[j]))
            return fail(c.log, Result::InvalidData, "%s: skin %d inverse bind matrix %zu is not finite", c.path,
                        skin_index, j);
    }
    return Result::Ok;
}

// KHR_mesh_quantization: a skinned mesh node's own transform does not move it, so an
// encoder folds the positions' dequantization D into the skin's inverse binds (IBM * D);
// gltfpack also writes D as that node's transform. Finds D for `skin`: the local transform
// of the first loaded node skinned by it, when that node's positions are integers.
bool findDequantization(const Context& c, const NodeGraph& g, size_t skin, Mat4& d, int& from_node) {
    const tinygltf::Model& m = c.model;
    for (size_t node = 0; node < m.nodes.size(); ++node) {
        const tinygltf::Node& n = m.nodes[node];
        if (n.skin != static_cast<int>(skin) || !loadsMeshNode(c, node)) continue;
        if (static_cast<size_t>(n.mesh) >= m.meshes.size()) return false;  // reported by the mesh stage
        bool quantized = false;
        for (const tinygltf::Primitive& p : m.meshes[static_cast<size_t>(n.mesh)].primitives) {
            const auto it = p.attributes.find("POSITION");
            quantized = quantized || (it != p.attributes.end() && isIntegerAccessor(c, it->second));
        }
        if (!quantized) return false;
        d = g.local[node];
        from_node = static_cast<int>(node);
        if (d != Mat4(1.0f)) return true;
        // Other encoders may put D only in the inverse binds: skinning stays right, but the
        // bind shape is then in grid units, and nothing in the file says by how much.
        logf(c.log, LogLevel::Info,
             "%s: skin %zu: quantized positions but node %zu carries no dequantization transform; the bind shape "
             "stays in the quantization grid's units",
             c.path, skin, node);
        return false;
    }
    return false;
}

bool nearlyEqual(const Mat4& a, const Mat4& b) {
    float scale = 1.0f, diff = 0.0f;
    for (int col = 0; col < 4; ++col)
        for (int row = 0; row < 4; ++row) {
            scale = std::max(scale, std::fabs(a[col][row]));
            diff = std::max(diff, std::fabs(a[col][row] - b[col][row]));
        }
    return diff <= 1e-5f * scale;
}

}  // namespace

int NodeGraph::nearestJoint(int node) const {
    // The hierarchy is a checked forest, so this walk ends within node-count steps.
    while (node >= 0 && joint_of_node[static_cast<size_t>(node)] < 0) node = parent[static_cast<size_t>(node)];
    return node >= 0 ? joint_of_node[static_cast<size_t>(node)] : -1;
}

Result buildNodeGraph(const Context& c, NodeGraph& g) {
    const tinygltf::Model& m = c.model;
    const int node_count = static_cast<int>(m.nodes.size());
    g.parent.assign(m.nodes.size(), -1);
    for (int n = 0; n < node_count; ++n)
        for (int child : m.nodes[static_cast<size_t>(n)].children) {
            if (child < 0 || child >= node_count)
                return fail(c.log, Result::InvalidData, "%s: node %d ('%s') has child %d, which does not exist", c.path,
                            n, nodeName(m, n), child);
            if (child == n)
                return fail(c.log, Result::InvalidData,
                            "%s: node %d ('%s') is its own child: skin joints that do not form a tree", c.path, n,
                            nodeName(m, n));
            if (g.parent[static_cast<size_t>(child)] >= 0)
                return fail(c.log, Result::InvalidData,
                            "%s: node %d ('%s') has two parents (nodes %d and %d): skin joints that do not form a tree",
                            c.path, child, nodeName(m, child), g.parent[static_cast<size_t>(child)], n);
            g.parent[static_cast<size_t>(child)] = n;
        }
    // Preorder from the roots with an explicit stack; a node never reached sits on a cycle.
    g.preorder.clear();
    g.preorder.reserve(m.nodes.size());
    std::vector<int> stack;
    for (int root = 0; root < node_count; ++root) {
        if (g.parent[static_cast<size_t>(root)] >= 0) continue;
        stack.push_back(root);
        while (!stack.empty()) {
            const int n = stack.back();
            stack.pop_back();
            g.preorder.push_back(n);
            const std::vector<int>& children = m.nodes[static_cast<size_t>(n)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it) stack.push_back(*it);
        }
    }
    if (g.preorder.size() != m.nodes.size()) {
        std::vector<bool> reached(m.nodes.size(), false);
        for (int n : g.preorder) reached[static_cast<size_t>(n)] = true;
        int first = 0;
        while (reached[static_cast<size_t>(first)]) ++first;
        return fail(c.log, Result::InvalidData,
                    "%s: node %d ('%s') is part of a cycle in the node hierarchy: skin joints that do not form a tree",
                    c.path, first, nodeName(m, first));
    }
    g.local_trs.resize(m.nodes.size());
    g.local.resize(m.nodes.size());
    g.world.resize(m.nodes.size());
    for (int n : g.preorder) {
        Result r = nodeLocal(c, n, g.local_trs[static_cast<size_t>(n)], g.local[static_cast<size_t>(n)]);
        if (!ok(r)) return r;
        const int p = g.parent[static_cast<size_t>(n)];
        g.world[static_cast<size_t>(n)] = p < 0 ? g.local[static_cast<size_t>(n)]
                                                : g.world[static_cast<size_t>(p)] * g.local[static_cast<size_t>(n)];
    }
    return Result::Ok;
}

Result buildSkeleton(const Context& c, NodeGraph& g, Skeleton& skeleton, std::vector<SkinBinding>& skins) {
    const tinygltf::Model& m = c.model;
    if (m.skins.empty())
        return fail(c.log, Result::Unsupported, "%s: the file has no skin (mlod needs a skinned character)", c.path);
    std::vector<bool> is_joint(m.nodes.size(), false);
    for (size_t s = 0; s < m.skins.size(); ++s) {
        if (m.skins[s].joints.empty())
            return fail(c.log, Result::InvalidData, "%s: skin %zu lists no joints", c.path, s);
        for (int node : m.skins[s].joints) {
            if (node < 0 || static_cast<size_t>(node) >= m.nodes.size())
                return fail(c.log, Result::InvalidData, "%s: skin %zu lists joint node %d, which does not exist", c.path,
                            s, node);
            is_joint[static_cast<size_t>(node)] = true;
        }
    }
    // Parents first, otherwise lowest node index first: a file whose nodes are already
    // listed parents-first keeps its order (so mlod's own glTF export round-trips).
    std::vector<std::vector<int>> joint_children(m.nodes.size());
    std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
    for (size_t n = 0; n < m.nodes.size(); ++n) {
        if (!is_joint[n]) continue;
        int above = g.parent[n];
        while (above >= 0 && !is_joint[static_cast<size_t>(above)]) above = g.parent[static_cast<size_t>(above)];
        if (above < 0) ready.push(static_cast<int>(n));
        else joint_children[static_cast<size_t>(above)].push_back(static_cast<int>(n));
    }
    g.joint_of_node.assign(m.nodes.size(), -1);
    g.node_of_joint.clear();
    while (!ready.empty()) {
        const int n = ready.top();
        ready.pop();
        g.joint_of_node[static_cast<size_t>(n)] = static_cast<int>(g.node_of_joint.size());
        g.node_of_joint.push_back(n);
        for (int child : joint_children[static_cast<size_t>(n)]) ready.push(child);
    }
    if (g.node_of_joint.size() > 65535)
        return fail(c.log, Result::Unsupported, "%s: %zu joints (at most 65535)", c.path, g.node_of_joint.size());
    const Result limited = checkLimit(c.log, c.path, "joints", static_cast<double>(g.node_of_joint.size()),
                                      c.limits.max_joints, "max_joints");
    if (!ok(limited)) return limited;

    // Inverse binds: the first skin naming a joint wins; later disagreeing skins get a correction.
    const size_t joint_count = g.node_of_joint.size();
    std::vector<Mat4> inverse_bind(joint_count, Mat4(1.0f));
    std::vector<bool> has_inverse_bind(joint_count, false);
    skins.assign(m.skins.size(), SkinBinding{});
    for (size_t s = 0; s < m.skins.size(); ++s) {
        std::vector<Mat4> ibm;
        Result r = readInverseBinds(c, static_cast<int>(s), ibm);
        if (!ok(r)) return r;
        SkinBinding& b = skins[s];
        int dequantize_node = -1;
        if (findDequantization(c, g, s, b.dequantize, dequantize_node)) {
            const glm::dmat4 d(b.dequantize);
            const double det = glm::determinant(d);
            if (std::isfinite(det) && det != 0.0) {
                const glm::dmat4 inverse_d = glm::inverse(d);
                for (Mat4& x : ibm) x = Mat4(glm::dmat4(x) * inverse_d);
                b.has_dequantize = true;
                logf(c.log, LogLevel::Info,
                     "%s: skin %zu: quantized positions; node %d's transform dequantizes them (taken out of the "
                     "inverse binds)",
                     c.path, s, dequantize_node);
            } else {
                logf(c.log, LogLevel::Warning,
                     "%s: skin %zu: node %d's transform is singular; its quantized positions stay in grid units",
                     c.path, s, dequantize_node);
            }
        }
        const std::vector<int>& nodes = m.skins[s].joints;
        b.joints.resize(nodes.size());
        b.correction.assign(nodes.size(), Mat4(1.0f));
        for (size_t slot = 0; slot < nodes.size(); ++slot) {
            const int j = g.joint_of_node[static_cast<size_t>(nodes[slot])];
            b.joints[slot] = j;
            if (!has_inverse_bind[static_cast<size_t>(j)]) {
                inverse_bind[static_cast<size_t>(j)] = ibm[slot];
                has_inverse_bind[static_cast<size_t>(j)] = true;
            } else if (!nearlyEqual(inverse_bind[static_cast<size_t>(j)], ibm[slot])) {
                b.correction[slot] = glm::inverse(inverse_bind[static_cast<size_t>(j)]) * ibm[slot];
                b.needs_correction = true;
            }
        }
        if (b.needs_correction)
            logf(c.log, LogLevel::Warning,
                 "%s: skin %zu disagrees with an earlier skin on inverse bind matrices; its vertices are moved into "
                 "the first skin's bind space",
                 c.path, s);
    }

    // Parent = nearest joint ancestor; non-joint nodes in between are folded into bind_local.
    g.joint_prefix.assign(joint_count, Mat4(1.0f));
    g.joint_has_prefix.assign(joint_count, false);
    for (size_t j = 0; j < joint_count; ++j) {
        const int node = g.node_of_joint[j];
        int above = g.parent[static_cast<size_t>(node)];
        Mat4 prefix(1.0f);
        bool has_prefix = false;
        while (above >= 0 && g.joint_of_node[static_cast<size_t>(above)] < 0) {
            prefix = g.local[static_cast<size_t>(above)] * prefix;
            has_prefix = true;
            above = g.parent[static_cast<size_t>(above)];
        }
        const int parent = above >= 0 ? g.joint_of_node[static_cast<size_t>(above)] : kNoParent;
        g.joint_prefix[j] = prefix;
        g.joint_has_prefix[j] = has_prefix;
        const Transform local = has_prefix ? fromMatrix(prefix * g.local[static_cast<size_t>(node)])
                                           : g.local_trs[static_cast<size_t>(node)];
        const std::string& name = m.nodes[static_cast<size_t>(node)].name;
        const std::string label = name.empty() ? "node" + std::to_string(node) : name;
        skeleton.addJoint(label.c_str(), parent, local, inverse_bind[j]);
    }
    return Result::Ok;
}

}  // namespace mlod::gltf
