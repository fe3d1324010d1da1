// Everything the crowd run-time reads about one character type, built once at context
// creation and immutable afterwards: the skeleton layer with a few reduced skeletons per
// clip, the motion tree of every clip with its materialized levels, the mesh LoD with its
// shared level index buffers, and one CPU skinning stream per shared mesh level.
// Self-contained: it copies what it needs of the asset (skeleton, clip timings), so a type
// loaded from a cache file (type_cache.hpp) answers every call a built one does.
#pragma once
#include <cstdint>

#include "mlod/core/assert.hpp"
#include "mlod/core/drift_profile.hpp"
#include "mlod/core/level_error.hpp"
#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mesh/shared_mesh_levels.hpp"
#include "mlod/offline/baked_palettes.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/simd/skinning_stream.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"

namespace mlod {

// What the run time reads of a clip: its name and timing (the keys live in the motion levels).
struct ClipInfo {
    explicit ClipInfo(MemoryResource* r = std::pmr::get_default_resource()) : name(r) {}
    String name;
    float duration = 0.0f;
    float sample_rate = 30.0f;
    float first_key_time = 0.0f;
    uint32_t key_count = 0;
};

// Distinct CPU-stream joint merges a type builds at most (merge 0, the identity, included);
// levels past them skin through the identity merge, which is exact (full-size palettes).
constexpr uint32_t kMaxStreamMerges = 16;

// Level counts: kAutoLevels (0, the default) lets the type choose (default_levels.hpp: every
// skeleton error step, geometric mesh and motion levels down to the floor and to 2 keys);
// an explicit count n in 1..255 gives the even spacing of earlier versions.
struct CharacterTypeOptions {
    uint32_t skeleton_levels = 0;  // 0: every error step; n: reduced skeletons at thresholds i / (n - 1)
    uint32_t motion_levels = 0;    // 0: geometric key counts to 2 keys; n: materialized at alpha i / (n - 1)
    uint32_t mesh_levels = 0;      // 0: geometric ratios to the floor; n: ratios spaced evenly to the floor
    uint32_t influence_limit = kDefaultInfluenceLimit;  // K of the CPU skinning streams
    bool compact_streams = false;  // the CPU skinning streams in the compact form (docs/skinning.md "Compact stream")
    // Baked palettes (baked_palettes.hpp): the bytes the type keeps at most over its clips, in
    // clip order (a clip past it is not baked: its characters re-pose through the pose path);
    // 0 bakes none.
    uint64_t baked_bytes_limit = kDefaultBakedBytesLimit;
    // What removed joints hold (held_pose.hpp): by default a step curve per quarter of the clip
    // (Curve: a reduced skeleton per level and window, the crowd takes its time's window);
    // Fitted is the constant of earlier versions, BindPose the paper's freeze.
    SkeletonHold skeleton_hold = SkeletonHold::Curve;
    MotionTreeOptions motion_tree;
    MeshLodOptions mesh;
};

// InvalidArgument (logged, naming `context`) for a level count or influence limit out of range.
Result checkCharacterTypeOptions(const CharacterTypeOptions& options, const char* context, const Logger& log);

class CharacterType {
public:
    explicit CharacterType(MemoryResource* r = std::pmr::get_default_resource());
    CharacterType(const CharacterType&) = delete;
    CharacterType& operator=(const CharacterType&) = delete;

    // Builds every layer of `asset` (which must pass validateAsset and have a mesh: NotFound
    // otherwise). Allocates; the asset is not referenced afterwards. `context` names the
    // asset in messages and becomes the type's name().
    // An asset without clips gets one clip of its bind pose (a single key), and one level
    // on the skeleton and motion layers: its characters stand in the bind pose.
    Result build(const Asset& asset, const CharacterTypeOptions& options, const char* context, const Logger& log);

