// The skeleton layer of one asset, built once at load: energies of every clip, the
// skeletal graph, and per clip (plus one for all clips together) the held pose of removed
// joints, a drop order and the measured error of each of its levels.
// Immutable after build(): share it between characters and threads. This is what a C
// wrapper holds per asset: extract (clip, threshold) into a ReducedSkeleton, then read
// kept joints, parents and remap from it, and evaluate a palette with skeleton_pose.hpp.
//
// Build cost, every stage O(joints) memory: energies O(joints * keys); held poses
// O(joints * keys); removal costs O(points * influences + joints * sampled keys) per clip;
// level errors O(levels * sampled keys * (joints + points * influences)) per clip, bounded
// by kMaxSkeletonLevels levels and the key sampling of skeleton_error.hpp.
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/held_pose.hpp"
#include "mlod/skeleton/joint_energy.hpp"
#include "mlod/skeleton/reduced_skeleton.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"

namespace mlod {

constexpr int32_t kAllClips = -1;  // clip index meaning "every clip together"

// How joints are ranked for removal. MeasuredCost (default): by the skinned displacement
// holding each joint causes (removal_cost.hpp); joints that move no vertex (nor do their
// descendants) go at the first level whatever their label, roots stay. Energy: the paper's
// order, MINOR joints by normalised energy (joint_energy.hpp).
enum class SkeletonOrder : uint8_t { MeasuredCost = 0, Energy = 1 };

struct SkeletonLodOptions {
    SkeletonHold hold = SkeletonHold::Fitted;         // the paper's mode: BindPose
    SkeletonOrder order = SkeletonOrder::MeasuredCost;  // the paper's mode: Energy
};

class SkeletonLod {
public:
    explicit SkeletonLod(MemoryResource* r = std::pmr::get_default_resource());

    // Builds from an asset that passed validateAsset. An asset without clips gets zero
    // energies (warning logged), holds the bind pose and still reduces. Allocates. On
    // failure the object is empty.
    Result build(const Asset& asset, const Logger& log) { return build(asset, SkeletonLodOptions{}, log); }
    Result build(const Asset& asset, const SkeletonLodOptions& options, const Logger& log);

    const SkeletonLodOptions& options() const noexcept { return options_; }
    const SkeletalGraph& graph() const noexcept { return graph_; }
    const JointEnergies& energies() const noexcept { return energies_; }
    uint32_t clipCount() const noexcept { return energies_.clip_count; }
    // Energies and drop order of a clip, or of all clips for kAllClips (energies: the max).
    // The clip index must be kAllClips or < clipCount().
    const float* clipEnergies(int32_t clip) const noexcept;
    const DropOrder& dropOrder(int32_t clip) const noexcept;
    // What the drop order of `clip` ranks by: the energies, or the measured removal costs
    // (mean squared metres summed over the points a joint moves).
    const float* removalCosts(int32_t clip) const noexcept;
    // The locals removed joints hold for `clip` (in `window` of holdWindows(): the Curve hold's
    // windows, holdWindow(); 0 for every other hold and for kAllClips, whose windows are equal).
    HeldPose heldPose(int32_t clip, uint32_t window = 0) const noexcept;
    // kHoldCurveKeys under SkeletonHold::Curve, else 1.
    uint32_t holdWindows() const noexcept { return options_.hold == SkeletonHold::Curve ? kHoldCurveKeys : 1u; }

    // Levels of a clip's drop order; level 0 keeps every joint.
    uint32_t levelCount(int32_t clip) const noexcept { return dropOrder(clip).levelCount(); }
    // Measured error of (clip, level) against full detail, over the clip's sampled keys
    // (kAllClips: over every clip's), see skeleton_error.hpp. Non-decreasing with the level;
    // level 0 is zero. A level past the last reads the last; the clip must be valid.
    LevelError levelError(int32_t clip, uint32_t level) const noexcept;

    // Looks up a clip by name: NotFound naming it (and the file) when the asset has none such.
    static Result findClip(const Asset& asset, const char* name, const Logger& log, int32_t& out_clip);

    // Validating extraction: InvalidArgument for a clip index out of range, a threshold
    // outside [0, 1] or NaN, a window not below holdWindows(), or an unsized `out`. No allocation.
    // Under Curve extract again when the window of the playing time changes (holdWindow).
    Result extract(int32_t clip, float threshold, ReducedSkeleton& out, const Logger& log,
                   uint32_t window = 0) const noexcept;
    // Unchecked: `clip` valid, level < levelCount(clip), window < holdWindows(), `out` resized. No allocation.
    void extractLevel(int32_t clip, uint32_t level, ReducedSkeleton& out, uint32_t window = 0) const noexcept;

private:
    friend struct CacheAccess;  // the type cache file (sdk/src/offline/cache_fields.hpp)
    void measureErrors(const Asset& asset);
    size_t slot(int32_t clip) const noexcept { return static_cast<size_t>(clip + 1); }

    SkeletonLodOptions options_;
    JointEnergies energies_;
    SkeletalGraph graph_;
    Array<DropOrder> orders_;       // [0]: all clips, [1 + c]: clip c
    Array<float> costs_;            // per order, jointCount() each: what it ranks by
    Array<Transform> held_trs_;     // per order and window (holdWindows()), jointCount() each
    Array<Mat4> held_matrix_;
    Array<uint8_t> held_similar_;
    Array<uint8_t> held_varies_;    // Curve only (else empty): per order, jointCount() each
    Array<LevelError> errors_;      // per order, its levels in a row
    Array<uint32_t> error_first_;   // per order: index of its level 0 in errors_
};

}  // namespace mlod
