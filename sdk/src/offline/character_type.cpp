// Build of the crowd run-time's per-asset data: everything a frame reads, made once.
#include "mlod/offline/character_type.hpp"

#include <algorithm>
#include <cmath>

#include "mlod/motion/motion_level_error.hpp"
#include "mlod/offline/default_levels.hpp"
#include "mlod/offline/mesh_surface_error.hpp"
#include "mlod/offline/skinned_reach.hpp"
#include "mlod/runtime/lod_control.hpp"

namespace mlod {

Result checkCharacterTypeOptions(const CharacterTypeOptions& o, const char* context, const Logger& log) {
    const uint32_t levels[3] = {o.skeleton_levels, o.motion_levels, o.mesh_levels};
    const char* names[3] = {"skeleton", "motion", "mesh"};
    for (uint32_t i = 0; i < 3; ++i)
        if (levels[i] > kMaxLodLevels)
            return fail(log, Result::InvalidArgument, "%s: crowd: %s level count %u outside 0 (default)..%u", context,
                        names[i], levels[i], kMaxLodLevels);
    if (o.influence_limit < 1 || o.influence_limit > kMaxInfluences)
        return fail(log, Result::InvalidArgument, "%s: crowd: influence limit %u outside 1..%u", context,
                    o.influence_limit, kMaxInfluences);
    if (static_cast<uint32_t>(o.skeleton_hold) >= kSkeletonHoldCount)
        return fail(log, Result::InvalidArgument, "%s: crowd: unknown skeleton hold %u", context,
                    static_cast<unsigned>(o.skeleton_hold));
    return Result::Ok;
}

namespace {

// Ascending ids of the vertices a shared level's index buffer uses.
void levelVertices(const SharedMeshLevels& shared, uint32_t level, uint32_t vertex_count, Array<uint8_t>& used,
                   Array<uint32_t>& out) {
    used.assign(vertex_count, 0);
    const uint32_t* idx = shared.levelIndices(level);
    const size_t n = static_cast<size_t>(shared.levelTriangleCount(level)) * 3;
    for (size_t i = 0; i < n; ++i) used[idx[i]] = 1;
    out.clear();
    for (uint32_t v = 0; v < vertex_count; ++v)
        if (used[v]) out.push_back(v);
}

}  // namespace

CharacterType::CharacterType(MemoryResource* r)
    : name_(r), source_(r), skeleton_data_(r), clips_(r), skeleton_(r), reduced_(r), window_reduced_(r), motion_(r), motion_map_(r), mesh_(r),
      shared_(r), streams_(r), stream_merge_(r), vertex_streams_(r),
      errors_{Array<LevelError>(r), Array<LevelError>(r), Array<LevelError>(r)},
      max_errors_{Array<float>(r), Array<float>(r), Array<float>(r)}, vertex_speed_(r), drift_prefix_(r), velocity_change_prefix_(r),
      costs_{Array<float>(r), Array<float>(r)}, compact_indices_(r), compact_offset_(r), baked_clips_(r), baked_rows_(r) {}

Result CharacterType::build(const Asset& asset, const CharacterTypeOptions& options, const char* context,
                         const Logger& log) {
    if (!context) context = "asset";
    built_ = false;
    Result res = checkCharacterTypeOptions(options, context, log);
    if (!ok(res)) return res;
    if (asset.mesh.vertexCount() == 0 || asset.mesh.indices.empty())
        return fail(log, Result::NotFound, "%s: crowd: the asset has no skinned mesh", context);
    MemoryResource* r = reduced_.get_allocator().resource();
    name_ = context;
    source_ = context;
    unit_metres_ = asset.unit_metres;
    options_ = options;
    const bool clipless = asset.clips.empty();
    Clip bind_clip(r);  // a clip-less asset's one clip: the bind pose
    if (clipless) {  // one bind-pose clip; nothing to reduce on the skeleton or motion layers
        options_.skeleton_levels = 1;
        options_.motion_levels = 1;
        bind_clip.name = "bind pose";
        bind_clip.duration = 0.0f;
        bind_clip.key_count = 1;
        bind_clip.keys.assign(asset.skeleton.bind_local.begin(), asset.skeleton.bind_local.end());
    }
    auto sourceClip = [&](uint32_t c) -> const Clip& { return clipless ? bind_clip : asset.clips[c]; };
    skeleton_data_.names.assign(asset.skeleton.names.begin(), asset.skeleton.names.end());
    skeleton_data_.parents.assign(asset.skeleton.parents.begin(), asset.skeleton.parents.end());
    skeleton_data_.bind_local.assign(asset.skeleton.bind_local.begin(), asset.skeleton.bind_local.end());
    skeleton_data_.inverse_bind.assign(asset.skeleton.inverse_bind.begin(), asset.skeleton.inverse_bind.end());
    skeleton_data_.rotation_range.assign(asset.skeleton.rotation_range.begin(), asset.skeleton.rotation_range.end());
    clips_.clear();
    for (uint32_t c = 0; c < (clipless ? 1u : static_cast<uint32_t>(asset.clips.size())); ++c) {
        const Clip& from = sourceClip(c);
        ClipInfo& info = clips_.emplace_back(r);
        info.name = from.name;
        info.duration = from.duration;
        info.sample_rate = from.sample_rate;
        info.first_key_time = from.first_key_time;
        info.key_count = from.key_count;
    }

    SkeletonLodOptions skeleton_options;
    skeleton_options.hold = options.skeleton_hold;
    res = skeleton_.build(asset, skeleton_options, log);
    if (!ok(res)) return res;
    constexpr uint32_t kS = static_cast<uint32_t>(LodLayer::Skeleton);
    constexpr uint32_t kM = static_cast<uint32_t>(LodLayer::Mesh);
    constexpr uint32_t kK = static_cast<uint32_t>(LodLayer::Motion);
    const uint32_t joints = asset.skeleton.jointCount();
    const uint32_t clips = clipless ? 1u : static_cast<uint32_t>(asset.clips.size());
    // Skeleton: the drop-order levels of each clip (default_levels.hpp); a clip with fewer
    // levels than the type repeats its coarsest.
    Array<uint32_t> drop_levels(r);
    Array<uint32_t> drop_count(r);
    const uint32_t per_clip = std::max(options_.skeleton_levels, skeletonLevelCap(joints));
    drop_levels.assign(static_cast<size_t>(clips) * per_clip, 0);
    drop_count.assign(clips, 1);
    uint32_t skeleton_levels = 1;
    for (uint32_t c = 0; c < clips; ++c) {
        const int32_t clip_id = clipless ? kAllClips : static_cast<int32_t>(c);
        drop_count[c] = skeletonTypeLevels(skeleton_, clip_id, options_.skeleton_levels, joints,
                                           &drop_levels[static_cast<size_t>(c) * per_clip]);
        skeleton_levels = std::max(skeleton_levels, drop_count[c]);
    }
    reduced_.clear();
    reduced_.reserve(static_cast<size_t>(clips) * skeleton_levels);
    window_reduced_.clear();
    const uint32_t windows = skeleton_.holdWindows();
    window_reduced_.reserve(static_cast<size_t>(clips) * skeleton_levels * (windows - 1));
    for (uint32_t c = 0; c < clips; ++c)
        for (uint32_t l = 0; l < skeleton_levels; ++l) {
            const uint32_t level = drop_levels[static_cast<size_t>(c) * per_clip + std::min(l, drop_count[c] - 1)];
            for (uint32_t w = 0; w < windows; ++w) {  // window 0 in reduced_, the others after it
                Array<ReducedSkeleton>& into = w == 0 ? reduced_ : window_reduced_;
                into.emplace_back(r);
                into.back().resize(joints);
                skeleton_.extractLevel(clipless ? kAllClips : static_cast<int32_t>(c), level, into.back(), w);
            }
        }

    // Motion: each clip's materialized levels; an explicit count maps controller level l to
    // detail alpha l / (n - 1), the default uses every materialized level (short clips repeat).
    motion_.clear();
    motion_.reserve(clips);
    MotionLodOptions motion_options;
    motion_options.tree = options.motion_tree;
    uint32_t motion_levels = std::max(1u, options_.motion_levels);
    for (uint32_t c = 0; c < clips; ++c) {
        motion_.emplace_back(r);
        motion_options.materialized_levels = motionTypeLevels(sourceClip(c).key_count, options_.motion_levels);
        res = buildClipMotionLod(asset.skeleton, sourceClip(c), motion_options, log, motion_.back());
        if (!ok(res)) return res;
        if (options_.motion_levels == kAutoLevels)
            motion_levels = std::max(motion_levels, static_cast<uint32_t>(motion_.back().levels.size()));
    }
    motion_map_.assign(static_cast<size_t>(clips) * motion_levels, 0);
    for (uint32_t c = 0; c < clips; ++c)
        for (uint32_t l = 0; l < motion_levels; ++l) {
            const float alpha =
                motion_levels > 1 ? static_cast<float>(l) / static_cast<float>(motion_levels - 1) : 0.0f;
            const uint32_t m = options_.motion_levels == kAutoLevels
                                   ? std::min<uint32_t>(l, static_cast<uint32_t>(motion_[c].levels.size()) - 1)
                                   : materializedLevelForAlpha(motion_[c], alpha);
            motion_map_[static_cast<size_t>(c) * motion_levels + l] = static_cast<uint8_t>(m);
        }

    res = buildMeshLod(asset, options.mesh, context, log, mesh_);
    if (!ok(res)) return res;
    res = buildTypeMeshLevels(mesh_, options.mesh_levels, log, shared_);
    if (!ok(res)) return res;
    const uint32_t mesh_levels = shared_.levelCount();
    level_count_[kS] = skeleton_levels;
    level_count_[kM] = mesh_levels;
    level_count_[kK] = motion_levels;
    // The counts as built: what the accessors index by and the cache file checks.
    options_.skeleton_levels = skeleton_levels;
    options_.mesh_levels = mesh_levels;
    options_.motion_levels = motion_levels;
    // Distinct joint merges over every (clip, skeleton level): levels that keep the same
    // joints share their streams. Merge 0 is the identity (full skeleton), always exact
    // (the palette holds every joint): past kMaxStreamMerges distinct merges a level uses it,
    // so the streams cost at most kMaxStreamMerges * 3.42 full-detail streams.
    Array<uint32_t> merges(r);  // distinct remaps, joints entries each
    merges.resize(joints);
    for (uint32_t j = 0; j < joints; ++j) merges[j] = j;
    stream_merge_.assign(reduced_.size(), 0);
    for (size_t i = 0; i < reduced_.size(); ++i) {
        const ReducedSkeleton& rs = reduced_[i];
        uint32_t found = static_cast<uint32_t>(merges.size() / joints);
        for (uint32_t m = 0; m < merges.size() / joints; ++m)
            if (std::equal(rs.merge.begin(), rs.merge.end(), merges.begin() + static_cast<std::ptrdiff_t>(m) * joints,
                           [](uint16_t a, uint32_t b) { return a == b; })) {
                found = m;
                break;
            }
        if (found == merges.size() / joints) {
            if (found == kMaxStreamMerges) found = 0;
            else merges.insert(merges.end(), rs.merge.begin(), rs.merge.end());
        }
        stream_merge_[i] = found;
    }
    const uint32_t merge_count = static_cast<uint32_t>(merges.size() / joints);
    streams_.clear();
    streams_.reserve(static_cast<size_t>(merge_count) * mesh_levels);
    Array<uint8_t> used(r);
    Array<uint32_t> subset(r);
    for (uint32_t m = 0; m < merge_count; ++m)
        for (uint32_t l = 0; l < mesh_levels; ++l) {
            levelVertices(shared_, l, mesh_.vertexCount(), used, subset);
            SkinningStreamOptions stream_options;
            stream_options.influence_limit = options.influence_limit;
            stream_options.compact = options.compact_streams;
            stream_options.vertex_subset = subset.data();
            stream_options.vertex_subset_count = static_cast<uint32_t>(subset.size());
            if (m > 0) {
                stream_options.joint_remap = &merges[static_cast<size_t>(m) * joints];
                stream_options.joint_remap_size = joints;
            }
            streams_.emplace_back(r);
            res = streams_.back().build(mesh_.vertices, joints, stream_options, context, log);
            if (!ok(res)) return res;
        }
    vertex_streams_.clear();
    vertex_streams_.reserve(merge_count);
    for (uint32_t m = 0; m < merge_count; ++m) {
        SkinningStreamOptions stream_options;
        stream_options.influence_limit = options.influence_limit;
        stream_options.compact = options.compact_streams;
        if (m > 0) {
            stream_options.joint_remap = &merges[static_cast<size_t>(m) * joints];
            stream_options.joint_remap_size = joints;
        }
        vertex_streams_.emplace_back(r);
        res = vertex_streams_.back().build(mesh_.vertices, joints, stream_options, context, log);
        if (!ok(res)) return res;
    }
    buildCompactIndices();
    res = measureLevelErrors(asset, log);
    if (!ok(res)) return res;
    res = bakePalettes();
    if (!ok(res)) return res;
    built_ = true;
    return Result::Ok;
}

Result CharacterType::measureLevelErrors(const Asset& asset, const Logger& log) {
    MemoryResource* r = reduced_.get_allocator().resource();
    const uint32_t clips = clipCount();
    constexpr uint32_t kS = static_cast<uint32_t>(LodLayer::Skeleton);
    constexpr uint32_t kM = static_cast<uint32_t>(LodLayer::Mesh);
    constexpr uint32_t kK = static_cast<uint32_t>(LodLayer::Motion);
    errors_[kS].assign(static_cast<size_t>(clips) * level_count_[kS], LevelError{});
    errors_[kK].assign(static_cast<size_t>(clips) * level_count_[kK], LevelError{});
    errors_[kM].assign(level_count_[kM], LevelError{});
    vertex_speed_.assign(clips, 0.0f);
    drift_prefix_.assign(static_cast<size_t>(clips) * kDriftProfileSize, 0.0f);
    velocity_change_prefix_.assign(static_cast<size_t>(clips) * level_count_[kK] * kDriftProfileSize, 0.0f);
    MotionLevelErrors motion(r);
    const bool clipless = asset.clips.empty();  // one bind-pose level per layer: nothing to measure
    for (uint32_t c = 0; c < clips; ++c) {
        for (uint32_t l = 0; l < level_count_[kS]; ++l)
            errors_[kS][errorRow(kS, c) + l] =
                skeleton_.levelError(clipless ? kAllClips : static_cast<int32_t>(c), reducedSkeleton(c, l).level);
        if (clipless) continue;
        const Result res = measureMotionLevelErrors(asset, c, motion_[c], RotationBlend::Slerp, log, motion);
        if (!ok(res)) return res;
        for (uint32_t l = 0; l < level_count_[kK]; ++l)
            errors_[kK][errorRow(kK, c) + l] = motion.levels[motion_map_[static_cast<size_t>(c) * level_count_[kK] + l]];
        vertex_speed_[c] = motion.vertex_speed;
        std::copy(motion.drift_prefix, motion.drift_prefix + kDriftProfileSize,
                  drift_prefix_.data() + static_cast<size_t>(c) * kDriftProfileSize);
        for (uint32_t l = 0; l < level_count_[kK]; ++l) {
            const float* from = motion.velocity_change.data() +
                                size_t{motion_map_[static_cast<size_t>(c) * level_count_[kK] + l]} * kDriftProfileSize;
            std::copy(from, from + kDriftProfileSize,
                      velocity_change_prefix_.data() + (static_cast<size_t>(c) * level_count_[kK] + l) * kDriftProfileSize);
        }
    }
    const Result mesh_res = measureMeshSurfaceErrors(mesh_, shared_, log, errors_[kM]);
    if (!ok(mesh_res)) return mesh_res;
    bounding_radius_ = skinnedReach(mesh_);
    costs_[kS].resize(errors_[kS].size());
    for (uint32_t c = 0; c < clips; ++c)
        for (uint32_t l = 0; l < level_count_[kS]; ++l)
            costs_[kS][errorRow(kS, c) + l] =
                static_cast<float>(reducedSkeleton(c, l).kept_count) / static_cast<float>(std::max(1u, jointCount()));
    costs_[kM].resize(level_count_[kM]);
    for (uint32_t l = 0; l < level_count_[kM]; ++l)
        costs_[kM][l] = static_cast<float>(levelVertexCount(l)) / static_cast<float>(std::max(1u, levelVertexCount(0)));
    for (uint32_t layer = 0; layer < 3; ++layer) {
        max_errors_[layer].resize(errors_[layer].size());
        const uint32_t n = level_count_[layer];
        for (size_t row = 0; row < errors_[layer].size(); row += n) {
            float running = 0.0f;  // level 0 is full detail: 0 by definition
            for (uint32_t l = 0; l < n; ++l) {
                if (l > 0) running = std::max(running, errors_[layer][row + l].max_m);
                max_errors_[layer][row + l] = running;
            }
        }
    }
    return Result::Ok;
}

float CharacterType::driftBetween(uint32_t clip, float a, float b) const noexcept {
    const ClipInfo& c = clips_[clip];
    const float start = c.first_key_time;
    const float end = c.key_count > 1 ? start + static_cast<float>(c.key_count - 1) / c.sample_rate : start;
    return mlod::driftBetween(driftProfile(clip), start, end, a, b);
}

float CharacterType::extrapolationDrift(uint32_t clip, uint32_t level, float t0, float t1, float t) const noexcept {
    const ClipInfo& c = clips_[clip];
    const float start = c.first_key_time;
    const float end = c.key_count > 1 ? start + static_cast<float>(c.key_count - 1) / c.sample_rate : start;
    return extrapolationBound(velocityChangeProfile(clip, level), start, end, t0, t1, t);
}

}  // namespace mlod
