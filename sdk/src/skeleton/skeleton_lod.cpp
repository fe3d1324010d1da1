#include "mlod/skeleton/skeleton_lod.hpp"

#include <algorithm>

#include "mlod/skeleton/removal_cost.hpp"
#include "mlod/skeleton/skeleton_error.hpp"

namespace mlod {
namespace {

void extractLevelOf(const void* context, uint32_t level, uint32_t window, ReducedSkeleton& out) {
    const auto& s = *static_cast<const std::pair<const SkeletonLod*, int32_t>*>(context);
    s.first->extractLevel(s.second, level, out, window);
}

}  // namespace

SkeletonLod::SkeletonLod(MemoryResource* r)
    : energies_(r), graph_(r), orders_(r), costs_(r), held_trs_(r), held_matrix_(r), held_similar_(r), held_varies_(r),
      errors_(r), error_first_(r) {}

Result SkeletonLod::build(const Asset& asset, const SkeletonLodOptions& options, const Logger& log) {
    options_ = options;
    orders_.clear();
    if (static_cast<uint32_t>(options.hold) >= kSkeletonHoldCount || static_cast<uint32_t>(options.order) > 1)
        return fail(log, Result::InvalidArgument, "skeleton LoD: unknown hold %u or order %u",
                    static_cast<unsigned>(options.hold), static_cast<unsigned>(options.order));
    Result r = graph_.build(asset.skeleton, log);
    if (ok(r)) r = computeJointEnergies(asset, log, energies_);
    const uint32_t clips = energies_.clip_count;
    const uint32_t n = asset.skeleton.jointCount();
    MemoryResource* resource = orders_.get_allocator().resource();
    if (ok(r)) {
        const size_t entries = static_cast<size_t>(clips + 1) * n;
        const uint32_t windows = holdWindows();
        held_trs_.resize(entries * windows);
        held_matrix_.resize(entries * windows);
        held_similar_.resize(entries * windows);
        held_varies_.assign(windows > 1 ? entries : 0, 0);
        costs_.resize(entries);
        ErrorPoints points(resource);
        Array<uint8_t> moves(n, resource), removable(n, resource);
        Array<float> unused_scores(resource);
        const bool fit = options.hold == SkeletonHold::Fitted || options.hold == SkeletonHold::Curve;
        if (options.order == SkeletonOrder::MeasuredCost || fit) buildErrorPoints(asset, points);
        if (options.order == SkeletonOrder::MeasuredCost) computeMovingJoints(asset, points, resource, moves.data());
        orders_.reserve(clips + 1);
        for (uint32_t o = 0; ok(r) && o <= clips; ++o) {
            const uint32_t first = o == 0 ? 0 : o - 1, count = o == 0 ? clips : 1;
            const size_t base = static_cast<size_t>(o) * n, held_base = base * windows;
            Transform* held_trs = held_trs_.data() + held_base;
            Mat4* held_matrix = held_matrix_.data() + held_base;
            for (uint32_t w = 0; w < windows; ++w)  // every window starts at the clip mean
                computeHeldPose(asset.skeleton, asset.clips.data() + first, count, options.hold, held_trs + w * n,
                                held_matrix + w * n, held_similar_.data() + held_base + w * n);
            float* cost = costs_.data() + base;
            RemovalOptions removal;
            removal.fit_hold = fit;
            // A phase is a clip's own: the order for every clip keeps one constant (its windows equal).
            removal.windows = count == 1 && options.order == SkeletonOrder::MeasuredCost &&
                                      asset.clips[first].key_count >= windows * kMinKeysPerHoldWindow
                                  ? windows
                                  : 1;
            removal.varies = windows > 1 ? held_varies_.data() + base : nullptr;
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
                for (uint32_t w = 1; w < windows && removal.windows == 1; ++w) {  // one constant in every window
                    std::copy(held_trs, held_trs + n, held_trs + w * n);
                    std::copy(held_matrix, held_matrix + n, held_matrix + w * n);
                }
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
                for (uint32_t w = 1; w < windows; ++w) {  // the paper's order: one constant in every window
                    std::copy(held_trs, held_trs + n, held_trs + w * n);
                    std::copy(held_matrix, held_matrix + n, held_matrix + w * n);
                }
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
        held_varies_.clear();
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
                           &source, resource, out, holdWindows());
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

HeldPose SkeletonLod::heldPose(int32_t clip, uint32_t window) const noexcept {
    const size_t n = graph_.jointCount(), base = (slot(clip) * holdWindows() + window) * n;
    return HeldPose{held_trs_.data() + base, held_matrix_.data() + base, held_similar_.data() + base,
                    held_varies_.empty() ? nullptr : held_varies_.data() + slot(clip) * n};
}

Result SkeletonLod::findClip(const Asset& asset, const char* name, const Logger& log, int32_t& out_clip) {
    const char* file = asset.source_path.empty() ? "(asset)" : asset.source_path.c_str();
    if (!name) return fail(log, Result::InvalidArgument, "%s: no clip name given", file);
    const int32_t c = asset.findClip(name);
    if (c < 0) return fail(log, Result::NotFound, "%s: no clip named '%s' (%zu clip(s))", file, name, asset.clips.size());
    out_clip = c;
    return Result::Ok;
}

Result SkeletonLod::extract(int32_t clip, float threshold, ReducedSkeleton& out, const Logger& log,
                            uint32_t window) const noexcept {
    if (orders_.empty()) return fail(log, Result::InvalidArgument, "skeleton LoD: extract before a successful build");
    if (clip != kAllClips && (clip < 0 || static_cast<uint32_t>(clip) >= clipCount()))
        return fail(log, Result::InvalidArgument, "skeleton LoD: clip index %d is out of range (%u clip(s))", clip,
                    clipCount());
    if (window >= holdWindows())
        return fail(log, Result::InvalidArgument, "skeleton LoD: hold window %u is out of range (%u window(s))", window,
                    holdWindows());
    return extractReducedSkeleton(graph_, dropOrder(clip), heldPose(clip, window), threshold, out, log);
}

void SkeletonLod::extractLevel(int32_t clip, uint32_t level, ReducedSkeleton& out, uint32_t window) const noexcept {
    extractReducedSkeleton(graph_, dropOrder(clip), heldPose(clip, window), level, out);
}

}  // namespace mlod
