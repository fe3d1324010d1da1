#include "mlod/skeleton/skeleton_lod.hpp"

#include <algorithm>

#include "mlod/skeleton/removal_cost.hpp"
#include "mlod/skeleton/skeleton_error.hpp"

namespace mlod {
namespace {

void extractLevelOf(const void* context, uint32_t level, ReducedSkeleton& out) {
    const auto& s = *static_cast<const std::pair<const SkeletonLod*, int32_t>*>(context);
    s.first->extractLevel(s.second, level, out);
}

}  // namespace

SkeletonLod::SkeletonLod(MemoryResource* r)
    : energies_(r), graph_(r), orders_(r), costs_(r), held_trs_(r), held_matrix_(r), held_similar_(r), errors_(r),
      error_first_(r) {}

Result SkeletonLod::build(const Asset& asset, const SkeletonLodOptions& options, const Logger& log) {
    options_ = options;
    orders_.clear();
    Result r = graph_.build(asset.skeleton, log);
    if (ok(r)) r = computeJointEnergies(asset, log, energies_);
    const uint32_t clips = energies_.clip_count;
    const uint32_t n = asset.skeleton.jointCount();
    MemoryResource* resource = orders_.get_allocator().resource();
    if (ok(r)) {
        const size_t entries = static_cast<size_t>(clips + 1) * n;
        held_trs_.resize(entries);
        held_matrix_.resize(entries);
        held_similar_.resize(entries);
        costs_.resize(entries);
        ErrorPoints points(resource);
        Array<uint8_t> moves(n, resource), removable(n, resource);
        Array<float> unused_scores(resource);
        const bool fit = options.hold == SkeletonHold::Fitted;
        if (options.order == SkeletonOrder::MeasuredCost || fit) buildErrorPoints(asset, points);
        if (options.order == SkeletonOrder::MeasuredCost) computeMovingJoints(asset, points, resource, moves.data());
        orders_.reserve(clips + 1);
        for (uint32_t o = 0; ok(r) && o <= clips; ++o) {
            const uint32_t first = o == 0 ? 0 : o - 1, count = o == 0 ? clips : 1;
            const size_t base = static_cast<size_t>(o) * n;
            Transform* held_trs = held_trs_.data() + base;
            Mat4* held_matrix = held_matrix_.data() + base;
            computeHeldPose(asset.skeleton, asset.clips.data() + first, count, options.hold, held_trs, held_matrix,
                            held_similar_.data() + base);
            float* cost = costs_.data() + base;
            RemovalOptions removal;
            removal.fit_hold = fit;
            const uint8_t* mask = nullptr;
            if (options.order == SkeletonOrder::MeasuredCost) {
                // Roots and hubs (the branch points the topology needs) stay unless they move no vertex.
                for (uint32_t j = 0; j < n; ++j) {
                    const JointLabel label = graph_.label(j);
                    const bool hub = label == JointLabel::Major || label == JointLabel::Extreme;
                    removable[j] = asset.skeleton.parents[j] != kNoParent && (!hub || !moves[j]);
                }
                computeRemovalScores(asset, points, held_trs, held_matrix, removable.data(), first, count, removal,
                                     resource, cost);
                mask = removable.data();
            } else {
                const float* e = o == 0 ? energies_.max_over_clips.data() : energies_.clip(o - 1);
                std::copy(e, e + n, cost);
            }
            orders_.emplace_back(resource);  // each order in the asset's resource
            r = orders_.back().build(graph_, cost, log, mask);
            if (ok(r) && fit && options.order == SkeletonOrder::Energy) {
                // The paper's order with fitted holds: each joint fitted given the ones before it.
                const Array<uint16_t>& seq = orders_.back().order();
                for (uint32_t j = 0; j < n; ++j) removable[j] = 0;
                for (uint16_t j : seq) removable[j] = 1;
                removal.sequence = seq.data();
                removal.sequence_length = static_cast<uint32_t>(seq.size());
                unused_scores.resize(n);
                computeRemovalScores(asset, points, held_trs, held_matrix, removable.data(), first, count, removal,
                                     resource, unused_scores.data());
            }
        }
    }
    if (ok(r)) measureErrors(asset);
    if (!ok(r)) {
        orders_.clear();
        errors_.clear();
        error_first_.clear();
        costs_.clear();
        held_trs_.clear();
        held_matrix_.clear();
        held_similar_.clear();
        energies_ = JointEnergies(energies_.per_clip.get_allocator().resource());
        graph_ = SkeletalGraph(resource);
    }
    return r;
}

void SkeletonLod::measureErrors(const Asset& asset) {
    MemoryResource* resource = errors_.get_allocator().resource();
    ErrorPoints points(resource);
    buildErrorPoints(asset, points);
    const uint32_t clips = clipCount();
    error_first_.resize(orders_.size());
    errors_.clear();
    for (uint32_t o = 0; o < orders_.size(); ++o) {
        const uint32_t levels = orders_[o].levelCount();
        error_first_[o] = static_cast<uint32_t>(errors_.size());
        errors_.resize(errors_.size() + levels);
        const std::pair<const SkeletonLod*, int32_t> source{this, static_cast<int32_t>(o) - 1};
        LevelError* out = errors_.data() + error_first_[o];
        measureLevelErrors(asset, graph_, points, levels, o == 0 ? 0 : o - 1, o == 0 ? clips : 1, extractLevelOf,
                           &source, resource, out);
        makeNonDecreasing(out, levels);
    }
}

LevelError SkeletonLod::levelError(int32_t clip, uint32_t level) const noexcept {
    const size_t o = slot(clip);
    if (o >= error_first_.size()) return LevelError{};
    const uint32_t last = orders_[o].levelCount() - 1;
    return errors_[error_first_[o] + std::min(level, last)];
}

const float* SkeletonLod::clipEnergies(int32_t clip) const noexcept {
    return clip == kAllClips ? energies_.max_over_clips.data() : energies_.clip(static_cast<uint32_t>(clip));
}

const DropOrder& SkeletonLod::dropOrder(int32_t clip) const noexcept { return orders_[slot(clip)]; }

const float* SkeletonLod::removalCosts(int32_t clip) const noexcept {
    return costs_.data() + slot(clip) * graph_.jointCount();
}

HeldPose SkeletonLod::heldPose(int32_t clip) const noexcept {
    const size_t base = slot(clip) * graph_.jointCount();
    return HeldPose{held_trs_.data() + base, held_matrix_.data() + base, held_similar_.data() + base};
}

Result SkeletonLod::findClip(const Asset& asset, const char* name, const Logger& log, int32_t& out_clip) {
    const char* file = asset.source_path.empty() ? "(asset)" : asset.source_path.c_str();
    if (!name) return fail(log, Result::InvalidArgument, "%s: no clip name given", file);
    const int32_t c = asset.findClip(name);
    if (c < 0) return fail(log, Result::NotFound, "%s: no clip named '%s' (%zu clip(s))", file, name, asset.clips.size());
    out_clip = c;
    return Result::Ok;
}

Result SkeletonLod::extract(int32_t clip, float threshold, ReducedSkeleton& out, const Logger& log) const noexcept {
    if (orders_.empty()) return fail(log, Result::InvalidArgument, "skeleton LoD: extract before a successful build");
    if (clip != kAllClips && (clip < 0 || static_cast<uint32_t>(clip) >= clipCount()))
        return fail(log, Result::InvalidArgument, "skeleton LoD: clip index %d is out of range (%u clip(s))", clip,
                    clipCount());
    return extractReducedSkeleton(graph_, dropOrder(clip), heldPose(clip), threshold, out, log);
}

void SkeletonLod::extractLevel(int32_t clip, uint32_t level, ReducedSkeleton& out) const noexcept {
    extractReducedSkeleton(graph_, dropOrder(clip), heldPose(clip), level, out);
}

}  // namespace mlod
