// The skinning input, prepared once per mesh at build time for the CPU kernels: the
// streamed vertices in ascending mesh order, cut into spans of one influence count whose
// outputs are consecutive (or, where a level's subset leaves gaps, listed). Per vertex:
// bind position and normal (6 floats; 3, the position, in a mesh without normals), C joint indices (uint16), C weights (float; none
// when C == 1). No per-vertex padding and no per-vertex output index in contiguous spans.
// Immutable once built; shareable between characters and threads. docs/skinning.md.
#pragma once
#include <cstddef>
#include <cstdint>

#include "mlod/core/model.hpp"

namespace mlod {

constexpr uint32_t kDefaultInfluenceLimit = 4;
// Floats per streamed vertex in attributes(): px py pz nx ny nz, or px py pz in a stream
// without normals (SkinningStream::attributeFloats()).
constexpr uint32_t kSkinAttributeFloats = 6;
constexpr uint32_t kSkinPositionFloats = 3;
// attributes() holds this many zero floats after the last vertex: the 8-float kernels load
// a vertex's 6 floats as one 8-float register.
constexpr uint32_t kSkinAttributePadFloats = 2;

// Vertices [first_vertex, first_vertex + vertex_count) of the stream, all with
// `influences` slots (a vertex with fewer influences placed here gets slots of weight 0
// on its own first joint: the blend is unchanged, and a longer span costs less than a cut).
struct SkinningSpan {
    uint32_t influences = 0;    // C in 1..K
    uint32_t vertex_count = 0;
    uint32_t first_vertex = 0;  // stream index (= grouped-order output index) of the first vertex
    // Original-order output: when `indexed` is 0, vertex i of the span goes to
    // first_output + i; otherwise to outputIndices()[index_offset + i].
    uint32_t first_output = 0;
    uint32_t indexed = 0;
    size_t index_offset = 0;
    size_t joint_offset = 0;   // into joints(): vertex_count * influences, vertex-major
    size_t weight_offset = 0;  // into weights(): the same, or nothing when influences == 1 (weight 1)
};

struct SkinningStreamOptions {
    uint32_t influence_limit = kDefaultInfluenceLimit;  // K in 1..kMaxInfluences
    // Optional joint merge from the skeleton LoD layer: joint_remap[j] is the joint whose
    // matrix j shares (remap[j] == j when kept). Influences on joints that map to the
    // same kept joint are merged, so a vertex may drop to fewer influences.
    const uint32_t* joint_remap = nullptr;
    uint32_t joint_remap_size = 0;  // must equal the skeleton's joint count when joint_remap is set
    // Optional: only these mesh vertices (each at most once, any order) enter the stream,
    // e.g. the vertices one LoD level uses out of the build's vertex buffer. Original-order
    // output still goes to output[v] for mesh vertex v; vertexCount() is then the subset's size.
    const uint32_t* vertex_subset = nullptr;
    uint32_t vertex_subset_count = 0;
    // Optional compact input (fewer bytes for memory-bound crowds; docs/skinning.md "Compact
    // stream" states its error): per vertex the bind position as 3 x uint16 in the stream's
    // bind box, the bind normal octahedral in 2 x int16, and C uint8 weights summing to 255;
    // 10 + 2C + C bytes instead of 24 + 2C + 4C. The kernels decode it; outputs are floats.
    bool compact = false;
    // Optional stream order grouped by influence count (fewest first), as the yardstick's
    // layout: spans pad far fewer slots of weight 0 (the cut may still pad a small count
    // group into the next), and outputs are listed (4 bytes a vertex) where stream neighbours
    // are not mesh neighbours. Within a count, mesh order; but in a stream without normals
    // the one- and two-influence vertices are sorted by their joints first (largest weight
    // first, then mesh order), so the kernels can hold a run's matrices in registers.
    // Original-order output is the same values as the mesh-order stream's; Grouped output
    // and skinSelectedWith's bits follow the stream order (groupedToOriginal()). Off: stream
    // index = ascending mesh vertex (the crowd's streams rely on it). docs/skinning.md.
    bool influence_order = false;
};

// The compact stream's quantization (SkinningStream::decodeBox and the kernels' decode).
constexpr uint32_t kCompactAttributeShorts = 5;  // qx qy qz, octahedral u v (int16 bits)
constexpr float kCompactWeightSteps = 255.0f;   // weight = q / 255
constexpr float kCompactNormalSteps = 32767.0f; // octahedral coordinate = q / 32767

// Which index the kernels write vertex output to.
enum class SkinOutputOrder : uint32_t {
    Original = 0,  // output[v] for the mesh's vertex v (host vertex buffers as they are)
    Grouped = 1,   // output[g] in stream order; groupedToOriginal()[g] is the mesh vertex (dense for subsets)
};

class SkinningStream {
public:
    explicit SkinningStream(MemoryResource* r = std::pmr::get_default_resource());

