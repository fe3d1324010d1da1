// The skinning input, prepared once per mesh at build time for the CPU kernels:
// vertices grouped by influence count (1..K), stored AoSoA in blocks of kSkinBlock
// lanes (each group padded to a whole block), with the output index of every lane.
// Immutable once built; shareable between characters and threads.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

// Lanes per block: the widest kernel's vector (16 floats); narrower kernels split a block.
constexpr uint32_t kSkinBlock = 16;
// Output index of a padding lane (never written).
constexpr uint32_t kSkinPaddingLane = 0xFFFFFFFFu;
constexpr uint32_t kDefaultInfluenceLimit = 4;

// Per block, kSkinBlock lanes of each attribute: x, y, z of the bind position, then of the
// bind normal (zero without normals).
constexpr uint32_t kSkinBlockAttributeFloats = 6 * kSkinBlock;

// Vertices with exactly `influences` influences, blocks [first_block, first_block + block_count).
struct SkinningGroup {
    uint32_t influences = 0;
    uint32_t first_block = 0;
    uint32_t block_count = 0;
    uint32_t vertex_count = 0;
    // Offset (in elements) of this group's first block in joints() and weights(): per block,
    // `influences` rows of kSkinBlock lanes (slot-major).
    size_t influence_offset = 0;
};

struct SkinningStreamOptions {
    uint32_t influence_limit = kDefaultInfluenceLimit;  // K in 1..kMaxInfluences
    // Optional joint merge from the skeleton LoD layer: joint_remap[j] is the joint whose
    // matrix j shares (remap[j] == j when kept). Influences on joints that map to the
    // same kept joint are merged, so a vertex may drop to fewer influences.
    const uint32_t* joint_remap = nullptr;
    uint32_t joint_remap_size = 0;  // must equal the skeleton's joint count when joint_remap is set
    // Optional: only these mesh vertices (each at most once) enter the stream, e.g. the
    // vertices one LoD level uses out of the build's vertex buffer. Original-order output
    // still goes to output[v] for mesh vertex v; vertexCount() is then the subset's size.
    const uint32_t* vertex_subset = nullptr;
    uint32_t vertex_subset_count = 0;
};

// Which index the kernels write lane output to.
enum class SkinOutputOrder : uint32_t {
    Original = 0,  // output[v] for the mesh's vertex v (host vertex buffers as they are)
    Grouped = 1,   // output[g] in grouped order; groupedToOriginal()[g] is the mesh vertex
};

class SkinningStream {
public:
    explicit SkinningStream(MemoryResource* r = std::pmr::get_default_resource());

    // Builds the stream from `mesh` whose influences index `joint_count` joints. Keeps
    // the K largest influences of every vertex (after the merge), renormalized to sum 1
    // when some were dropped. On failure logs a message naming `context` and leaves
    // the stream empty.
    Result build(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                 const char* context, const Logger& log);
    void clear() noexcept;

    uint32_t vertexCount() const noexcept { return vertex_count_; }
    uint32_t blockCount() const noexcept { return static_cast<uint32_t>(lane_target_[0].size() / kSkinBlock); }
    uint32_t laneCount() const noexcept { return blockCount() * kSkinBlock; }
    uint32_t influenceLimit() const noexcept { return influence_limit_; }
    // Palette entries the kernels read: every joint index in the stream is below this.
    uint32_t jointCount() const noexcept { return joint_count_; }
    bool hasNormals() const noexcept { return has_normals_; }

    // Groups in increasing influence count; groups with no vertex are left out.
    const SkinningGroup* groups() const noexcept { return groups_; }
    uint32_t groupCount() const noexcept { return group_count_; }

    const float* attributes() const noexcept { return attributes_.data(); }  // kSkinBlockAttributeFloats per block
    const uint16_t* joints() const noexcept { return joints_.data(); }
    const float* weights() const noexcept { return weights_.data(); }
    // Output index of every lane (kSkinPaddingLane for padding) for the given order.
    const uint32_t* laneTargets(SkinOutputOrder order) const noexcept {
        return lane_target_[order == SkinOutputOrder::Grouped ? 1 : 0].data();
    }
    // Mesh vertex of each grouped-order output index (vertexCount() entries).
    const uint32_t* groupedToOriginal() const noexcept { return grouped_to_original_.data(); }
    // Bytes the kernels read per call (for throughput figures).
    size_t streamBytes() const noexcept;

private:
    uint32_t vertex_count_ = 0;
    uint32_t influence_limit_ = 0;
    uint32_t joint_count_ = 0;
    bool has_normals_ = false;
    SkinningGroup groups_[kMaxInfluences];
    uint32_t group_count_ = 0;
    Array<float> attributes_;
    Array<uint16_t> joints_;
    Array<float> weights_;
    Array<uint32_t> lane_target_[2];  // [0] original order, [1] grouped order
    Array<uint32_t> grouped_to_original_;
};

}  // namespace mlod