    bool built() const noexcept { return built_; }  // build() (or a cache load) succeeded
    // The name in messages: the context given to build, or the cache file's path once loaded.
    const char* name() const noexcept { return name_.c_str(); }
    // What the type was built from (build's context; kept in a cache file).
    const char* source() const noexcept { return source_.c_str(); }
    // The build options with the level counts resolved (never kAutoLevels once built).
    const CharacterTypeOptions& options() const noexcept { return options_; }
    // One model-space unit in metres (Asset::unit_metres): what the level errors are in.
    float unitMetres() const noexcept { return unit_metres_; }
    // The asset's skeleton, copied at build.
    const Skeleton& skeleton() const noexcept { return skeleton_data_; }
    uint32_t jointCount() const noexcept { return skeleton_data_.jointCount(); }
    uint32_t clipCount() const noexcept { return static_cast<uint32_t>(motion_.size()); }
    // Clip `c` of the type: the asset's, or the bind-pose clip of a clip-less asset.
    const ClipInfo& clip(uint32_t c) const noexcept { return clips_[c]; }

    const SkeletonLod& skeletonLod() const noexcept { return skeleton_; }
    // The reduced skeleton of (clip, level) in hold window `window` (< holdWindows(); its kept
    // joints, parents and merge are the same in every window, only the held locals differ).
    const ReducedSkeleton& reducedSkeleton(uint32_t clip, uint32_t level, uint32_t window = 0) const noexcept {
        MLOD_ASSERT(clip < clipCount() && level < options_.skeleton_levels && window < holdWindows());
        const size_t at = static_cast<size_t>(clip) * options_.skeleton_levels + level;
        return window == 0 ? reduced_[at] : window_reduced_[at * (holdWindows() - 1) + window - 1];
    }
    uint32_t holdWindows() const noexcept { return skeleton_.holdWindows(); }
    // The hold window of `time` in `clip` (holdWindow).
    uint32_t holdWindowAt(uint32_t clip, float time, bool loop) const noexcept {
        const ClipInfo& c = clips_[clip];
        return holdWindow(c.first_key_time, c.sample_rate, c.key_count, c.duration, time, loop, holdWindows());
    }
    const ClipMotionLod& motion(uint32_t clip) const noexcept { return motion_[clip]; }
    // The materialized keys of controller motion level `level` (0 .. levelCount(Motion) - 1)
    // of `clip`: the fewest keys that still honour the level's detail (short clips repeat).
    const MotionKeys& motionKeys(uint32_t clip, uint32_t level) const noexcept {
        MLOD_ASSERT(clip < clipCount() && level < options_.motion_levels);
        return motion_[clip].levels[motion_map_[static_cast<size_t>(clip) * options_.motion_levels + level]];
    }
    const MeshLod& mesh() const noexcept { return mesh_; }
    const SharedMeshLevels& sharedLevels() const noexcept { return shared_; }
    // The CPU skinning stream of a shared mesh level's vertices with the influences of the
    // joints that skeleton level of `clip` removed merged onto their kept ancestors (the
    // skeleton layer's CPU path: fewer influences per vertex, same result).
    const SkinningStream& levelStream(uint32_t clip, uint32_t skeleton_level, uint32_t mesh_level) const noexcept {
        MLOD_ASSERT(clip < clipCount() && skeleton_level < options_.skeleton_levels && mesh_level < options_.mesh_levels);
        const uint32_t merge = stream_merge_[static_cast<size_t>(clip) * options_.skeleton_levels + skeleton_level];
        return streams_[static_cast<size_t>(merge) * options_.mesh_levels + mesh_level];
    }
    uint32_t streamCount() const noexcept { return static_cast<uint32_t>(streams_.size()); }
    // The stream of every vertex of mesh().vertices (stream index = vertex id), with the
    // same joint merge as levelStream: what the incremental mesh mode skins a character's
    // active vertices from (skinSelectedWith), whatever records it has applied.
    const SkinningStream& vertexStream(uint32_t clip, uint32_t skeleton_level) const noexcept {
        MLOD_ASSERT(clip < clipCount() && skeleton_level < options_.skeleton_levels);
        return vertex_streams_[stream_merge_[static_cast<size_t>(clip) * options_.skeleton_levels + skeleton_level]];
    }
    // Vertices of each shared mesh level (ids into mesh().vertices).
    uint32_t levelVertexCount(uint32_t mesh_level) const noexcept { return streams_[mesh_level].vertexCount(); }

