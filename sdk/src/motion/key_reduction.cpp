#include "motion/key_reduction.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <vector>

#include "mlod/core/pose.hpp"
#include "mlod/motion/motion_error.hpp"

namespace mlod::motion_detail {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// PairEnergy: (a, b) is an adjacent pair. Deviation: b is the key, a and c its neighbours.
struct Entry {
    float cost;
    uint32_t track;
    uint32_t a, b, c;
};

struct Later {  // min-heap on cost; ties by track then key, so the order is deterministic
    bool operator()(const Entry& x, const Entry& y) const noexcept {
        if (x.cost != y.cost) return x.cost > y.cost;
        if (x.track != y.track) return x.track > y.track;
        return x.b > y.b;
    }
};

class Reducer {
public:
    Reducer(const FrameDistance& d, bool per_track, MergeCost cost, MemoryResource* r)
        : d_(d), per_track_(per_track), cost_(cost), n_(d.keyCount()),
          tracks_(per_track ? d.jointCount() : 1u), prev_(r), next_(r), kept_(r), prefix_(r), heap_(Later(), Array<Entry>(r)) {}

    void run(Array<Removal>& out) {
        out.clear();
        if (n_ < 3) return;
        const size_t total = static_cast<size_t>(tracks_) * n_;
        prev_.resize(total);
        next_.resize(total);
        kept_.assign(total, 1);
        for (uint32_t t = 0; t < tracks_; ++t)
            for (uint32_t k = 0; k < n_; ++k) {
                prev_[at(t, k)] = k == 0 ? kNone : k - 1;
                next_[at(t, k)] = k + 1 == n_ ? kNone : k + 1;
            }
        if (cost_ == MergeCost::PairEnergy) {
            // Path energy between two keys = difference of prefix sums of the one-step energies.
            prefix_.assign(total, 0.0);
            for (uint32_t t = 0; t < tracks_; ++t)
                for (uint32_t k = 1; k < n_; ++k) prefix_[at(t, k)] = prefix_[at(t, k - 1)] + step(t, k - 1, k);
            for (uint32_t t = 0; t < tracks_; ++t)
                for (uint32_t k = 0; k + 1 < n_; ++k) pushPair(t, k, k + 1);
        } else {
            for (uint32_t t = 0; t < tracks_; ++t)
                for (uint32_t k = 1; k + 1 < n_; ++k) pushKey(t, k - 1, k, k + 1);
        }
        out.reserve(static_cast<size_t>(tracks_) * (n_ - 2));
        while (!heap_.empty()) {
            const Entry e = heap_.top();
            heap_.pop();
            if (cost_ == MergeCost::PairEnergy) {
                if (!kept_[at(e.track, e.a)] || !kept_[at(e.track, e.b)] || next_[at(e.track, e.a)] != e.b) continue;
                remove(e.track, chooseFromPair(e.track, e.a, e.b), e.cost, out);
            } else {
                const size_t i = at(e.track, e.b);
                if (!kept_[i] || prev_[i] != e.a || next_[i] != e.c) continue;
                remove(e.track, e.b, e.cost, out);
            }
        }
    }

private:
    size_t at(uint32_t t, uint32_t k) const noexcept { return static_cast<size_t>(t) * n_ + k; }

    float step(uint32_t t, uint32_t a, uint32_t b) const noexcept {
        return per_track_ ? d_.jointStep(t, a, b) : d_.frameStep(a, b);
    }

    float deviation(uint32_t t, uint32_t p, uint32_t i, uint32_t n) const noexcept {
        if (cost_ == MergeCost::ModelSpace)
            return per_track_ ? d_.jointPointDeviation(t, p, i, n) : d_.framePointDeviation(p, i, n);
        return per_track_ ? d_.jointDeviation(t, p, i, n) : d_.frameDeviation(p, i, n);
    }

    // Largest deviation of any source key strictly between p and n from the p-n line.
    float spanDeviation(uint32_t t, uint32_t p, uint32_t n) const noexcept {
        float worst = 0.0f;
        for (uint32_t i = p + 1; i < n; ++i) worst = std::max(worst, deviation(t, p, i, n));
        return worst;
    }

