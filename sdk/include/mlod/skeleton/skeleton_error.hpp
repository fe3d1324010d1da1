// Measured error of every level of a drop order (issue 10): the skinned-vertex
// displacement, model-space metres, of the level's reduced skeleton against full detail,
// over sampled keys of the clip(s), as max and RMS (mlod::LevelError).
//
// Points: the mesh's distinct skinned vertices through their weights (a seam's copies, equal in
// position, joints and weights, count once); an asset without a mesh measures its joint
// positions instead (each a point on its own joint), so BVH skeletons get errors too.
// Cost, bounded: O(levels * keys * (joints + points * influences)) with at most
// kMaxErrorKeysPerClip keys per clip, fewer (evenly spaced, at least 2) when that product
// would exceed kErrorWorkBudget. Memory: O(joints + points). Build time only (allocates).
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/log.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/reduced_skeleton.hpp"

namespace mlod {

constexpr uint32_t kMaxErrorKeysPerClip = 64;
constexpr uint64_t kErrorWorkBudget = uint64_t{1} << 25;  // levels * keys * (joints + point influences)

// The points errors are measured on, in bind (model) space, with up to kMaxInfluences
// influences each (zero-padded): the mesh's vertices, each distinct (position, joints, weights)
// once, or the joints' bind positions.
struct ErrorPoints {
    explicit ErrorPoints(MemoryResource* r = std::pmr::get_default_resource())
        : positions(r), joints(r), weights(r) {}

    uint32_t slots = 0;  // influence slots used per point (<= kMaxInfluences)
    Array<Vec3> positions;
    Array<uint16_t> joints;  // [point * kMaxInfluences + s]
    Array<float> weights;

    uint32_t count() const noexcept { return static_cast<uint32_t>(positions.size()); }
};

// Fills `out` from the asset (mesh vertices, else joint bind positions). Allocates.
void buildErrorPoints(const Asset& asset, ErrorPoints& out);

// The keys measured for one clip: evenly spaced key indices (all of them when few enough).
// `levels` and `point_influences` size the work budget. Writes at most kMaxErrorKeysPerClip
// indices to out_keys and returns how many.
uint32_t errorSampleKeys(const Clip& clip, uint32_t levels, uint32_t joints, uint64_t point_influences,
                         uint32_t clip_share, uint32_t* out_keys) noexcept;

// Fills one entry per level (reduced skeletons from `extract`), over the
// clips [clip_first, clip_first + clip_count) of the asset. out[level] is the error of that
// level alone (not yet made monotone). Allocates scratch.
// extract(context, level, window, out) fills `out` (sized for the skeleton) with that level in
// the hold window of the measured key (holdWindow with `windows`, 1 for a constant hold).
using ExtractLevelFn = void (*)(const void* context, uint32_t level, uint32_t window, ReducedSkeleton& out);
void measureLevelErrors(const Asset& asset, const SkeletalGraph& graph, const ErrorPoints& points,
                        uint32_t level_count, uint32_t clip_first, uint32_t clip_count, ExtractLevelFn extract,
                        const void* extract_context, MemoryResource* scratch, LevelError* out, uint32_t windows = 1);

// Makes errors non-decreasing with the level (each becomes the max of itself and every finer
// level's): a conservative bound, so a coarser level never reports less than a finer one.
void makeNonDecreasing(LevelError* errors, uint32_t count) noexcept;

}  // namespace mlod