    // Compact form of shared level `mesh_level` (character_type_compact.cpp): its vertices
    // numbered 0..levelVertexCount - 1 in ascending id order (= its streams' grouped output
    // order), and its index buffer over those numbers, so a host may skin a level into a
    // buffer of just its vertices (CrowdContext::skinCompact).
    const uint32_t* levelVertexIds(uint32_t mesh_level) const noexcept { return streams_[mesh_level].groupedToOriginal(); }
    const uint32_t* levelCompactIndices(uint32_t mesh_level) const noexcept {
        return compact_indices_.data() + compact_offset_[mesh_level];
    }

    // Levels per layer, indexed by LodLayer (skeleton, mesh, motion).
    uint32_t levelCount(uint32_t layer) const noexcept { return level_count_[layer]; }

    // Measured error of controller level `level` of `layer` (LevelError: skinned displacement
    // against full detail over the clip; the mesh's is the same for every clip), and the
    // controller's view of it: max_m made non-decreasing along the levels (levelMaxErrors).
    LevelError levelError(uint32_t layer, uint32_t clip, uint32_t level) const noexcept {
        return errors_[layer][errorRow(layer, clip) + level];
    }
    const float* levelMaxErrors(uint32_t layer, uint32_t clip) const noexcept {
        return max_errors_[layer].data() + errorRow(layer, clip);
    }
    // What a level costs a frame, relative to full detail (the controller's cost-aware choice of
    // the update interval, screen_error.hpp): skeleton kept joints / joints (the pose work),
    // mesh level vertices / vertices (the skinning work); the two count alike. Null for the
    // motion layer: its levels' keys cost a pose about the same.
    const float* levelCosts(uint32_t layer, uint32_t clip) const noexcept {
        return layer == 2 ? nullptr : costs_[layer].data() + errorRow(layer, clip);
    }
    // Largest skinned vertex speed of `clip` at full detail (scene units per second of clip time).
    float vertexSpeed(uint32_t clip) const noexcept { return vertex_speed_[clip]; }
    // Distance from the model-space origin of the farthest skinned vertex in any pose the mesh
    // build sampled (the bind pose and every clip's): the radius of a sphere about a character's
    // position that holds it, in the type's own units (what a host's radius 0 stands for).
    float boundingRadius() const noexcept { return bounding_radius_; }
    // Bound on any skinned vertex's displacement at full detail between clip times a and b of
    // `clip` (scene units; the clip's drift profile, core/drift_profile.hpp): never more than
    // vertexSpeed(clip) * |b - a|, much less where the clip moves slowly. O(1), no allocation.
    float driftBetween(uint32_t clip, float a, float b) const noexcept;
    const float* driftProfile(uint32_t clip) const noexcept { return drift_prefix_.data() + size_t{clip} * kDriftProfileSize; }
    const Array<float>& driftProfiles() const noexcept { return drift_prefix_; }  // every clip's, clip-major
    // Bound on any skinned vertex's distance at clip time t from the pose EXTRAPOLATED linearly
    // through the poses at t0 and t1 (t0 != t1) of `clip` at motion level `level` (full
    // skeleton): |t - t1| times the velocity change around t1, weighted (the level's
    // velocity-change profile, core/drift_profile.hpp, which proves it). No allocation; O(bins
    // the three times span).
    float extrapolationDrift(uint32_t clip, uint32_t level, float t0, float t1, float t) const noexcept;
    const float* velocityChangeProfile(uint32_t clip, uint32_t level) const noexcept {
        return velocity_change_prefix_.data() + (size_t{clip} * level_count_[2] + level) * kDriftProfileSize;
    }
    const Array<float>& velocityChangeProfiles() const noexcept { return velocity_change_prefix_; }  // clip-major

