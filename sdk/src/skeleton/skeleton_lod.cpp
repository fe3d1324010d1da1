#include "mlod/skeleton/skeleton_lod.hpp"

#include <algorithm>

#include "mlod/skeleton/skeleton_error.hpp"

namespace mlod {
namespace {

struct LevelSource {
    const SkeletalGraph* graph;
    const DropOrder* order;
};

void extractLevel(const void* context, uint32_t level, ReducedSkeleton& out) {
    const LevelSource& s = *static_cast<const LevelSource*>(context);
    extractReducedSkeleton(*s.graph, *s.order, level, out);
}

}  // namespace

SkeletonLod::SkeletonLod(MemoryResource* r)
    : energies_(r), graph_(r), orders_(r), errors_(r), error_first_(r) {}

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
        LevelSource source{&graph_, &orders_[o]};
        LevelError* out = errors_.data() + error_first_[o];
        measureLevelErrors(asset, graph_, points, levels, o == 0 ? 0 : o - 1, o == 0 ? clips : 1, extractLevel,
                           &source, out);
        makeNonDecreasing(out, levels);
    }
}

LevelError SkeletonLod::levelError(int32_t clip, uint32_t level) const noexcept {
    const size_t o = static_cast<size_t>(clip + 1);
    if (o >= error_first_.size()) return LevelError{};
    const uint32_t last = orders_[o].levelCount() - 1;
    return errors_[error_first_[o] + std::min(level, last)];
}

Result SkeletonLod::build(const Asset& asset, const Logger& log) {
    orders_.clear();
    Result r = graph_.build(asset.skeleton, log);
    if (ok(r)) r = computeJointEnergies(asset, log, energies_);
    const uint32_t clips = energies_.clip_count;
    if (ok(r)) {
        MemoryResource* resource = orders_.get_allocator().resource();
        orders_.reserve(clips + 1);
        for (uint32_t c = 0; c <= clips; ++c) orders_.emplace_back(resource);  // each order in the asset's resource
        r = orders_[0].build(graph_, energies_.max_over_clips.data(), log);
        for (uint32_t c = 0; ok(r) && c < clips; ++c) r = orders_[1 + c].build(graph_, energies_.clip(c), log);
    }
    if (ok(r)) measureErrors(asset);
    if (!ok(r)) {
        orders_.clear();
        errors_.clear();
        error_first_.clear();
        energies_ = JointEnergies(energies_.per_clip.get_allocator().resource());
        graph_ = SkeletalGraph(orders_.get_allocator().resource());
    }
    return r;
}

const float* SkeletonLod::clipEnergies(int32_t clip) const noexcept {
    return clip == kAllClips ? energies_.max_over_clips.data() : energies_.clip(static_cast<uint32_t>(clip));
}

const DropOrder& SkeletonLod::dropOrder(int32_t clip) const noexcept {
    return orders_[static_cast<size_t>(clip + 1)];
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
    return extractReducedSkeleton(graph_, dropOrder(clip), threshold, out, log);
}

}  // namespace mlod
