// Balanced job ranges (docs/crowd.md, "Threading"): a frame's slots cut into contiguous
// ranges of about equal estimated cost, so a host's N jobs finish together whatever the
// spawn order (near-to-far spawns put all the expensive slots in the first half).
#include <cstdint>

#include "mlod/runtime/crowd_context.hpp"

namespace mlod {

namespace {

constexpr uint32_t kSkeleton = static_cast<uint32_t>(LodLayer::Skeleton);
constexpr uint32_t kMesh = static_cast<uint32_t>(LodLayer::Mesh);

// The cost model, in about a nanosecond each on an AVX2 core (measured on CesiumMan:
// BM_CrowdPose, BM_Skinning, and BM_CrowdHost's per-call times out of cache: 1.1 us for an
// 87-vertex level, 8.9 us for 3273 vertices). Only the ratios matter: they weigh a slot's work.
constexpr uint64_t kUpdateCheck = 25;      // update_range on a live slot: is it due?
constexpr uint64_t kOutputCheck = 50;      // the host's outputs of a live slot: its LoD, is it re-posed?
constexpr uint64_t kPosing = 100;          // a re-posing's fixed part
constexpr uint64_t kPerKeptJoint = 20;     // sampling and local-to-model, per kept joint
constexpr uint64_t kPerPaletteJoint = 5;   // the palette is written for every joint
constexpr uint64_t kSkinCall = 200;        // one skin() call ...
constexpr uint64_t kPerPaletteJointRead = 20;  // ... and its palette, read back from memory after the
                                               // barrier (a coarse level's call is mostly this)
constexpr uint64_t kSkinnedVertexX2 = 2;   // SIMD stream, in half units: a vertex written ...
constexpr uint64_t kInfluenceSlotX2 = 1;   // ... and an influence slot read
constexpr uint64_t kPerListVertex = 2;     // Incremental mode: SIMD over the active vertices (skinSelectedWith)

}  // namespace

uint64_t CrowdContext::slotCost(uint32_t slot, uint32_t phases) const noexcept {
    if (slot >= slots_.size() || !slots_[slot].alive) return 0;
    if (phases == 0) phases = kCrowdJobUpdate | kCrowdJobSkin;
    const Slot& s = slots_[slot];
    const bool posed = posedThisFrame(slot);
    const CharacterType& type = typeOf(s);
    uint64_t cost = 0;
    if (phases & kCrowdJobUpdate) {
        cost += kUpdateCheck;
        if (posed)
            cost += kPosing + kPerKeptJoint * type.reducedSkeleton(s.clip, s.level[kSkeleton]).kept_count +
                    kPerPaletteJoint * type.jointCount();
    }
    if (phases & kCrowdJobSkin) {
        cost += kOutputCheck;
        if (!posed) return cost;
        cost += kSkinCall + kPerPaletteJointRead * type.jointCount();
        if (mesh_states_.empty()) {
            const SkinningStream& stream = type.levelStream(s.clip, s.level[kSkeleton], s.level[kMesh]);
            cost += (kSkinnedVertexX2 * stream.vertexCount() + kInfluenceSlotX2 * stream.slotCount()) / 2;
        } else {
            // The record level follows alpha between shared levels: its shared level's vertices
            // are the estimate (the state itself moves only during updateRange).
            cost += kPerListVertex * type.levelVertexCount(s.level[kMesh]);
        }
    }
    return cost;
}

Result CrowdContext::checkJobRanges(uint32_t phases, uint32_t job_count, bool has_output) const noexcept {
    if (!created_) return fail(log_, Result::InvalidHandle, "crowd context: not created");
    if (!has_output) return fail(log_, Result::InvalidArgument, "crowd job ranges: output is null");
    if (job_count < 1 || job_count > kMaxCrowdJobs)
        return fail(log_, Result::InvalidArgument, "crowd job ranges: %u jobs (1..%u)", job_count, kMaxCrowdJobs);
    if (phases & ~(kCrowdJobUpdate | kCrowdJobSkin))
        return fail(log_, Result::InvalidArgument, "crowd job ranges: unknown phase bits 0x%x", phases);
    return Result::Ok;
}

}  // namespace mlod