    // Baked palettes of `clip` (baked_palettes.hpp; sample_count 0: not baked) and their bytes
    // over every clip. The baked level is the full skeleton at the clip's full keys: its error
    // (BakedClip::error) replaces the skeleton and motion layers' (docs/lod_control.md).
    const BakedClip& bakedClip(uint32_t clip) const noexcept { return baked_clips_[clip]; }
    bool baked(uint32_t clip) const noexcept { return baked_clips_[clip].sample_count > 0; }
    const Array<BakedClip>& bakedClips() const noexcept { return baked_clips_; }  // per clip
    uint64_t bakedBytes() const noexcept { return uint64_t{baked_rows_.size()} * sizeof(float); }
    uint64_t bakedBytes(uint32_t clip) const noexcept {
        return uint64_t{baked_clips_[clip].sample_count} * jointCount() * kBakedFloatsPerJoint * sizeof(float);
    }
    const float* bakedRows(uint32_t clip, uint32_t sample) const noexcept {
        return baked_rows_.data() +
               (size_t{baked_clips_[clip].first_sample} + sample) * jointCount() * kBakedFloatsPerJoint;
    }
    // The baked palette of a baked `clip` at playback `time` (wrapped as the pose path wraps it
    // when `loop`): jointCount() matrices. At a sample's key it is that sample's palette, bit for
    // bit. No allocation.
    void bakedPalette(uint32_t clip, float time, bool loop, Mat4* out) const noexcept;
    // The exact full-detail palette at `time` (level 0 of both layers, slerp: what the pose path
    // writes); `locals` and `model` are jointCount() scratch entries each. No allocation.
    void exactPalette(uint32_t clip, float time, bool loop, Transform* locals, Mat4* model, Mat4* out) const noexcept;

private:
    friend struct CacheAccess;  // the cache file (sdk/src/offline/cache_fields.hpp): every member

    String name_;    // not in the cache file: where this copy came from
    String source_;
    CharacterTypeOptions options_;
    float unit_metres_ = 1.0f;
    Skeleton skeleton_data_;
    Array<ClipInfo> clips_;
    SkeletonLod skeleton_;
    Array<ReducedSkeleton> reduced_;  // clip-major: [clip * skeleton_levels + level], hold window 0
    Array<ReducedSkeleton> window_reduced_;  // the other hold windows: [(clip * skeleton_levels + level) * (windows - 1) + window - 1]
    Array<ClipMotionLod> motion_;
    Array<uint8_t> motion_map_;       // clip-major: controller level -> index into motion_[clip].levels
    MeshLod mesh_;
    SharedMeshLevels shared_;
    Array<SkinningStream> streams_;   // [merge * mesh_levels + mesh level]; merge 0 = no joint removed
    Array<uint32_t> stream_merge_;    // clip-major: skeleton level -> its distinct joint merge
    Array<SkinningStream> vertex_streams_;  // [merge]: every vertex of mesh_.vertices
    uint32_t level_count_[3] = {1, 1, 1};
    Array<LevelError> errors_[3];  // per layer: [clip * levels + level] (mesh: [level])
    Array<float> max_errors_[3];   // the same rows, max_m non-decreasing
    Array<float> vertex_speed_;    // per clip
    float bounding_radius_ = 1.0f; // boundingRadius()
    Array<float> drift_prefix_;    // per clip: kDriftProfileSize prefix values (driftBetween)
    Array<float> velocity_change_prefix_;  // per clip and motion level: kDriftProfileSize prefix values (extrapolationDrift)
    Array<float> costs_[2];        // skeleton, mesh: the rows of errors_ (levelCosts)
    Array<uint32_t> compact_indices_;  // every shared level's compact index buffer, level after level
    Array<size_t> compact_offset_;     // per mesh level: its first entry in compact_indices_
    Array<BakedClip> baked_clips_;     // per clip
    Array<float> baked_rows_;          // every baked clip's samples, sample-major, joints x 12 floats each
    bool built_ = false;

    size_t errorRow(uint32_t layer, uint32_t clip) const noexcept {
        return layer == 1 ? 0 : static_cast<size_t>(clip) * level_count_[layer];
    }
    Result measureLevelErrors(const Asset& asset, const Logger& log);
    // character_type_compact.cpp: derived from shared_ and streams_ (not in the cache file:
    // recomputed by CacheAccess::markLoaded), after the check that every index of a shared
    // level is a vertex of its stream (cache_validate.cpp asks it of a loaded file).
    void buildCompactIndices();
    // baked_palettes.cpp: the baked palettes and their measured error (after measureLevelErrors).
    Result bakePalettes();
    bool sharedLevelsMatchStreams() const;
};

}  // namespace mlod
