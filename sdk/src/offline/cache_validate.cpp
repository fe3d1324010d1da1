// Checks of a character type read from a cache file: the file is untrusted, so everything
// the run time and the queries index with is checked here (sizes agree, indices in range,
// parents before children so trees stay trees, record dependencies in build order, chains
// that end), plus the input limits. Runs once after reading, O(size of the type).
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "mlod/runtime/lod_control.hpp"
#include "offline/cache_fields.hpp"

namespace mlod {
namespace {

// The first problem found, logged as "<file>: cache file: <what>".
class Check {
public:
    Check(const char* context, const Logger& log) : context_(context), log_(log) {}
    Result result() const noexcept { return result_; }
    bool bad(Result code, const char* format, ...) noexcept {
        if (result_ != Result::Ok) return false;
        char what[256];
        va_list args;
        va_start(args, format);
        std::vsnprintf(what, sizeof what, format, args);
        va_end(args);
        result_ = fail(log_, code, "%s: cache file: %s", context_, what);
        return false;
    }
    bool size(size_t got, size_t want, const char* what) noexcept {
        return got == want || bad(Result::InvalidData, "%s has %zu entries, expected %zu", what, got, want);
    }
    template <class T>
    bool below(const Array<T>& a, uint64_t bound, const char* what) noexcept {
        for (size_t i = 0; i < a.size(); ++i)
            if (!(static_cast<uint64_t>(a[i]) < bound))
                return bad(Result::InvalidData, "%s[%zu] = %llu is not below %llu", what, i,
                           static_cast<unsigned long long>(a[i]), static_cast<unsigned long long>(bound));
        return true;
    }
    bool finite(const float* p, size_t n, const char* what) noexcept {
        for (size_t i = 0; i < n; ++i)
            if (!std::isfinite(p[i])) return bad(Result::InvalidData, "%s holds a non-finite value at float %zu", what, i);
        return true;
    }
    bool range(uint64_t first, uint64_t count, uint64_t size, const char* what, size_t index) noexcept {
        return first + count <= size ||
               bad(Result::InvalidData, "%s %zu: range [%llu, +%llu) past %llu", what, index,
                   static_cast<unsigned long long>(first), static_cast<unsigned long long>(count),
                   static_cast<unsigned long long>(size));
    }
    bool limit(uint64_t value, uint64_t max, const char* what, const char* field) noexcept {
        return value <= max || bad(Result::LimitExceeded, "%llu %s, more than the limit of %llu (limits.%s)",
                                   static_cast<unsigned long long>(value), what, static_cast<unsigned long long>(max),
                                   field);
    }

private:
    const char* context_;
    const Logger& log_;
    Result result_ = Result::Ok;
};

template <class T>
const float* floats(const Array<T>& a) {
    return reinterpret_cast<const float*>(a.data());
}
template <class T>
size_t floatCount(const Array<T>& a) {
    return a.size() * sizeof(T) / sizeof(float);
}

bool checkSkeleton(Check& c, const Skeleton& s, const InputLimits& limits) {
    const uint32_t n = s.jointCount();
    if (n < 1) return c.bad(Result::InvalidData, "the skeleton has no joint");
    if (!c.limit(n, std::min<uint32_t>(limits.max_joints, 65535u), "joints", "max_joints")) return false;
    if (!c.size(s.names.size(), n, "skeleton names") || !c.size(s.bind_local.size(), n, "skeleton bind_local") ||
        !c.size(s.inverse_bind.size(), n, "skeleton inverse_bind") ||
        !c.size(s.rotation_range.size(), n, "skeleton rotation_range"))
        return false;
    for (uint32_t j = 0; j < n; ++j)
        if (s.parents[j] != kNoParent && !(s.parents[j] >= 0 && static_cast<uint32_t>(s.parents[j]) < j))
            return c.bad(Result::InvalidData, "joint %u has parent %d (parents come first)", j, s.parents[j]);
    if (!c.limit(chainDepth(s.parents.data(), n), limits.max_chain_depth, "joints deep", "max_chain_depth")) return false;
    return c.finite(floats(s.bind_local), floatCount(s.bind_local), "skeleton bind_local") &&
           c.finite(floats(s.inverse_bind), floatCount(s.inverse_bind), "skeleton inverse_bind");
}

bool checkMesh(Check& c, const MeshLod& m, uint32_t joints, const InputLimits& limits) {
    const SkinnedMesh& v = m.vertices;
    const size_t n = v.positions.size();
    if (n < 1) return c.bad(Result::InvalidData, "the mesh has no vertex");
    if (!c.limit(m.source_vertex_count, limits.max_vertices, "source vertices", "max_vertices") ||
        !c.limit(n, 4ull * limits.max_vertices, "vertices (source and new)", "max_vertices") ||
        !c.limit(m.source_triangle_count, limits.max_triangles, "source triangles", "max_triangles"))
        return false;
    if ((!v.normals.empty() && !c.size(v.normals.size(), n, "mesh normals")) ||
        (!v.uv0.empty() && !c.size(v.uv0.size(), n, "mesh uv0")) ||
        !c.size(v.joints.size(), n * kMaxInfluences, "mesh joints") ||
        !c.size(v.weights.size(), n * kMaxInfluences, "mesh weights") || !c.below(v.joints, joints, "mesh joints") ||
        !c.below(v.indices, n, "mesh indices") || !c.size(m.welded_of_vertex.size(), n, "mesh welded_of_vertex"))
        return false;
    if (v.max_influences > kMaxInfluences) return c.bad(Result::InvalidData, "max_influences %u", v.max_influences);
    if (!c.finite(floats(v.positions), floatCount(v.positions), "mesh positions") ||
        !c.finite(floats(v.normals), floatCount(v.normals), "mesh normals") ||
        !c.finite(floats(v.uv0), floatCount(v.uv0), "mesh uv0") || !c.finite(v.weights.data(), v.weights.size(), "mesh weights"))
        return false;
    if (m.triangles.size() % 3 != 0) return c.bad(Result::InvalidData, "mesh triangles: %zu ids", m.triangles.size());
    const size_t t = m.triangles.size() / 3;
    if (!c.below(m.triangles, n, "mesh triangles") || !c.size(m.triangle_material.size(), t, "mesh triangle_material") ||
        !c.below(m.triangle_material, m.materials.empty() ? 1 : m.materials.size(), "mesh triangle_material"))
        return false;
    if (m.source_vertex_count > n || m.source_triangle_count > t || m.source_triangle_count < 1)
        return c.bad(Result::InvalidData, "source counts %u vertices, %u triangles of %zu, %zu", m.source_vertex_count,
                     m.source_triangle_count, n, t);
    for (size_t i = 0; i < m.materials.size(); ++i)
        if (!c.range(m.materials[i].first_triangle, m.materials[i].triangle_count, m.source_triangle_count,
                     "material range", i))
            return false;
    const size_t r = m.records.size();
    if (!c.size(m.bounds.size(), r, "mesh bounds") || !c.size(m.triangles_at_level.size(), r + 1, "triangles_at_level") ||
        !c.below(m.triangles_at_level, t + 1, "triangles_at_level") ||
        !c.below(m.removed_triangles, t, "removed_triangles"))
        return false;
    // Each triangle is added at most once (by the source or one record) and removed at most
    // once, after it exists; parents come before, children after (build order).
    Array<uint32_t> creator(t, kNoRecord, m.records.get_allocator());
    Array<uint8_t> removed(t, 0, m.records.get_allocator());
    for (size_t i = 0; i < r; ++i) {
        const CollapseRecord& rec = m.records[i];
        if (!c.range(rec.vertex_first, rec.vertex_count, n, "record vertices", i) ||
            !c.range(rec.removed_first, rec.removed_count, m.removed_triangles.size(), "record removed", i) ||
            !c.range(rec.added_first, rec.added_count, t, "record added", i) ||
            !c.range(rec.parents_first, rec.parents_count, m.dependencies.size(), "record parents", i) ||
            !c.range(rec.children_first, rec.children_count, m.dependencies.size(), "record children", i))
            return false;
        if (rec.vertex_count > 0 && rec.vertex_first < m.source_vertex_count)
            return c.bad(Result::InvalidData, "record %zu claims source vertex %u", i, rec.vertex_first);
        for (uint32_t k = 0; k < rec.added_count; ++k) {
            const uint32_t tri = rec.added_first + k;
            if (tri < m.source_triangle_count || creator[tri] != kNoRecord)
                return c.bad(Result::InvalidData, "record %zu adds triangle %u that exists already", i, tri);
            creator[tri] = static_cast<uint32_t>(i);
        }
        for (uint32_t k = 0; k < rec.removed_count; ++k) {
            const uint32_t tri = m.removed_triangles[rec.removed_first + k];
            if (removed[tri] || (tri >= m.source_triangle_count && !(creator[tri] < i)))
                return c.bad(Result::InvalidData, "record %zu removes triangle %u, which is gone or not made yet", i, tri);
            removed[tri] = 1;
        }
        for (uint32_t k = 0; k < rec.parents_count; ++k)
            if (!(m.dependencies[rec.parents_first + k] < i))
                return c.bad(Result::InvalidData, "record %zu has parent %u (parents come first)", i,
                             m.dependencies[rec.parents_first + k]);
        for (uint32_t k = 0; k < rec.children_count; ++k) {
            const uint32_t child = m.dependencies[rec.children_first + k];
            if (!(child > i && child < r))
                return c.bad(Result::InvalidData, "record %zu has child %u (children come after)", i, child);
        }
    }
    for (size_t i = m.source_triangle_count; i < t; ++i)
        if (creator[i] == kNoRecord) return c.bad(Result::InvalidData, "triangle %zu is made by no record", i);
    if (m.safe_record_count > r)
        return c.bad(Result::InvalidData, "safe stage of %u records in %zu", m.safe_record_count, r);
    const size_t welded = m.node_successor.size();
    if (!c.size(m.node_merge_record.size(), welded, "node_merge_record") ||
        !c.below(m.welded_of_vertex, welded, "welded_of_vertex"))
        return false;
    // Successor chains end: the merging record grows along each one.
    for (size_t i = 0; i < welded; ++i) {
        const uint32_t s = m.node_successor[i], rec = m.node_merge_record[i];
        if (s == kNoRecord && rec == kNoRecord) continue;
        if (s >= welded || rec >= r || (m.node_merge_record[s] != kNoRecord && m.node_merge_record[s] <= rec))
            return c.bad(Result::InvalidData, "welded node %zu: successor %u, record %u break the merge chain", i, s, rec);
    }
    if (!c.size(m.pose_palettes.size(), static_cast<size_t>(m.pose_count) * m.pose_joint_count, "pose_palettes"))
        return false;
    if (m.pose_count > 0 && m.pose_joint_count != joints)
        return c.bad(Result::InvalidData, "pose palettes of %u joints for %u", m.pose_joint_count, joints);
    return true;
}

bool checkShared(Check& c, const SharedMeshLevels& s, const MeshLod& m, uint32_t levels) {
    if (!c.size(s.record_level.size(), levels, "shared levels") ||
        !c.size(s.level_first.size(), levels + size_t(1), "shared level_first") ||
        !c.size(s.errors.size(), levels, "shared level errors") ||
        !c.size(s.ranges.size(), static_cast<size_t>(s.materials_per_level) * levels, "shared level ranges") ||
        !c.below(s.record_level, m.records.size() + 1, "shared record_level") ||
        !c.below(s.indices, m.vertexCount(), "shared indices"))
        return false;
    if (s.level_first[0] != 0 || s.level_first[levels] != s.indices.size())
        return c.bad(Result::InvalidData, "shared level_first does not cover the indices");
    for (uint32_t l = 0; l < levels; ++l) {
        if (s.level_first[l + 1] < s.level_first[l] || (s.level_first[l + 1] - s.level_first[l]) % 3 != 0)
            return c.bad(Result::InvalidData, "shared level %u: bad index range", l);
        for (uint32_t k = 0; k < s.materials_per_level; ++k)
            if (!c.range(s.levelRanges(l)[k].first_triangle, s.levelRanges(l)[k].triangle_count,
                         s.levelTriangleCount(l), "shared level range", l))
                return false;
    }
    return c.finite(floats(s.errors), floatCount(s.errors), "shared level errors");
}

bool checkMotion(Check& c, const ClipMotionLod& lod, const ClipInfo& clip, uint32_t joints, uint32_t clip_index,
                 const InputLimits& limits) {
    const MotionTree& t = lod.tree;
    if (t.joint_count != joints || t.key_count < 1 || t.key_count != clip.key_count)
        return c.bad(Result::InvalidData, "clip %u: motion tree of %u joints, %u keys (clip: %u keys)", clip_index,
                     t.joint_count, t.key_count, clip.key_count);
    if (!c.limit(t.key_count, limits.max_clip_keys, "keys in one clip", "max_clip_keys")) return false;
    const size_t steps = t.key_count >= 2 ? t.key_count - 2u : 0u;
    if (!c.size(t.removal_order.size(), steps, "motion removal_order") ||
        !c.size(t.removal_cost.size(), steps, "motion removal_cost") ||
        !c.size(t.removed_at.size(), t.key_count, "motion removed_at") ||
        !c.below(t.removal_order, t.key_count, "motion removal_order"))
        return false;
    if (lod.levels.empty()) return c.bad(Result::InvalidData, "clip %u has no motion level", clip_index);
    for (const MotionKeys& k : lod.levels) {
        if (k.joint_count != joints || k.positions.empty() || (k.level != kNotATreeLevel && k.level >= t.levelCount()))
            return c.bad(Result::InvalidData, "clip %u: motion level of %u joints, %zu keys, tree level %u", clip_index,
                         k.joint_count, k.positions.size(), k.level);
        if (!c.size(k.keys.size(), k.positions.size() * joints, "motion level keys")) return false;
        if (!(k.sample_rate > 0.0f) || !std::isfinite(k.sample_rate) || !std::isfinite(k.duration) ||
            !(k.duration >= 0.0f) || !std::isfinite(k.first_key_time))
            return c.bad(Result::InvalidData, "clip %u: motion level timing is not finite and positive", clip_index);
        for (size_t i = 0; i < k.positions.size(); ++i)
            if (!std::isfinite(k.positions[i]) || (i > 0 && !(k.positions[i] > k.positions[i - 1])))
                return c.bad(Result::InvalidData, "clip %u: motion key positions do not increase", clip_index);
        if (!c.finite(floats(k.keys), floatCount(k.keys), "motion keys")) return false;
    }
    if (!std::isfinite(clip.duration) || !(clip.duration >= 0.0f) || !std::isfinite(clip.first_key_time) ||
        !(clip.sample_rate > 0.0f) || !std::isfinite(clip.sample_rate))
        return c.bad(Result::InvalidData, "clip %u: timing is not finite and positive", clip_index);
    return c.limit(static_cast<uint64_t>(clip.duration), static_cast<uint64_t>(limits.max_clip_seconds),
                   "seconds in one clip", "max_clip_seconds");
}

}  // namespace

Result CacheAccess::validate(const CharacterType& type, const InputLimits& limits, const char* context,
                             const Logger& log) {
    Check c(context, log);
    const CharacterType& t = type;
    if (!ok(checkCharacterTypeOptions(t.options_, context, log))) return Result::InvalidData;
    if (!(t.unit_metres_ > 0.0f) || !std::isfinite(t.unit_metres_))
        return c.bad(Result::InvalidData, "unit of %g metres", static_cast<double>(t.unit_metres_)), c.result();
    // The radius of every character spawned with radius 0 (skinnedReach: finite and > 0).
    if (!(t.bounding_radius_ > 0.0f) || !std::isfinite(t.bounding_radius_))
        return c.bad(Result::InvalidData, "bounding radius %g", static_cast<double>(t.bounding_radius_)), c.result();
    if (!checkSkeleton(c, t.skeleton_data_, limits)) return c.result();
    const uint32_t joints = t.jointCount();
    const uint32_t clips = static_cast<uint32_t>(t.clips_.size());
    const CharacterTypeOptions& o = t.options_;
    const uint32_t want_levels[3] = {o.skeleton_levels, o.mesh_levels, o.motion_levels};
    for (uint32_t l = 0; l < 3; ++l)
        if (t.level_count_[l] != want_levels[l])
            return c.bad(Result::InvalidData, "layer %u: %u levels, the options say %u", l, t.level_count_[l],
                         want_levels[l]),
                   c.result();
    if (clips < 1 || t.motion_.size() != clips) return c.bad(Result::InvalidData, "%u clips, %zu motion", clips, t.motion_.size()), c.result();

    // Skeleton layer: the graph of the same skeleton, one drop order per clip plus all clips.
    const SkeletonLod& sk = t.skeleton_;
    const SkeletalGraph& g = sk.graph_;
    const uint32_t energy_clips = sk.energies_.clip_count;
    const size_t orders = sk.orders_.size();
    if (static_cast<uint32_t>(o.skeleton_hold) >= kSkeletonHoldCount)
        return c.bad(Result::InvalidData, "unknown skeleton hold %u", static_cast<unsigned>(o.skeleton_hold)), c.result();
    const size_t windows = o.skeleton_hold == SkeletonHold::Curve ? kHoldCurveKeys : 1;  // held poses per order
    if (!(energy_clips == clips || (energy_clips == 0 && clips == 1)) || sk.energies_.joint_count != joints ||
        orders != energy_clips + size_t(1))
        return c.bad(Result::InvalidData, "skeleton layer of %u clips, %u joints, %zu orders", energy_clips,
                     sk.energies_.joint_count, orders),
               c.result();
    if (!c.size(sk.energies_.per_clip.size(), static_cast<size_t>(energy_clips) * joints, "energies") ||
        !c.size(sk.energies_.max_over_clips.size(), joints, "energies max") ||
        !c.size(g.labels_.size(), joints, "graph labels") || !c.size(g.parents_.size(), joints, "graph parents") ||
        !c.size(g.inverse_bind_.size(), joints, "graph inverse_bind") ||
        !c.size(g.chain_top_.size(), joints, "graph chain_top") || !c.size(g.stats_.depth.size(), joints, "graph depth") ||
        !c.size(g.stats_.children.size(), joints, "graph children") ||
        !c.size(g.stats_.neighbors.size(), joints, "graph neighbors") ||
        !c.size(sk.costs_.size(), orders * joints, "removal costs") ||
        !c.size(sk.held_trs_.size(), orders * windows * joints, "held poses") ||
        !c.size(sk.held_matrix_.size(), orders * windows * joints, "held matrices") ||
        !c.size(sk.held_similar_.size(), orders * windows * joints, "held similar") ||
        !c.size(sk.held_varies_.size(), windows > 1 ? orders * joints : 0, "held varies") ||
        !c.below(sk.held_varies_, 2, "held varies") ||
        !c.size(sk.error_first_.size(), orders, "skeleton error rows") ||
        !c.below(g.labels_, static_cast<uint32_t>(JointLabel::Minor) + 1, "graph labels") ||
        !c.below(sk.held_similar_, 2, "held similar"))
        return c.result();
    if (sk.options_.hold != o.skeleton_hold || static_cast<uint32_t>(sk.options_.order) > 1)
        return c.bad(Result::InvalidData, "unknown skeleton hold or order"), c.result();
    for (uint32_t j = 0; j < joints; ++j) {
        if (g.parents_[j] != t.skeleton_data_.parents[j])
            return c.bad(Result::InvalidData, "graph parent of joint %u differs from the skeleton's", j), c.result();
        if (g.chain_top_[j] != kNoParent && !(g.chain_top_[j] >= 0 && static_cast<uint32_t>(g.chain_top_[j]) < j))
            return c.bad(Result::InvalidData, "joint %u: chain top %d", j, g.chain_top_[j]), c.result();
    }
    for (const SubChain& s : g.chains_)
        if (s.top >= joints || s.bottom >= joints || s.member_count > joints)
            return c.bad(Result::InvalidData, "sub-chain %u..%u out of range", s.top, s.bottom), c.result();
    for (size_t k = 0; k < orders; ++k) {
        const DropOrder& d = sk.orders_[k];
        if (!c.size(d.normalized_.size(), joints, "drop order normalized") || !c.size(d.rank_.size(), joints, "drop ranks") ||
            !c.below(d.order_, joints, "drop order") || !c.size(d.level_threshold_.size(), d.level_removed_.size(), "drop levels"))
            return c.result();
        for (uint32_t j = 0; j < joints; ++j)
            if (d.rank_[j] != DropOrder::kNever && !(d.rank_[j] < d.order_.size() && d.order_[d.rank_[j]] == j))
                return c.bad(Result::InvalidData, "drop order %zu: rank of joint %u", k, j), c.result();
        if (d.level_removed_.empty() || d.level_removed_[0] != 0 || d.level_removed_.size() > kMaxSkeletonLevels + 1)
            return c.bad(Result::InvalidData, "drop order %zu: %zu levels", k, d.level_removed_.size()), c.result();
        for (size_t l = 1; l < d.level_removed_.size(); ++l)
            if (d.level_removed_[l] < d.level_removed_[l - 1] || d.level_removed_[l] > d.order_.size())
                return c.bad(Result::InvalidData, "drop order %zu: level %zu removes %u", k, l, d.level_removed_[l]), c.result();
        if (!c.range(sk.error_first_[k], d.levelCount(), sk.errors_.size(), "skeleton error row", k)) return c.result();
    }
    if (!c.size(t.reduced_.size(), static_cast<size_t>(clips) * o.skeleton_levels, "reduced skeletons") ||
        !c.size(t.window_reduced_.size(), t.reduced_.size() * (windows - 1), "reduced skeletons of the hold windows"))
        return c.result();
    for (size_t i = 0; i < t.reduced_.size() + t.window_reduced_.size(); ++i) {
        const bool first = i < t.reduced_.size();
        const ReducedSkeleton& r = first ? t.reduced_[i] : t.window_reduced_[i - t.reduced_.size()];
        const size_t slot = first ? i : (i - t.reduced_.size()) / (windows - 1);  // its (clip, level)
        const size_t order = energy_clips == 0 ? 0 : slot / o.skeleton_levels + 1;
        if (r.joint_count != joints || r.kept_count < 1 || r.kept_count > joints ||
            r.level >= sk.orders_[order].levelCount())
            return c.bad(Result::InvalidData, "reduced skeleton %zu: %u of %u joints kept, level %u", i, r.kept_count,
                         r.joint_count, r.level),
                   c.result();
        const uint32_t kept = r.kept_count;
        if (!first) {  // a hold window of (clip, level): the same joints, parents and merge as window 0
            const ReducedSkeleton& w0 = t.reduced_[slot];
            if (r.kept_count != w0.kept_count || r.level != w0.level || r.merge.size() != w0.merge.size() ||
                !std::equal(r.merge.begin(), r.merge.end(), w0.merge.begin()) ||
                r.remap.size() != w0.remap.size() || !std::equal(r.remap.begin(), r.remap.end(), w0.remap.begin()))
                return c.bad(Result::InvalidData, "reduced skeleton %zu: a hold window differs from its level's joints", i),
                       c.result();
        }
        // Every array is sized for the whole skeleton (resize()); the first kept_count of
        // kept/kept_parent/kept_fold and joints - kept_count of removed are meaningful.
        if (!c.size(r.kept.size(), joints, "kept") || !c.size(r.kept_parent.size(), joints, "kept_parent") ||
            !c.size(r.kept_fold.size(), joints, "kept_fold") || !c.size(r.removed.size(), joints, "removed") ||
            !c.size(r.remap.size(), joints, "remap") || !c.size(r.compact.size(), joints, "compact") ||
            !c.size(r.merge.size(), joints, "merge") || !c.size(r.fold_matrix.size(), joints, "fold_matrix") ||
            !c.size(r.fold_trs.size(), joints, "fold_trs") || !c.size(r.fold_similar.size(), joints, "fold_similar") ||
            !c.size(r.removed_bind.size(), joints, "removed_bind") || !c.below(r.remap, joints, "remap") ||
            !c.below(r.compact, kept, "compact") || !c.below(r.merge, joints, "merge") ||
            !c.below(r.fold_similar, 2, "fold_similar") || !c.below(r.kept, joints, "kept") ||
            !c.below(r.removed, joints, "removed"))
            return c.result();
        for (uint32_t k = 0; k < kept; ++k) {
            const uint32_t j = r.kept[k];
            if ((k > 0 && j <= r.kept[k - 1]) || r.remap[j] != j ||
                (r.kept_parent[k] != kNoParent && !(r.kept_parent[k] >= 0 && static_cast<uint32_t>(r.kept_parent[k]) < k)) ||
                (r.kept_fold[k] != -1 && !(r.kept_fold[k] >= 0 && static_cast<uint32_t>(r.kept_fold[k]) < joints &&
                                           r.remap[static_cast<uint32_t>(r.kept_fold[k])] != static_cast<uint32_t>(r.kept_fold[k]))))
                return c.bad(Result::InvalidData, "reduced skeleton %zu: kept joint %u (compact %u) is inconsistent", i, j, k),
                       c.result();
        }
        for (size_t k = 0; k < joints - kept; ++k)
            if ((k > 0 && r.removed[k] <= r.removed[k - 1]) || r.remap[r.removed[k]] == r.removed[k])
                return c.bad(Result::InvalidData, "reduced skeleton %zu: removed joint %u is inconsistent", i, r.removed[k]),
                       c.result();
        for (uint32_t j = 0; j < joints; ++j)
            if (r.remap[r.remap[j]] != r.remap[j] || r.kept[r.compact[j]] != r.remap[j])
                return c.bad(Result::InvalidData, "reduced skeleton %zu: joint %u maps to a removed joint", i, j), c.result();
    }

    // Motion layer.
    if (!c.size(t.motion_map_.size(), static_cast<size_t>(clips) * o.motion_levels, "motion level map")) return c.result();
    for (uint32_t clip = 0; clip < clips; ++clip) {
        if (!checkMotion(c, t.motion_[clip], t.clips_[clip], joints, clip, limits)) return c.result();
        for (uint32_t l = 0; l < o.motion_levels; ++l)
            if (t.motion_map_[static_cast<size_t>(clip) * o.motion_levels + l] >= t.motion_[clip].levels.size())
                return c.bad(Result::InvalidData, "clip %u: motion level %u maps past the materialized levels", clip, l),
                       c.result();
    }

    // Mesh layer and the skinning streams.
    if (!checkMesh(c, t.mesh_, joints, limits) || !checkShared(c, t.shared_, t.mesh_, o.mesh_levels)) return c.result();
    const uint32_t vertices = t.mesh_.vertexCount();
    if (t.streams_.empty() || t.streams_.size() % o.mesh_levels != 0 ||
        !c.size(t.stream_merge_.size(), t.reduced_.size(), "stream merges") ||
        !c.below(t.stream_merge_, t.streams_.size() / o.mesh_levels, "stream merges"))
        return c.bad(Result::InvalidData, "%zu skinning streams for %u mesh levels", t.streams_.size(), o.mesh_levels),
               c.result();
    if (!c.size(t.vertex_streams_.size(), t.streams_.size() / o.mesh_levels, "whole-mesh skinning streams"))
        return c.result();
    const size_t level_streams = t.streams_.size();
    for (size_t i = 0; i < level_streams + t.vertex_streams_.size(); ++i) {
        const SkinningStream& s = i < level_streams ? t.streams_[i] : t.vertex_streams_[i - level_streams];
        if (i >= level_streams && s.vertex_count_ != vertices)
            return c.bad(Result::InvalidData, "whole-mesh skinning stream %zu: %u of %u vertices", i - level_streams,
                         s.vertex_count_, vertices),
                   c.result();
        const size_t n = s.vertex_count_;
        if (s.joint_count_ != joints || s.influence_limit_ < 1 || s.influence_limit_ > kMaxInfluences || n > vertices)
            return c.bad(Result::InvalidData, "skinning stream %zu: %u joints, limit %u, %zu vertices", i, s.joint_count_,
                         s.influence_limit_, n),
                   c.result();
        // Float streams: 6 floats per vertex (3 without normals) and the kernels' padding; compact ones: 5 uint16
        // per vertex, uint8 weights where float ones would be, a finite decode box.
        const size_t attribute_floats =
            s.compact_ ? 0 : n * (s.has_normals_ ? kSkinAttributeFloats : kSkinPositionFloats) + kSkinAttributePadFloats;
        if (!c.size(s.attributes_.size(), attribute_floats, "stream attributes") ||
            !c.size(s.compact_attributes_.size(), s.compact_ ? n * kCompactAttributeShorts : 0, "compact stream attributes") ||
            !c.finite(s.decode_box_, 6, "compact stream decode box") ||
            !c.size(s.grouped_to_original_.size(), n, "stream vertex ids") ||
            !c.below(s.grouped_to_original_, vertices, "stream vertex ids") ||
            !c.below(s.output_indices_, vertices, "stream output indices") || !c.below(s.joints_, joints, "stream joints") ||
            !c.finite(s.attributes_.data(), s.attributes_.size(), "stream attributes") ||
            !c.finite(s.weights_.data(), s.weights_.size(), "stream weights"))
            return c.result();
        size_t next = 0;
        for (size_t k = 0; k < s.spans_.size(); ++k) {
            const SkinningSpan& sp = s.spans_[k];
            const uint64_t slots = static_cast<uint64_t>(sp.vertex_count) * sp.influences;
            if (sp.first_vertex != next || sp.influences < 1 || sp.influences > s.influence_limit_ || sp.indexed > 1 ||
                !c.range(sp.joint_offset, slots, s.joints_.size(), "span joints", k) ||
                (sp.influences > 1 && !c.range(sp.weight_offset, slots, s.compact_ ? s.compact_weights_.size() : s.weights_.size(),
                                               "span weights", k)) ||
                (sp.indexed && !c.range(sp.index_offset, sp.vertex_count, s.output_indices_.size(), "span outputs", k)) ||
                (!sp.indexed && !c.range(sp.first_output, sp.vertex_count, vertices, "span outputs", k)))
                return c.bad(Result::InvalidData, "skinning stream %zu: span %zu is inconsistent", i, k), c.result();
            next += sp.vertex_count;
        }
        if (next != n) return c.bad(Result::InvalidData, "skinning stream %zu: spans cover %zu of %zu", i, next, n), c.result();
        if (i >= level_streams)  // stream index = vertex id: the incremental mode selects by vertex bits
            for (uint32_t v = 0; v < n; ++v)
                if (s.grouped_to_original_[v] != v)
                    return c.bad(Result::InvalidData, "whole-mesh skinning stream %zu: stream vertex %u is mesh vertex %u",
                                 i - level_streams, v, s.grouped_to_original_[v]),
                           c.result();
    }

    // The compact index buffers (derived at load) need every shared level index in its stream.
    if (!t.sharedLevelsMatchStreams())
        return c.bad(Result::InvalidData, "a shared mesh level uses a vertex its skinning stream lacks"), c.result();

    // Level errors and vertex speeds.
    for (uint32_t layer = 0; layer < 3; ++layer) {
        const size_t rows = layer == static_cast<uint32_t>(LodLayer::Mesh) ? 1u : clips;
        if (!c.size(t.errors_[layer].size(), rows * t.level_count_[layer], "level errors") ||
            !c.size(t.max_errors_[layer].size(), rows * t.level_count_[layer], "level max errors") ||
            !c.finite(floats(t.errors_[layer]), floatCount(t.errors_[layer]), "level errors") ||
            !c.finite(t.max_errors_[layer].data(), t.max_errors_[layer].size(), "level max errors"))
            return c.result();
    }
    if (!c.size(t.vertex_speed_.size(), clips, "vertex speeds") ||
        !c.finite(t.vertex_speed_.data(), t.vertex_speed_.size(), "vertex speeds") ||
        !c.size(t.drift_prefix_.size(), static_cast<size_t>(clips) * kDriftProfileSize, "drift profiles") ||
        !c.finite(t.drift_prefix_.data(), t.drift_prefix_.size(), "drift profiles") ||
        !c.size(t.velocity_change_prefix_.size(), static_cast<size_t>(clips) * t.level_count_[2] * kDriftProfileSize,
                "velocity-change profiles") ||
        !c.finite(t.velocity_change_prefix_.data(), t.velocity_change_prefix_.size(), "velocity-change profiles"))
        return c.result();
    // A drift profile is a prefix sum: 0 first, never decreasing (the runtime's bound relies on it).
    for (size_t clip = 0; clip < clips; ++clip) {
        const float* p = t.drift_prefix_.data() + clip * kDriftProfileSize;
        bool monotone = p[0] == 0.0f;
        for (uint32_t k = 0; k < kDriftBins; ++k) monotone = monotone && p[k + 1] >= p[k];
        if (!monotone) return c.bad(Result::InvalidData, "drift profile of clip %zu is not a prefix sum (0 first, non-decreasing)", clip), c.result();
        for (uint32_t l = 0; l < t.level_count_[2] && monotone; ++l) {
            const float* q = t.velocity_change_prefix_.data() + (clip * t.level_count_[2] + l) * kDriftProfileSize;
            monotone = q[0] == 0.0f;
            for (uint32_t k = 0; k < kDriftBins; ++k) monotone = monotone && q[k + 1] >= q[k];
        }
        if (!monotone) return c.bad(Result::InvalidData, "velocity-change profile of clip %zu is not a prefix sum (0 first, non-decreasing)", clip), c.result();
    }
    // Level costs (skeleton per clip, mesh once): relative to full detail, in [0, 1].
    for (uint32_t layer = 0; layer < 2; ++layer) {
        const size_t rows = layer == static_cast<uint32_t>(LodLayer::Mesh) ? 1u : clips;
        const Array<float>& costs = t.costs_[layer];
        if (!c.size(costs.size(), rows * t.level_count_[layer], "level costs") ||
            !c.finite(costs.data(), costs.size(), "level costs"))
            return c.result();
        for (const float x : costs)
            if (!(x >= 0.0f && x <= 1.0f))
                return c.bad(Result::InvalidData, "a level cost %g outside [0, 1]", static_cast<double>(x)), c.result();
    }
    // Baked palettes: each baked clip's samples inside the rows, in order, within the byte limit.
    if (!c.size(t.baked_clips_.size(), clips, "baked clips")) return c.result();
    const size_t row_floats = size_t{joints} * kBakedFloatsPerJoint;
    uint64_t samples = 0;
    for (size_t clip = 0; clip < clips; ++clip) {
        const BakedClip& b = t.baked_clips_[clip];
        if (b.sample_count == 0) {  // not baked: nothing in the rows is its
            if (b.first_sample != 0)
                return c.bad(Result::InvalidData, "baked clip %zu: not baked but starts at sample %u", clip,
                             b.first_sample),
                       c.result();
            continue;
        }
        const uint32_t keys = std::max(1u, t.clips_[clip].key_count);
        const uint32_t want = b.key_stride == 0 || b.key_stride > std::max(1u, keys - 1) || b.key_count != keys
                                  ? 0u
                                  : bakedSampleCount(keys, b.key_stride);
        if (b.first_sample != samples || b.sample_count != want || !std::isfinite(b.error.max_m) ||
            !std::isfinite(b.error.rms_m) || !(b.error.max_m >= 0.0f) || !(b.error.rms_m >= 0.0f))
            return c.bad(Result::InvalidData, "baked clip %zu: samples [%u, +%u) stride %u of %u keys, error %g", clip,
                         b.first_sample, b.sample_count, b.key_stride, b.key_count, static_cast<double>(b.error.max_m)),
                   c.result();
        samples += b.sample_count;
    }
    if (!c.size(t.baked_rows_.size(), static_cast<size_t>(samples) * row_floats, "baked palette rows") ||
        !c.finite(t.baked_rows_.data(), t.baked_rows_.size(), "baked palette rows"))
        return c.result();
    if (t.baked_rows_.size() * sizeof(float) > t.options_.baked_bytes_limit)
        return c.bad(Result::InvalidData, "baked palettes of %zu bytes, past the type's limit of %llu",
                     t.baked_rows_.size() * sizeof(float), static_cast<unsigned long long>(t.options_.baked_bytes_limit)),
               c.result();
    return Result::Ok;
}

}  // namespace mlod
