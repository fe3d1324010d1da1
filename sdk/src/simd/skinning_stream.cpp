#include "mlod/simd/skinning_stream.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
    if (count == 1) out[0].weight = 1.0f;  // rigid: the kernels copy the joint's matrix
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

// The span cut's cost model, in rough cycles of the vertex-at-a-time kernels: a vertex's
// transform and stores, each blended influence (a one-influence vertex copies its matrix),
// an indexed output, and starting a span. Only the cut depends on it, never a result.
constexpr uint64_t kVertexCost = 6;
constexpr uint64_t kIndexedCost = 2;
constexpr uint64_t kSpanCost = 16;
constexpr uint64_t influenceCost(uint32_t c) { return c == 1 ? 1 : 2 * static_cast<uint64_t>(c); }

// The cheapest cut of the vertex sequence into spans (a shortest path over states
// (C, indexed) per vertex; ties keep the lower state, so the cut is deterministic).
// ids: mesh vertex per stream index (ascending); counts: its influence count.
// Writes the state of every vertex (C - 1) * 2 + indexed and whether it starts a span.
void cutSpans(const uint32_t* ids, const uint8_t* counts, uint32_t n, uint32_t k, MemoryResource* r,
              Array<uint8_t>& state, Array<uint8_t>& starts) {
    const uint32_t states = 2 * k;
    constexpr uint64_t kInf = std::numeric_limits<uint64_t>::max() / 4;
    Array<uint64_t> cost(states, kInf, r), next(states, kInf, r);
    Array<uint8_t> back(static_cast<size_t>(n) * states, 0, r);  // previous state | 0x80 when a span starts
    auto stepCost = [](uint32_t s) { return kVertexCost + influenceCost(s / 2 + 1) + (s % 2) * kIndexedCost; };
    for (uint32_t s = 0; s < states; ++s)
        if (s / 2 + 1 >= counts[0]) {
            cost[s] = kSpanCost + stepCost(s);
            back[s] = 0x80;
        }
    for (uint32_t i = 1; i < n; ++i) {
        uint32_t best = 0;
        for (uint32_t s = 1; s < states; ++s)
            if (cost[s] < cost[best]) best = s;
        const bool adjacent = ids[i] == ids[i - 1] + 1;
        for (uint32_t s = 0; s < states; ++s) {
            next[s] = kInf;
            if (s / 2 + 1 < counts[i]) continue;
            const uint64_t stay = (s % 2 == 1 || adjacent) ? cost[s] : kInf;
            const uint64_t cut = cost[best] + kSpanCost;
            next[s] = std::min(stay, cut) + stepCost(s);
            back[static_cast<size_t>(i) * states + s] = stay <= cut ? static_cast<uint8_t>(s) : static_cast<uint8_t>(best | 0x80);
        }
        std::swap(cost, next);
    }
    uint32_t s = 0;
    for (uint32_t t = 1; t < states; ++t)
        if (cost[t] < cost[s]) s = t;
    state.assign(n, 0);
    starts.assign(n, 0);
    for (uint32_t i = n; i-- > 0;) {
        state[i] = static_cast<uint8_t>(s);
        const uint8_t b = back[static_cast<size_t>(i) * states + s];
        starts[i] = (b & 0x80) ? 1 : 0;
        s = b & 0x7F;
    }
}

}  // namespace

SkinningStream::SkinningStream(MemoryResource* r)
    : spans_(r), attributes_(r), joints_(r), weights_(r), output_indices_(r), grouped_to_original_(r) {}

void SkinningStream::clear() noexcept {
    vertex_count_ = influence_limit_ = joint_count_ = 0;
    has_normals_ = false;
    spans_.clear();
    attributes_.clear();
    joints_.clear();
    weights_.clear();
    output_indices_.clear();
    grouped_to_original_.clear();
}

size_t SkinningStream::streamBytes() const noexcept {
    return attributes_.size() * sizeof(float) + joints_.size() * sizeof(uint16_t) + weights_.size() * sizeof(float) +
           output_indices_.size() * sizeof(uint32_t) + spans_.size() * sizeof(SkinningSpan);
}

Result SkinningStream::build(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                             const char* context, const Logger& log) {
    clear();
    if (!context) context = "mesh";
    const Result checked = checkInputs(mesh, joint_count, options, context, log);
    if (!ok(checked)) return checked;

    // Stream order: the mesh vertices (or the subset) ascending, so original-order
    // outputs of neighbours are neighbours.
    const uint32_t n = options.vertex_subset ? options.vertex_subset_count : mesh.vertexCount();
    const uint32_t k = options.influence_limit;
    MemoryResource* r = attributes_.get_allocator().resource();
    grouped_to_original_.resize(n);
    for (uint32_t i = 0; i < n; ++i) grouped_to_original_[i] = options.vertex_subset ? options.vertex_subset[i] : i;
    if (options.vertex_subset) std::sort(grouped_to_original_.begin(), grouped_to_original_.end());
    Array<Influence> kept(static_cast<size_t>(n) * kMaxInfluences, r);
    Array<uint8_t> counts(n, r);
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t v = grouped_to_original_[i];
        counts[i] = static_cast<uint8_t>(keptInfluences(mesh, v, options, &kept[static_cast<size_t>(i) * kMaxInfluences]));
        if (counts[i] == 0) {
            clear();
            return fail(log, Result::InvalidArgument, "%s: skinning stream: vertex %u has no influence", context, v);
        }
    }

    Array<uint8_t> state(r), starts(r);
    cutSpans(grouped_to_original_.data(), counts.data(), n, k, r, state, starts);
    size_t joint_total = 0, weight_total = 0, index_total = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t c = state[i] / 2u + 1u;
        joint_total += c;
        weight_total += c > 1 ? c : 0;
        index_total += state[i] % 2u;
        if (starts[i]) spans_.push_back(SkinningSpan{});
    }
    attributes_.assign(static_cast<size_t>(n) * kSkinAttributeFloats + kSkinAttributePadFloats, 0.0f);
    joints_.resize(joint_total);
    weights_.resize(weight_total);
    output_indices_.resize(index_total);

    has_normals_ = mesh.hasNormals();
    size_t jo = 0, wo = 0, io = 0;
    uint32_t span = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t v = grouped_to_original_[i];
        const uint32_t c = state[i] / 2u + 1u;
        if (starts[i]) {
            SkinningSpan& sp = spans_[span++];
            sp.influences = c;
            sp.first_vertex = i;
            sp.first_output = v;
            sp.indexed = state[i] % 2u;
            sp.index_offset = io;
            sp.joint_offset = jo;
            sp.weight_offset = wo;
        }
        ++spans_[span - 1].vertex_count;
        float* attr = &attributes_[static_cast<size_t>(i) * kSkinAttributeFloats];
        for (int a = 0; a < 3; ++a) {
            attr[a] = mesh.positions[v][a];
            if (has_normals_) attr[3 + a] = mesh.normals[v][a];
        }
        // Slots past the vertex's own count: weight 0 on its first joint (a line already loaded).
        const Influence* in = &kept[static_cast<size_t>(i) * kMaxInfluences];
        for (uint32_t s = 0; s < c; ++s) {
            joints_[jo + s] = static_cast<uint16_t>(in[s < counts[i] ? s : 0].joint);
            if (c > 1) weights_[wo + s] = s < counts[i] ? in[s].weight : 0.0f;
        }
        jo += c;
        if (c > 1) wo += c;
        if (state[i] % 2u) output_indices_[io++] = v;
    }
    vertex_count_ = n;
    influence_limit_ = k;
    joint_count_ = joint_count;
    return Result::Ok;
}

}  // namespace mlod
