#include "mlod/simd/skinning_stream.hpp"

#include "simd/simd.hpp"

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
// an indexed output, and starting a span (its dispatch and loop exit mispredict: 96 was
// measured, docs/skinning.md). Only the cut depends on it, never a result.
constexpr uint64_t kVertexCost = 6;
constexpr uint64_t kIndexedCost = 2;
constexpr uint64_t kSpanCost = 96;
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

// ---- compact stream quantization (decoded by simd.hpp decodeCompact) ----

// The kernels' octahedral decode (before its normalization), for the encoder's search.
Vec3 octDecode(int16_t qu, int16_t qv) {
    float x = std::max(-1.0f, static_cast<float>(qu) / kCompactNormalSteps);
    float y = std::max(-1.0f, static_cast<float>(qv) / kCompactNormalSteps);
    const float z = 1.0f - std::fabs(x) - std::fabs(y);
    const float t = z < 0.0f ? -z : 0.0f;
    x += x >= 0.0f ? -t : t;
    y += y >= 0.0f ? -t : t;
    return Vec3(x, y, z);
}

// Unit normal -> octahedral int16 pair: the rounded projection, then the best of its 2x2
// grid neighbours by decoded angle (ties: the first tried, so the result is deterministic).
void octEncode(Vec3 n, int16_t& qu, int16_t& qv) {
    const float len = glm::length(n);
    n = len > 0.0f && isFinite(len) ? n / len : Vec3(0.0f, 0.0f, 1.0f);  // no normal: any unit value
    const float l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    float u = n.x / l1, v = n.y / l1;
    if (n.z < 0.0f) {
        const float fu = (1.0f - std::fabs(v)) * (u >= 0.0f ? 1.0f : -1.0f);
        const float fv = (1.0f - std::fabs(u)) * (v >= 0.0f ? 1.0f : -1.0f);
        u = fu, v = fv;
    }
    const float bu = std::floor(u * kCompactNormalSteps), bv = std::floor(v * kCompactNormalSteps);
    double best = -2.0;
    for (int du = 0; du < 2; ++du)
        for (int dv = 0; dv < 2; ++dv) {
            const int16_t cu = static_cast<int16_t>(std::clamp(bu + du, -kCompactNormalSteps, kCompactNormalSteps));
            const int16_t cv = static_cast<int16_t>(std::clamp(bv + dv, -kCompactNormalSteps, kCompactNormalSteps));
            const double d = glm::dot(glm::normalize(glm::dvec3(octDecode(cu, cv))), glm::dvec3(n));
            if (d > best) best = d, qu = cu, qv = cv;
        }
}

// C weights (summing to 1) -> uint8 summing to 255 exactly: floors, then the largest
// remainders get the missing steps (ties: the lower slot).
void quantizeWeights(const float* w, uint32_t c, uint8_t* out) {
    uint32_t sum = 0;
    float rest[kMaxInfluences];
    for (uint32_t s = 0; s < c; ++s) {
        const float x = std::clamp(w[s], 0.0f, 1.0f) * kCompactWeightSteps;
        out[s] = static_cast<uint8_t>(std::floor(x));
        rest[s] = x - std::floor(x);
        sum += out[s];
    }
    while (sum < 255) {
        uint32_t best = 0;
        for (uint32_t s = 1; s < c; ++s)
            if (rest[s] > rest[best]) best = s;
        ++out[best];
        rest[best] = -1.0f;
        ++sum;
    }
    for (uint32_t s = 0; sum > 255; s = (s + 1) % c)  // only if float sums overshoot
        if (out[s] > 0) --out[s], --sum;
}

// Replaces the float attributes and weights with their compact forms.
void compactify(const Array<float>& attributes, const Array<float>& weights, const Array<SkinningSpan>& spans,
                uint32_t n, float box[6], Array<uint16_t>& qa, Array<uint8_t>& qw) {
    Vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
    for (uint32_t i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], attributes[static_cast<size_t>(i) * kSkinAttributeFloats + a]);
            hi[a] = std::max(hi[a], attributes[static_cast<size_t>(i) * kSkinAttributeFloats + a]);
        }
    for (int a = 0; a < 3; ++a) {
        box[a] = lo[a];
        box[3 + a] = (hi[a] - lo[a]) / 65535.0f;
    }
    qa.assign(static_cast<size_t>(n) * kCompactAttributeShorts, 0);
    for (uint32_t i = 0; i < n; ++i) {
        const float* at = &attributes[static_cast<size_t>(i) * kSkinAttributeFloats];
        uint16_t* q = &qa[static_cast<size_t>(i) * kCompactAttributeShorts];
        for (int a = 0; a < 3; ++a) {
            // The nearest of the two grid values around the position, as the kernel decodes them.
            const float step = box[3 + a];
            const float f = step > 0.0f ? std::floor((at[a] - box[a]) / step) : 0.0f;
            const float q0 = std::clamp(f, 0.0f, 65535.0f), q1 = std::min(q0 + 1.0f, 65535.0f);
            const float e0 = std::fabs(box[a] + q0 * step - at[a]), e1 = std::fabs(box[a] + q1 * step - at[a]);
            q[a] = static_cast<uint16_t>(e1 < e0 ? q1 : q0);
        }
        int16_t u = 0, v = 0;
        octEncode(Vec3(at[3], at[4], at[5]), u, v);
        q[3] = static_cast<uint16_t>(u);
        q[4] = static_cast<uint16_t>(v);
    }
    qw.assign(weights.size(), 0);
    for (const SkinningSpan& sp : spans)
        if (sp.influences > 1)
            for (uint32_t i = 0; i < sp.vertex_count; ++i) {
                const size_t o = sp.weight_offset + static_cast<size_t>(i) * sp.influences;
                quantizeWeights(&weights[o], sp.influences, &qw[o]);
            }
}

}  // namespace

