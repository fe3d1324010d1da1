// Mesh stage: every primitive of every skinned mesh node, plus rigid attachments (mesh
// nodes under a joint, bound with weight 1), merged into one SkinnedMesh in bind space.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <glm/gtc/matrix_inverse.hpp>

#include "io/gltf/gltf_internal.hpp"

namespace mlod::gltf {
namespace {

// One primitive's vertices and triangles, before it is appended to the merged mesh.
struct Part {
    std::vector<Vec3> positions, normals;
    std::vector<Vec2> uv0;
    std::vector<uint32_t> triangles;
    std::vector<uint16_t> joints;  // kMaxInfluences per vertex
    std::vector<float> weights;
    int material = -1;
};

int findAttribute(const tinygltf::Primitive& p, const char* name) {
    const auto it = p.attributes.find(name);
    return it == p.attributes.end() ? -1 : it->second;
}

int primitiveMode(const tinygltf::Primitive& p) { return p.mode < 0 ? TINYGLTF_MODE_TRIANGLES : p.mode; }

bool isTriangleMode(int mode) {
    return mode == TINYGLTF_MODE_TRIANGLES || mode == TINYGLTF_MODE_TRIANGLE_STRIP || mode == TINYGLTF_MODE_TRIANGLE_FAN;
}

size_t trianglesOf(int mode, size_t index_count) {
    if (mode == TINYGLTF_MODE_TRIANGLES) return index_count / 3;
    if (isTriangleMode(mode)) return index_count >= 3 ? index_count - 2 : 0;
    return 0;
}

// Per-mesh geometry counts, over model.meshes (not nodes): what the file stores.
Result countSource(const Context& c, SourceStats& stats) {
    for (size_t mi = 0; mi < c.model.meshes.size(); ++mi) {
        size_t targets = 0;
        for (const tinygltf::Primitive& p : c.model.meshes[mi].primitives) {
            ++stats.mesh_primitives;
            targets = std::max(targets, p.targets.size());
            const int position = findAttribute(p, "POSITION");
            if (position < 0) continue;  // rejected later if the primitive is used
            size_t vertices = 0, indices = 0;
            Result r = accessorCount(c, position, "POSITION", vertices);
            if (!ok(r)) return r;
            if (p.indices >= 0) {
                r = accessorCount(c, p.indices, "indices", indices);
                if (!ok(r)) return r;
            } else {
                indices = vertices;
            }
            stats.vertices += static_cast<uint32_t>(vertices);
            stats.triangles += static_cast<uint32_t>(trianglesOf(primitiveMode(p), indices));
        }
        stats.dropped_morph_targets += static_cast<uint32_t>(targets);
    }
    return Result::Ok;
}

Result readTriangles(const Context& c, const tinygltf::Primitive& p, const char* what, size_t vertex_count,
                     std::vector<uint32_t>& out) {
    std::vector<uint32_t> indices;
    if (p.indices >= 0) {
        Result r = readUints(c, p.indices, 1, true, what, indices);
        if (!ok(r)) return r;
        for (size_t i = 0; i < indices.size(); ++i)
            if (indices[i] >= vertex_count)
                return fail(c.log, Result::InvalidData, "%s: %s index %zu is %u, at or past the vertex count %zu",
                            c.path, what, i, indices[i], vertex_count);
    } else {
        indices.resize(vertex_count);
        for (size_t i = 0; i < vertex_count; ++i) indices[i] = static_cast<uint32_t>(i);
    }
    const int mode = primitiveMode(p);
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (indices.size() % 3 != 0)
            return fail(c.log, Result::InvalidData, "%s: %s has %zu indices, not a multiple of 3", c.path, what,
                        indices.size());
        out = std::move(indices);
        return Result::Ok;
    }
    out.clear();
    for (size_t i = 0; i + 2 < indices.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {  // glTF: {v_i, v_i+(1+i%2), v_i+(2-i%2)}
            out.insert(out.end(), {indices[i], indices[i + 1 + i % 2], indices[i + 2 - i % 2]});
        } else {  // fan: {v_i+1, v_i+2, v_0}
            out.insert(out.end(), {indices[i + 1], indices[i + 2], indices[0]});
        }
    }
    return Result::Ok;
}

// Area-weighted vertex normals for a primitive that lacks NORMAL when others have it.
void computeNormals(Part& part) {
    part.normals.assign(part.positions.size(), Vec3(0.0f));
    for (size_t t = 0; t + 2 < part.triangles.size(); t += 3) {
        const uint32_t a = part.triangles[t], b = part.triangles[t + 1], d = part.triangles[t + 2];
        const Vec3 n = glm::cross(part.positions[b] - part.positions[a], part.positions[d] - part.positions[a]);
        part.normals[a] += n;
        part.normals[b] += n;
        part.normals[d] += n;
    }
    for (Vec3& n : part.normals) {
        const float len = glm::length(n);
        n = len > 0.0f && isFinite(len) ? n / len : Vec3(0.0f, 1.0f, 0.0f);
    }
}

Result readGeometry(const Context& c, int mesh_index, size_t prim_index, Part& part) {
    const tinygltf::Primitive& p = c.model.meshes[static_cast<size_t>(mesh_index)].primitives[prim_index];
    char what[96];
    std::snprintf(what, sizeof what, "mesh %d primitive %zu", mesh_index, prim_index);
    const int position = findAttribute(p, "POSITION");
    if (position < 0) return fail(c.log, Result::InvalidData, "%s: %s has no POSITION attribute", c.path, what);
    std::vector<float> values;
    std::string label = std::string(what) + " POSITION";
    Result r = readFloats(c, position, FloatFormat{3, kAnyEncoding}, label.c_str(), values);
    if (!ok(r)) return r;
    const size_t n = values.size() / 3;
    part.positions.resize(n);
    for (size_t v = 0; v < n; ++v) {
        part.positions[v] = Vec3(values[3 * v], values[3 * v + 1], values[3 * v + 2]);
        if (!isFinite(part.positions[v]))
            return fail(c.log, Result::InvalidData, "%s: %s vertex %zu has a non-finite position", c.path, what, v);
    }
    const int normal = findAttribute(p, "NORMAL");
    if (normal >= 0) {
        label = std::string(what) + " NORMAL";
        r = readFloats(c, normal, FloatFormat{3, kFloat | kSignedNormalized}, label.c_str(), values);
        if (!ok(r)) return r;
        if (values.size() != 3 * n)
            return fail(c.log, Result::InvalidData, "%s: %s NORMAL count differs from POSITION count", c.path, what);
        part.normals.resize(n);
        for (size_t v = 0; v < n; ++v) part.normals[v] = Vec3(values[3 * v], values[3 * v + 1], values[3 * v + 2]);
    }
    const int uv = findAttribute(p, "TEXCOORD_0");
    if (uv >= 0) {
        label = std::string(what) + " TEXCOORD_0";
        r = readFloats(c, uv, FloatFormat{2, kAnyEncoding}, label.c_str(), values);
        if (!ok(r)) return r;
        if (values.size() != 2 * n)
            return fail(c.log, Result::InvalidData, "%s: %s TEXCOORD_0 count differs from POSITION count", c.path,
                        what);
        UvTransform transform;
        r = uvTransformOf(c, p.material, transform);
        if (!ok(r)) return r;
        part.uv0.resize(n);
        for (size_t v = 0; v < n; ++v) {
            const Vec3 uv1(values[2 * v], values[2 * v + 1], 1.0f);
            part.uv0[v] = transform.identity ? Vec2(uv1) : Vec2(glm::dot(transform.u, uv1), glm::dot(transform.v, uv1));
        }
    }
    part.material = p.material;
    return readTriangles(c, p, what, n, part.triangles);
}

// Positions by m, normals by its inverse-transpose (renormalized).
void transformPart(const glm::dmat4& m, Part& part) {
    const glm::dmat3 normal_matrix = glm::inverseTranspose(glm::dmat3(m));
    for (Vec3& p : part.positions) p = Vec3(m * glm::dvec4(p, 1.0));
    for (Vec3& n : part.normals) {
        const glm::dvec3 t = normal_matrix * glm::dvec3(n);
        const double len = glm::length(t);
        if (len > 0.0) n = Vec3(t / len);
    }
}

// JOINTS_n index the primitive's skin.joints; map them to our joint order.
Result readInfluences(const Context& c, int mesh_index, size_t prim_index, int skin_index, const SkinBinding& skin,
                      Part& part) {
    const tinygltf::Primitive& p = c.model.meshes[static_cast<size_t>(mesh_index)].primitives[prim_index];
    const size_t n = part.positions.size();
    part.joints.assign(n * kMaxInfluences, 0);
    part.weights.assign(n * kMaxInfluences, 0.0f);
    std::vector<uint32_t> dominant_slot(n, 0);
    std::vector<float> dominant_weight(n, 0.0f);
    for (int set = 0; set < 2; ++set) {
        const std::string joints_name = "JOINTS_" + std::to_string(set), weights_name = "WEIGHTS_" + std::to_string(set);
        const int joints_accessor = findAttribute(p, joints_name.c_str());
        const int weights_accessor = findAttribute(p, weights_name.c_str());
        if (set == 0 && (joints_accessor < 0 || weights_accessor < 0))
            return fail(c.log, Result::InvalidData, "%s: mesh %d primitive %zu is skinned but lacks JOINTS_0/WEIGHTS_0",
                        c.path, mesh_index, prim_index);
        if (joints_accessor < 0 || weights_accessor < 0) break;
        char what[96];
        std::snprintf(what, sizeof what, "mesh %d primitive %zu %s", mesh_index, prim_index, joints_name.c_str());
        std::vector<uint32_t> joints;
        Result r = readUints(c, joints_accessor, 4, false, what, joints);
        if (!ok(r)) return r;
        std::snprintf(what, sizeof what, "mesh %d primitive %zu %s", mesh_index, prim_index, weights_name.c_str());
        std::vector<float> weights;
        r = readFloats(c, weights_accessor, FloatFormat{4, kFloat | kUnsignedNormalized}, what, weights);
        if (!ok(r)) return r;
        if (joints.size() != 4 * n || weights.size() != 4 * n)
            return fail(c.log, Result::InvalidData, "%s: mesh %d primitive %zu %s/%s count differs from POSITION count",
                        c.path, mesh_index, prim_index, joints_name.c_str(), weights_name.c_str());
        for (size_t v = 0; v < n; ++v)
            for (int k = 0; k < 4; ++k) {
                const size_t slot = static_cast<size_t>(set * 4 + k);
                const uint32_t skin_joint = joints[4 * v + k];
                const float w = weights[4 * v + k];
                // Zero-weight slots carry no influence: their joint index is irrelevant.
                if (w == 0.0f) continue;
                if (skin_joint >= skin.joints.size())
                    return fail(c.log, Result::InvalidData,
                                "%s: mesh %d primitive %zu vertex %zu: joint index %u is at or past skin %d's joint "
                                "count %zu",
                                c.path, mesh_index, prim_index, v, skin_joint, skin_index, skin.joints.size());
                part.joints[v * kMaxInfluences + slot] = static_cast<uint16_t>(skin.joints[skin_joint]);
                part.weights[v * kMaxInfluences + slot] = w;
                if (w > dominant_weight[v]) {
                    dominant_weight[v] = w;
                    dominant_slot[v] = skin_joint;
                }
            }
    }
    if (skin.has_dequantize) transformPart(glm::dmat4(skin.dequantize), part);
    if (!skin.needs_correction) return Result::Ok;
    // v' = IBM1(j)^-1 * IBM2(j) * v with j the dominant joint; normals by the inverse-transpose.
    for (size_t v = 0; v < n; ++v) {
        const Mat4& m = skin.correction[dominant_slot[v]];
        part.positions[v] = Vec3(m * Vec4(part.positions[v], 1.0f));
        if (!part.normals.empty()) {
            const Vec3 t = glm::inverseTranspose(glm::mat3(m)) * part.normals[v];
            const float len = glm::length(t);
            if (len > 0.0f) part.normals[v] = t / len;
        }
    }
    return Result::Ok;
}

// v_model = IBM(J)^-1 * World_rest(J)^-1 * World_rest(N) * v: skinning at rest puts it back in place.
void bindRigid(const NodeGraph& g, const Skeleton& skeleton, int node, int joint, Part& part) {
    const glm::dmat4 to_bind = glm::inverse(glm::dmat4(skeleton.inverse_bind[static_cast<size_t>(joint)])) *
                               glm::inverse(glm::dmat4(g.world[static_cast<size_t>(g.node_of_joint[static_cast<size_t>(joint)])])) *
                               glm::dmat4(g.world[static_cast<size_t>(node)]);
    transformPart(to_bind, part);
    const size_t count = part.positions.size();
    part.joints.assign(count * kMaxInfluences, 0);
    part.weights.assign(count * kMaxInfluences, 0.0f);
    for (size_t v = 0; v < count; ++v) {
        part.joints[v * kMaxInfluences] = static_cast<uint16_t>(joint);
        part.weights[v * kMaxInfluences] = 1.0f;
    }
}

Result appendParts(const Context& c, std::vector<Part>& parts, SkinnedMesh& mesh) {
    size_t vertex_total = 0, triangle_total = 0;
    bool any_normals = false, any_uv = false;
    for (const Part& part : parts) {
        vertex_total += part.positions.size();
        triangle_total += part.triangles.size() / 3;
        any_normals = any_normals || !part.normals.empty();
        any_uv = any_uv || !part.uv0.empty();
    }
    if (vertex_total > 0xFFFFFFFFull / kMaxInfluences || triangle_total > 0xFFFFFFFFull / 3)
        return fail(c.log, Result::Unsupported, "%s: the mesh is too large (%zu vertices)", c.path, vertex_total);
    Result r = checkLimit(c.log, c.path, "vertices", static_cast<double>(vertex_total), c.limits.max_vertices,
                          "max_vertices");
    if (ok(r))
        r = checkLimit(c.log, c.path, "triangles", static_cast<double>(triangle_total), c.limits.max_triangles,
                       "max_triangles");
    if (!ok(r)) return r;
    mesh.resizeVertices(static_cast<uint32_t>(vertex_total), any_normals, any_uv);
    mesh.indices.reserve(triangle_total * 3);
    size_t base = 0;
    for (Part& part : parts) {
        if (any_normals && part.normals.empty()) computeNormals(part);
        const size_t n = part.positions.size();
        for (size_t v = 0; v < n; ++v) {
            mesh.positions[base + v] = part.positions[v];
            if (any_normals) mesh.normals[base + v] = part.normals[v];
            if (any_uv) mesh.uv0[base + v] = part.uv0.empty() ? Vec2(0.0f) : part.uv0[v];
        }
        std::copy(part.joints.begin(), part.joints.end(), mesh.joints.begin() + static_cast<std::ptrdiff_t>(base * kMaxInfluences));
        std::copy(part.weights.begin(), part.weights.end(), mesh.weights.begin() + static_cast<std::ptrdiff_t>(base * kMaxInfluences));
        MaterialRange range;
        range.first_triangle = static_cast<uint32_t>(mesh.indices.size() / 3);
        range.triangle_count = static_cast<uint32_t>(part.triangles.size() / 3);
        range.material = part.material;
        mesh.materials.push_back(range);
        for (uint32_t i : part.triangles) mesh.indices.push_back(static_cast<uint32_t>(base + i));
        base += n;
        part = Part{};  // release as we go
    }
    return Result::Ok;
}

}  // namespace