    void pushPair(uint32_t t, uint32_t a, uint32_t b) {
        if (a == 0 && b == n_ - 1) return;  // the ends never merge
        const float cost = static_cast<float>(prefix_[at(t, b)] - prefix_[at(t, a)]);
        heap_.push(Entry{cost, t, a, b, kNone});
    }

    void pushKey(uint32_t t, uint32_t p, uint32_t k, uint32_t n) {
        heap_.push(Entry{spanDeviation(t, p, n), t, p, k, n});
    }

    // Of an adjacent pair, drop the key whose neighbours' line predicts the span best.
    uint32_t chooseFromPair(uint32_t t, uint32_t a, uint32_t b) const noexcept {
        if (a == 0) return b;
        if (b == n_ - 1) return a;
        const float without_a = spanDeviation(t, prev_[at(t, a)], b);
        const float without_b = spanDeviation(t, a, next_[at(t, b)]);
        return without_a < without_b ? a : b;
    }

    void remove(uint32_t t, uint32_t k, float cost, Array<Removal>& out) {
        const uint32_t p = prev_[at(t, k)], n = next_[at(t, k)];
        kept_[at(t, k)] = 0;
        next_[at(t, p)] = n;
        prev_[at(t, n)] = p;
        out.push_back(Removal{t, k, cost});
        if (cost_ == MergeCost::PairEnergy) {
            pushPair(t, p, n);
        } else {
            if (p != 0) pushKey(t, prev_[at(t, p)], p, n);
            if (n != n_ - 1) pushKey(t, p, n, next_[at(t, n)]);
        }
    }

    const FrameDistance& d_;
    bool per_track_;
    MergeCost cost_;
    uint32_t n_;
    uint32_t tracks_;
    Array<uint32_t> prev_, next_;
    Array<uint8_t> kept_;
    Array<double> prefix_;  // double: long clips sum thousands of small steps
    std::priority_queue<Entry, Array<Entry>, Later> heap_;
};

}  // namespace

void reduceKeys(const FrameDistance& distance, bool per_track, MergeCost cost, MemoryResource* r,
                Array<Removal>& out) {
    Reducer(distance, per_track, cost, r).run(out);
}

float mergePointDistance(const MotionTreeOptions& options, const Skeleton& skeleton) {
    if (options.point_distance > 0.0f) return options.point_distance;
    // The diagonal of the joints' bind positions' box: a size every skeleton has in its own units.
    const uint32_t n = skeleton.jointCount();
    std::vector<Mat4> model(n);
    if (n) localToModel(skeleton, skeleton.bind_local.data(), model.data());
    Vec3 lo(INFINITY), hi(-INFINITY);
    for (const Mat4& m : model) lo = glm::min(lo, Vec3(m[3])), hi = glm::max(hi, Vec3(m[3]));
    const float extent = n ? glm::length(hi - lo) : 0.0f;
    // One joint, or all at one point: no size to scale by, the metre default.
    return extent > 0.0f && isFinite(extent) ? extent * kPointDistanceOfExtent : kVirtualVertexMetres;
}

Result validateMergeOptions(const MotionTreeOptions& options, const Clip& clip, const char* what, const Logger& log) {
    if (options.cost != MergeCost::PairEnergy && options.cost != MergeCost::Deviation &&
        options.cost != MergeCost::ModelSpace)
        return fail(log, Result::InvalidArgument, "%s of clip '%s': unknown merge cost %u", what, clip.name.c_str(),
                    static_cast<unsigned>(options.cost));
    if (options.cost == MergeCost::ModelSpace && !(options.point_distance >= 0.0f && isFinite(options.point_distance)))
        return fail(log, Result::InvalidArgument, "%s of clip '%s': point distance %g is negative or not finite", what,
                    clip.name.c_str(), static_cast<double>(options.point_distance));
    return Result::Ok;
}

}  // namespace mlod::motion_detail