    // Builds the stream from `mesh` whose influences index `joint_count` joints. Keeps
    // the K largest influences of every vertex (after the merge), renormalized to sum 1
    // when some were dropped; a vertex left with one influence gets weight 1 (rigid). On
    // failure logs a message naming `context` and leaves the stream empty.
    Result build(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                 const char* context, const Logger& log);
    void clear() noexcept;

    uint32_t vertexCount() const noexcept { return vertex_count_; }
    uint32_t influenceLimit() const noexcept { return influence_limit_; }
    // Palette entries the kernels read: every joint index in the stream is below this.
    uint32_t jointCount() const noexcept { return joint_count_; }
    bool hasNormals() const noexcept { return has_normals_; }
    // Built with SkinningStreamOptions::compact: attributes() and weights() are empty and
    // compactAttributes() / compactWeights() hold the vertices (same spans and offsets).
    bool compact() const noexcept { return compact_; }
    const uint16_t* compactAttributes() const noexcept { return compact_attributes_.data(); }
    const uint8_t* compactWeights() const noexcept { return compact_weights_.data(); }
    // Position = decodeBox()[0..2] + q * decodeBox()[3..5] (box minimum, then step per unit).
    const float* decodeBox() const noexcept { return decode_box_; }

    // Spans in stream order (ascending first_vertex, covering every vertex once).
    const SkinningSpan* spans() const noexcept { return spans_.data(); }
    uint32_t spanCount() const noexcept { return static_cast<uint32_t>(spans_.size()); }

    // attributeFloats() per vertex, then kSkinAttributePadFloats zeros.
    const float* attributes() const noexcept { return attributes_.data(); }
    // kSkinAttributeFloats with normals, kSkinPositionFloats without (no 12 bytes of zeros).
    uint32_t attributeFloats() const noexcept { return has_normals_ ? kSkinAttributeFloats : kSkinPositionFloats; }
    const uint16_t* joints() const noexcept { return joints_.data(); }
    const float* weights() const noexcept { return weights_.data(); }
    const uint32_t* outputIndices() const noexcept { return output_indices_.data(); }  // of indexed spans
    // Mesh vertex of each stream (grouped-order output) index (vertexCount() entries).
    const uint32_t* groupedToOriginal() const noexcept { return grouped_to_original_.data(); }
    // Influence slots the kernels blend (padding slots included) and the mesh's own count.
    size_t slotCount() const noexcept { return joints_.size(); }
    // Bytes the kernels read per call (attributes, joints, weights, span table, output
    // indices; not the palette): the figure docs/skinning.md divides by vertexCount().
    size_t streamBytes() const noexcept;

private:
    friend struct CacheAccess;  // the type cache file (sdk/src/offline/cache_fields.hpp)
    uint32_t vertex_count_ = 0;
    uint32_t influence_limit_ = 0;
    uint32_t joint_count_ = 0;
    bool has_normals_ = false;
    bool compact_ = false;
    float decode_box_[6] = {};
    Array<SkinningSpan> spans_;
    Array<float> attributes_;
    Array<uint16_t> joints_;
    Array<float> weights_;
    Array<uint32_t> output_indices_;
    Array<uint32_t> grouped_to_original_;
    Array<uint16_t> compact_attributes_;
    Array<uint8_t> compact_weights_;
};

}  // namespace mlod
