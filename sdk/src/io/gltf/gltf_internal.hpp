// Private vocabulary of the glTF importer: the parsed tinygltf model plus what the
// stages (file, accessors, skeleton, mesh, animation) hand to each other.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "mlod/core/model.hpp"
#include "mlod/io/import.hpp"

namespace mlod::gltf {

struct Context {
    const char* path;
    const Logger& log;
    const tinygltf::Model& model;
    int32_t only_mesh = -1;  // ImportOptions::only_mesh: load only the nodes using this mesh (-1: all)
    std::vector<bool> lod_hidden;  // per node: part of a coarser MSFT_lod level (findCoarserLodNodes)
    InputLimits limits;            // ImportOptions::limits
};

// --- gltf_file.cpp -----------------------------------------------------------------
// Reads the file, checks a GLB container itself, then runs tinygltf (images are not decoded).
Result loadModel(const char* path, const InputLimits& limits, const Logger& log, tinygltf::Model& model);
// The same from bytes in memory (GLB or JSON, told by content); `path` names them in messages,
// `base_dir` resolves external buffers.
Result parseModel(const std::vector<unsigned char>& bytes, const char* path, const std::string& base_dir,
                  const Logger& log, tinygltf::Model& model);
// The whole import from bytes in memory (what importGltf does once the file is read; what
// the fuzzer drives). External buffers are not reachable (no base directory).
Result importBytes(const unsigned char* data, size_t size, const char* path, const ImportOptions& options,
                   const Logger& log, Asset& out);

// --- gltf_accessors.cpp ------------------------------------------------------------
// Encodings a float-valued accessor may use (glTF 2.0 3.7.2.1 and KHR_mesh_quantization):
// integers are decoded by the accessor's own `normalized` flag, so each attribute names
// exactly the encodings it admits.
enum FloatEncoding : unsigned {
    kFloat = 1u,
    kUnsignedNormalized = 2u,  // UNSIGNED_BYTE/SHORT, normalized: c / 255, c / 65535
    kSignedNormalized = 4u,    // BYTE/SHORT, normalized: max(c / 127, -1), max(c / 32767, -1)
    kUnsignedInteger = 8u,     // UNSIGNED_BYTE/SHORT as plain values
    kSignedInteger = 16u,      // BYTE/SHORT as plain values
    kAnyNormalized = kUnsignedNormalized | kSignedNormalized,
    kAnyEncoding = kFloat | kAnyNormalized | kUnsignedInteger | kSignedInteger,
};
struct FloatFormat {
    int components;
    unsigned encodings;  // FloatEncoding bits
};
Result readFloats(const Context& c, int accessor, const FloatFormat& format, const char* what,
                  std::vector<float>& out);
// True when the accessor exists and stores integers (a quantized attribute).
bool isIntegerAccessor(const Context& c, int accessor);
// Integer accessor (UNSIGNED_BYTE/SHORT/INT, `components` per element; INT only when `allow_uint32`).
Result readUints(const Context& c, int accessor, int components, bool allow_uint32, const char* what,
                 std::vector<uint32_t>& out);
// Element count of an accessor (after its index is checked).
Result accessorCount(const Context& c, int accessor, const char* what, size_t& count);

// --- gltf_skeleton.cpp -------------------------------------------------------------
struct NodeGraph {
    std::vector<int> parent;        // -1 for a scene root
    std::vector<int> preorder;      // parents first: roots in node order, children as listed
    std::vector<Transform> local_trs;
    std::vector<Mat4> local;
    std::vector<Mat4> world;        // rest pose
    std::vector<int> joint_of_node; // our joint index, or -1
    // Per joint: the node, and the non-joint nodes folded between it and its joint parent.
    std::vector<int> node_of_joint;
    std::vector<Mat4> joint_prefix;
    std::vector<bool> joint_has_prefix;
    // Nearest joint at or above the node, or -1.
    int nearestJoint(int node) const;
};

// One glTF skin seen from our skeleton: joint slot -> our joint, and the vertex
// correction into the first skin's bind space (identity when the skin agrees).
struct SkinBinding {
    // KHR_mesh_quantization: the skin's inverse binds carry the positions' dequantization,
    // which is moved onto the vertices (v' = dequantize * v) so the bind space stays metric.
    Mat4 dequantize = Mat4(1.0f);
    bool has_dequantize = false;
    std::vector<int> joints;
    std::vector<Mat4> correction;
    bool needs_correction = false;
};

Result buildNodeGraph(const Context& c, NodeGraph& graph);
Result buildSkeleton(const Context& c, NodeGraph& graph, Skeleton& skeleton, std::vector<SkinBinding>& skins);

// --- gltf_extensions.cpp -----------------------------------------------------------
// Unsupported: an extensionsRequired entry that changes what we read (named in the message).
Result checkRequiredExtensions(const char* path, const Logger& log, const std::vector<std::string>& required);
// MSFT_lod: marks the nodes (and their subtrees) listed in any node's MSFT_lod ids.
Result findCoarserLodNodes(const Context& c, const NodeGraph& graph, std::vector<bool>& hidden);
// A mesh node the mesh stage loads: only_mesh when set, else every node but coarser LoD levels.
bool loadsMeshNode(const Context& c, size_t node);
// uv0 as the base color texture samples it: KHR_texture_transform when it applies to
// TEXCOORD_0 (gltfpack puts uv dequantization there); identity otherwise.
struct UvTransform {
    Vec3 u = Vec3(1.0f, 0.0f, 0.0f);  // u' = dot(u, (u, v, 1))
    Vec3 v = Vec3(0.0f, 1.0f, 0.0f);
    bool identity = true;
};
Result uvTransformOf(const Context& c, int material, UvTransform& out);

// --- gltf_mesh.cpp -----------------------------------------------------------------
// `merged_nodes` gets the mesh nodes whose triangles went into `mesh`, ascending.
Result buildMesh(const Context& c, const NodeGraph& graph, const std::vector<SkinBinding>& skins,
                 const Skeleton& skeleton, SkinnedMesh& mesh, SourceStats& stats, std::vector<int>& merged_nodes);

// --- gltf_animation.cpp ------------------------------------------------------------
Result buildClips(const Context& c, const NodeGraph& graph, const Skeleton& skeleton,
                  const ImportOptions& options, Asset& asset);

}  // namespace mlod::gltf
