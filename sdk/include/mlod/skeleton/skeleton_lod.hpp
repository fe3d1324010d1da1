// The skeleton layer of one asset, built once at load: energies of every clip, the
// skeletal graph and a drop order per clip plus one for the max over all clips.
// Immutable after build(): share it between characters and threads. This is what a C
// wrapper holds per asset: extract (clip, threshold) into a ReducedSkeleton, then read
// kept joints, parents and remap from it, and evaluate a palette with skeleton_pose.hpp.
#pragma once
#include <cstdint>

#include "mlod/core/level_error.hpp"
#include "mlod/core/model.hpp"
#include "mlod/skeleton/joint_energy.hpp"
#include "mlod/skeleton/reduced_skeleton.hpp"
#include "mlod/skeleton/skeletal_graph.hpp"

namespace mlod {

constexpr int32_t kAllClips = -1;  // clip index meaning "the max energy over every clip"

class SkeletonLod {
public:
    explicit SkeletonLod(MemoryResource* r = std::pmr::get_default_resource());

    // Builds from an asset that passed validateAsset. An asset without clips gets zero
    // energies (warning logged) and still reduces. Allocates. On failure the object is empty.
    Result build(const Asset& asset, const Logger& log);

    const SkeletalGraph& graph() const noexcept { return graph_; }
    const JointEnergies& energies() const noexcept { return energies_; }
    uint32_t clipCount() const noexcept { return energies_.clip_count; }
    // Energies and drop order of a clip, or of the max over clips for kAllClips.
    // The clip index must be kAllClips or < clipCount().
    const float* clipEnergies(int32_t clip) const noexcept;
    const DropOrder& dropOrder(int32_t clip) const noexcept;

    // Levels of a clip's drop order (kAllClips: the max over clips); level 0 keeps every joint.
    uint32_t levelCount(int32_t clip) const noexcept { return dropOrder(clip).levelCount(); }
    // Measured error of (clip, level) against full detail, over the clip's sampled keys
    // (kAllClips: over every clip's), see skeleton_error.hpp. Non-decreasing with the level;
    // level 0 is zero. A level past the last reads the last; the clip must be valid.
    LevelError levelError(int32_t clip, uint32_t level) const noexcept;

    // Looks up a clip by name: NotFound naming it (and the file) when the asset has none such.
    static Result findClip(const Asset& asset, const char* name, const Logger& log, int32_t& out_clip);

    // Validating extraction: InvalidArgument for a clip index out of range, a threshold
    // outside [0, 1] or NaN, or an unsized `out`. No allocation.
    Result extract(int32_t clip, float threshold, ReducedSkeleton& out, const Logger& log) const noexcept;

private:
    void measureErrors(const Asset& asset);

    JointEnergies energies_;
    SkeletalGraph graph_;
    Array<DropOrder> orders_;  // [0]: all clips, [1 + c]: clip c
    Array<LevelError> errors_;      // per order, its levels in a row
    Array<uint32_t> error_first_;   // per order: index of its level 0 in errors_
};

}  // namespace mlod
