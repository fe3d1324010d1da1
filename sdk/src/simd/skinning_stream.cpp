#include "mlod/simd/skinning_stream.hpp"

#include <algorithm>
#include <cmath>

namespace mlod {

namespace {

struct Influence {
    uint32_t joint;
    float weight;
};

// The kept influences of one vertex, largest first (ties: lower joint first, so the
// result does not depend on slot order); returns how many (0 when the vertex has none).
uint32_t keptInfluences(const SkinnedMesh& mesh, uint32_t v, const SkinningStreamOptions& options,
                        Influence* out) {
    uint32_t count = 0;
    const size_t base = static_cast<size_t>(v) * kMaxInfluences;
    for (uint32_t s = 0; s < kMaxInfluences; ++s) {
        const float w = mesh.weights[base + s];
        if (!(w > 0.0f)) continue;
        uint32_t j = mesh.joints[base + s];
        if (options.joint_remap) j = options.joint_remap[j];
        uint32_t i = 0;
        while (i < count && out[i].joint != j) ++i;
        if (i == count) out[count++] = Influence{j, w};
        else out[i].weight += w;
    }
    std::sort(out, out + count, [](const Influence& a, const Influence& b) {
        return a.weight != b.weight ? a.weight > b.weight : a.joint < b.joint;
    });
    if (count > options.influence_limit) {
        count = options.influence_limit;
        float sum = 0.0f;
        for (uint32_t i = 0; i < count; ++i) sum += out[i].weight;
        for (uint32_t i = 0; i < count; ++i) out[i].weight /= sum;
    }
    return count;
}

Result checkInputs(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                   const char* context, const Logger& log) {
    const uint32_t n = mesh.vertexCount();
    if (n == 0) return fail(log, Result::InvalidArgument, "%s: skinning stream: the mesh has no vertices", context);
    // Output indices must stay clear of kSkinPaddingLane for the kernels' run test.
    if (n > (1u << 31))
        return fail(log, Result::InvalidArgument, "%s: skinning stream: %u vertices (at most 2^31)", context, n);
    if (joint_count == 0 || joint_count > 65536)
        return fail(log, Result::InvalidArgument, "%s: skinning stream: joint count %u outside 1..65536", context,
                    joint_count);
    if (options.influence_limit < 1 || options.influence_limit > kMaxInfluences)
        return fail(log, Result::InvalidArgument, "%s: skinning stream: influence limit %u outside 1..%u", context,
                    options.influence_limit, kMaxInfluences);
    const size_t slots = static_cast<size_t>(n) * kMaxInfluences;
    if (mesh.joints.size() != slots || mesh.weights.size() != slots)
        return fail(log, Result::InvalidArgument, "%s: skinning stream: influence arrays hold %zu/%zu slots, expected %zu",
                    context, mesh.joints.size(), mesh.weights.size(), slots);
    if (mesh.hasNormals() && mesh.normals.size() != n)
        return fail(log, Result::InvalidArgument, "%s: skinning stream: %zu normals for %u vertices", context,
                    mesh.normals.size(), n);
    for (size_t i = 0; i < slots; ++i) {
        if (mesh.joints[i] >= joint_count)
            return fail(log, Result::InvalidArgument, "%s: skinning stream: vertex %zu uses joint %u of %u", context,
                        i / kMaxInfluences, mesh.joints[i], joint_count);
        if (!isFinite(mesh.weights[i]) || mesh.weights[i] < 0.0f)
            return fail(log, Result::InvalidArgument, "%s: skinning stream: vertex %zu has weight %g", context,
                        i / kMaxInfluences, static_cast<double>(mesh.weights[i]));
    }
    if (options.joint_remap) {
        if (options.joint_remap_size != joint_count)
            return fail(log, Result::InvalidArgument, "%s: skinning stream: joint remap has %u entries for %u joints",
                        context, options.joint_remap_size, joint_count);
        for (uint32_t j = 0; j < joint_count; ++j)
            if (options.joint_remap[j] >= joint_count)
                return fail(log, Result::InvalidArgument, "%s: skinning stream: joint remap sends joint %u to %u of %u",
                            context, j, options.joint_remap[j], joint_count);
    }
    if (options.vertex_subset) {
        if (options.vertex_subset_count == 0)
            return fail(log, Result::InvalidArgument, "%s: skinning stream: the vertex subset is empty", context);
        Array<uint8_t> seen(n, 0, mesh.positions.get_allocator().resource());
        for (uint32_t i = 0; i < options.vertex_subset_count; ++i) {
            const uint32_t v = options.vertex_subset[i];
            if (v >= n || seen[v])
                return fail(log, Result::InvalidArgument, "%s: skinning stream: subset entry %u (vertex %u) is %s", context,
                            i, v, v >= n ? "out of range" : "repeated");
            seen[v] = 1;
        }
    }
    return Result::Ok;
}

}  // namespace

SkinningStream::SkinningStream(MemoryResource* r)
    : attributes_(r), joints_(r), weights_(r), lane_target_{Array<uint32_t>(r), Array<uint32_t>(r)},
      grouped_to_original_(r) {}

void SkinningStream::clear() noexcept {
    vertex_count_ = influence_limit_ = joint_count_ = group_count_ = 0;
    has_normals_ = false;
    for (SkinningGroup& g : groups_) g = SkinningGroup{};
    attributes_.clear();
    joints_.clear();
    weights_.clear();
    lane_target_[0].clear();
    lane_target_[1].clear();
    grouped_to_original_.clear();
}

size_t SkinningStream::streamBytes() const noexcept {
    return attributes_.size() * sizeof(float) + joints_.size() * sizeof(uint16_t) + weights_.size() * sizeof(float) +
           lane_target_[0].size() * sizeof(uint32_t);
}

Result SkinningStream::build(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                             const char* context, const Logger& log) {
    clear();
    if (!context) context = "mesh";
    const Result checked = checkInputs(mesh, joint_count, options, context, log);
    if (!ok(checked)) return checked;

    // Lane inputs: every mesh vertex, or the subset; vertexAt(i) is the mesh vertex of input i.
    const uint32_t n = options.vertex_subset ? options.vertex_subset_count : mesh.vertexCount();
    const auto vertexAt = [&](uint32_t i) { return options.vertex_subset ? options.vertex_subset[i] : i; };
    const uint32_t k = options.influence_limit;
    MemoryResource* r = attributes_.get_allocator().resource();
    Array<Influence> kept(static_cast<size_t>(n) * kMaxInfluences, r);
    Array<uint8_t> counts(n, r);
    uint32_t per_count[kMaxInfluences + 1] = {};
    for (uint32_t i = 0; i < n; ++i) {
        counts[i] = static_cast<uint8_t>(
            keptInfluences(mesh, vertexAt(i), options, &kept[static_cast<size_t>(i) * kMaxInfluences]));
        if (counts[i] == 0)
            return fail(log, Result::InvalidArgument, "%s: skinning stream: vertex %u has no influence", context,
                        vertexAt(i));
        ++per_count[counts[i]];
    }

    // Group layout: influence counts ascending, each padded to whole blocks.
    uint32_t blocks = 0;
    size_t influence_elements = 0;
    for (uint32_t c = 1; c <= k; ++c) {
        if (per_count[c] == 0) continue;
        SkinningGroup& g = groups_[group_count_++];
        g.influences = c;
        g.vertex_count = per_count[c];
        g.first_block = blocks;
        g.block_count = (per_count[c] + kSkinBlock - 1) / kSkinBlock;
        g.influence_offset = influence_elements;
        blocks += g.block_count;
        influence_elements += static_cast<size_t>(g.block_count) * c * kSkinBlock;
    }
    const size_t lanes = static_cast<size_t>(blocks) * kSkinBlock;
    attributes_.assign(static_cast<size_t>(blocks) * kSkinBlockAttributeFloats, 0.0f);
    joints_.assign(influence_elements, 0);
    weights_.assign(influence_elements, 0.0f);
    lane_target_[0].assign(lanes, kSkinPaddingLane);
    lane_target_[1].assign(lanes, kSkinPaddingLane);
    grouped_to_original_.assign(n, 0);

    has_normals_ = mesh.hasNormals();
    uint32_t grouped = 0;
    for (uint32_t gi = 0; gi < group_count_; ++gi) {
        const SkinningGroup& g = groups_[gi];
        uint32_t lane_in_group = 0;
        for (uint32_t i = 0; i < n; ++i) {
            if (counts[i] != g.influences) continue;
            const uint32_t v = vertexAt(i);
            const uint32_t block = g.first_block + lane_in_group / kSkinBlock;
            const uint32_t lane = lane_in_group % kSkinBlock;
            float* attr = &attributes_[static_cast<size_t>(block) * kSkinBlockAttributeFloats];
            for (uint32_t a = 0; a < 3; ++a) {
                attr[a * kSkinBlock + lane] = mesh.positions[v][static_cast<int>(a)];
                if (has_normals_) attr[(3 + a) * kSkinBlock + lane] = mesh.normals[v][static_cast<int>(a)];
            }
            const size_t infl = g.influence_offset +
                                static_cast<size_t>(lane_in_group / kSkinBlock) * g.influences * kSkinBlock;
            const Influence* in = &kept[static_cast<size_t>(i) * kMaxInfluences];
            for (uint32_t s = 0; s < g.influences; ++s) {
                joints_[infl + s * kSkinBlock + lane] = static_cast<uint16_t>(in[s].joint);
                weights_[infl + s * kSkinBlock + lane] = in[s].weight;
            }
            const size_t lane_index = static_cast<size_t>(block) * kSkinBlock + lane;
            lane_target_[0][lane_index] = v;
            lane_target_[1][lane_index] = grouped;
            grouped_to_original_[grouped] = v;
            ++grouped;
            ++lane_in_group;
        }
    }
    vertex_count_ = n;
    influence_limit_ = k;
    joint_count_ = joint_count;
    return Result::Ok;
}

}  // namespace mlod