Result buildMesh(const Context& c, const NodeGraph& g, const std::vector<SkinBinding>& skins,
                 const Skeleton& skeleton, SkinnedMesh& mesh, SourceStats& stats, std::vector<int>& merged_nodes) {
    const tinygltf::Model& m = c.model;
    merged_nodes.clear();
    Result r = countSource(c, stats);
    if (!ok(r)) return r;
    if (stats.dropped_morph_targets > 0)
        logf(c.log, LogLevel::Warning, "%s: %u morph targets dropped (mlod does not support morph targets)", c.path,
             stats.dropped_morph_targets);

    // ImportOptions::only_mesh (one LoD level of a baked file): other mesh nodes are ignored;
    // without it, coarser MSFT_lod levels are (loadsMeshNode).
    if (c.only_mesh >= 0 && static_cast<size_t>(c.only_mesh) >= m.meshes.size())
        return fail(c.log, Result::InvalidArgument, "%s: mesh %d was asked for, but the file has %zu meshes", c.path,
                    c.only_mesh, m.meshes.size());
    std::vector<Part> parts;
    uint32_t skipped_nodes = 0, skipped_primitives = 0;
    for (size_t node = 0; node < m.nodes.size(); ++node) {
        const tinygltf::Node& n = m.nodes[node];
        if (!loadsMeshNode(c, node)) continue;
        if (static_cast<size_t>(n.mesh) >= m.meshes.size())
            return fail(c.log, Result::InvalidData, "%s: node %zu refers to mesh %d, which does not exist", c.path, node,
                        n.mesh);
        if (n.skin >= 0 && static_cast<size_t>(n.skin) >= m.skins.size())
            return fail(c.log, Result::InvalidData, "%s: node %zu refers to skin %d, which does not exist", c.path, node,
                        n.skin);
        const int rigid_joint = n.skin < 0 ? g.nearestJoint(static_cast<int>(node)) : -1;
        if (n.skin < 0 && rigid_joint < 0) {
            ++skipped_nodes;
            continue;
        }
        if (n.skin < 0) ++stats.rigid_attachments;
        merged_nodes.push_back(static_cast<int>(node));
        const std::vector<tinygltf::Primitive>& primitives = m.meshes[static_cast<size_t>(n.mesh)].primitives;
        for (size_t pi = 0; pi < primitives.size(); ++pi) {
            if (!isTriangleMode(primitiveMode(primitives[pi]))) {
                ++skipped_primitives;
                continue;
            }
            Part part;
            r = readGeometry(c, n.mesh, pi, part);
            if (!ok(r)) return r;
            if (n.skin >= 0)
                r = readInfluences(c, n.mesh, pi, n.skin, skins[static_cast<size_t>(n.skin)], part);
            else
                bindRigid(g, skeleton, static_cast<int>(node), rigid_joint, part);
            if (!ok(r)) return r;
            parts.push_back(std::move(part));
        }
    }
    if (skipped_nodes > 0)
        logf(c.log, LogLevel::Warning, "%s: %u mesh nodes are neither skinned nor under a joint and were skipped",
             c.path, skipped_nodes);
    if (skipped_primitives > 0)
        logf(c.log, LogLevel::Warning, "%s: %u point or line primitives were skipped", c.path, skipped_primitives);

    if (c.only_mesh >= 0 && parts.empty())
        return fail(c.log, Result::NotFound, "%s: no skinned (or joint-attached) node uses mesh %d", c.path, c.only_mesh);
    r = appendParts(c, parts, mesh);
    if (!ok(r)) return r;
    uint32_t renormalized = 0;
    r = normalizeInfluences(mesh, skeleton.jointCount(), c.path, c.log, &renormalized);
    if (!ok(r)) return r;
    stats.renormalized_vertices = renormalized;
    if (renormalized > 0)
        logf(c.log, LogLevel::Warning, "%s: %u vertices had weights not summing to 1 and were renormalized", c.path,
             renormalized);
    return Result::Ok;
}

}  // namespace mlod::gltf