SkinningStream::SkinningStream(MemoryResource* r)
    : spans_(r), attributes_(r), joints_(r), weights_(r), output_indices_(r), grouped_to_original_(r),
      compact_attributes_(r), compact_weights_(r) {}

void SkinningStream::clear() noexcept {
    vertex_count_ = influence_limit_ = joint_count_ = 0;
    has_normals_ = compact_ = false;
    for (float& d : decode_box_) d = 0.0f;
    compact_attributes_.clear();
    compact_weights_.clear();
    spans_.clear();
    attributes_.clear();
    joints_.clear();
    weights_.clear();
    output_indices_.clear();
    grouped_to_original_.clear();
}

size_t SkinningStream::streamBytes() const noexcept {
    return attributes_.size() * sizeof(float) + joints_.size() * sizeof(uint16_t) + weights_.size() * sizeof(float) +
           output_indices_.size() * sizeof(uint32_t) + spans_.size() * sizeof(SkinningSpan) +
           compact_attributes_.size() * sizeof(uint16_t) + compact_weights_.size();
}

Result SkinningStream::build(const SkinnedMesh& mesh, uint32_t joint_count, const SkinningStreamOptions& options,
                             const char* context, const Logger& log) {
    clear();
    if (!context) context = "mesh";
    const Result checked = checkInputs(mesh, joint_count, options, context, log);
    if (!ok(checked)) return checked;

    // Stream order: the mesh vertices (or the subset) ascending, so original-order
    // outputs of neighbours are neighbours (or, with influence_order, grouped by count below).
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

    if (options.influence_order) {
        // By count, then mesh order (stable). Where the kernels hold a run's joints in
        // registers (positions only, one or two influences: skin_x86.hpp PairVertex), a
        // count's vertices are first sorted by their joints (largest weight first), so the
        // vertices that share them are one run; elsewhere the sort would only scatter the
        // outputs. A mesh whose joints own contiguous vertex ranges keeps contiguous spans.
        const bool by_joints = !mesh.hasNormals();
        Array<uint32_t> order(n, r), ids(n, r);
        for (uint32_t i = 0; i < n; ++i) order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
            if (counts[a] != counts[b]) return counts[a] < counts[b];
            if (!by_joints || counts[a] > simd::kHeldJointInfluences) return false;
            const Influence* ia = &kept[static_cast<size_t>(a) * kMaxInfluences];
            const Influence* ib = &kept[static_cast<size_t>(b) * kMaxInfluences];
            for (uint32_t s = 0; s < counts[a]; ++s)
                if (ia[s].joint != ib[s].joint) return ia[s].joint < ib[s].joint;
            return false;
        });
        Array<uint8_t> sorted_counts(n, r);
        Array<Influence> sorted_kept(kept.size(), r);
        for (uint32_t i = 0; i < n; ++i) {
            const uint32_t o = order[i];
            ids[i] = grouped_to_original_[o];
            sorted_counts[i] = counts[o];
            std::copy_n(&kept[static_cast<size_t>(o) * kMaxInfluences], kMaxInfluences,
                        &sorted_kept[static_cast<size_t>(i) * kMaxInfluences]);
        }
        std::copy_n(ids.begin(), n, grouped_to_original_.begin());
        counts.swap(sorted_counts);
        kept.swap(sorted_kept);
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
    if (!has_normals_ && !options.compact) {
        // Positions only: 3 floats a vertex, not 6 with 3 zeros (12 bytes a vertex fewer to
        // read). In place: vertex i moves down from 6 i to 3 i.
        for (uint32_t i = 0; i < n; ++i)
            for (uint32_t a = 0; a < kSkinPositionFloats; ++a)
                attributes_[static_cast<size_t>(i) * kSkinPositionFloats + a] =
                    attributes_[static_cast<size_t>(i) * kSkinAttributeFloats + a];
        attributes_.resize(static_cast<size_t>(n) * kSkinPositionFloats);
        attributes_.resize(attributes_.size() + kSkinAttributePadFloats, 0.0f);
        attributes_.shrink_to_fit();
    }
    if (options.compact) {
        compactify(attributes_, weights_, spans_, n, decode_box_, compact_attributes_, compact_weights_);
        attributes_.clear();
        attributes_.shrink_to_fit();
        weights_.clear();
        weights_.shrink_to_fit();
        compact_ = true;
    }
    vertex_count_ = n;
    influence_limit_ = k;
    joint_count_ = joint_count;
    return Result::Ok;
}

}  // namespace mlod
