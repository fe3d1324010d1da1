// The budget in screen-error mode: demotion steps taken in order of projected error added
// per unit of cost saved (a greedy on the error/cost trade-off, as a rate-distortion
// optimizer would), from a binary heap over the characters kept in the caller's scratch.
#include <cmath>

#include "mlod/runtime/screen_error.hpp"

namespace mlod {
namespace {

struct Step {
    uint32_t to = 0;        // the next level that saves anything
    double pixels = 0.0;    // projected error it adds
    uint64_t saving = 0;    // cost it saves (0: no step left)
};

class Steps {
public:
    explicit Steps(const ErrorBudgetJob& job) : job_(job) {}
    uint32_t cost(uint32_t i, uint32_t l) const noexcept {
        return job_.level_costs[static_cast<size_t>(i) * job_.level_count + l];
    }
    float error(uint32_t i, uint32_t l) const noexcept {
        return job_.level_errors[static_cast<size_t>(i) * job_.level_count + l];
    }
    Step next(uint32_t i) const noexcept {
        Step s;
        const uint32_t from = job_.out_levels[i];
        for (uint32_t l = from + 1; l < job_.level_count; ++l)
            if (cost(i, l) < cost(i, from)) {
                s.to = l;
                s.saving = cost(i, from) - cost(i, l);
                const double de = static_cast<double>(error(i, l)) - error(i, from);
                s.pixels = (de > 0.0 ? de : 0.0) * job_.pixels_per_unit[i];
                break;
            }
        return s;
    }
    // a before b: less error per unit saved, then the larger saving, then the lower index.
    bool before(uint32_t a, uint32_t b) const noexcept {
        const Step sa = next(a), sb = next(b);
        const double lhs = sa.pixels * static_cast<double>(sb.saving);
        const double rhs = sb.pixels * static_cast<double>(sa.saving);
        if (lhs != rhs) return lhs < rhs;
        if (sa.saving != sb.saving) return sa.saving > sb.saving;
        return a < b;
    }

private:
    const ErrorBudgetJob& job_;
};

void siftDown(const Steps& steps, uint32_t* heap, uint32_t size, uint32_t at) noexcept {
    for (;;) {
        const uint32_t l = 2 * at + 1, r = l + 1;
        uint32_t best = at;
        if (l < size && steps.before(heap[l], heap[best])) best = l;
        if (r < size && steps.before(heap[r], heap[best])) best = r;
        if (best == at) return;
        const uint32_t t = heap[at];
        heap[at] = heap[best];
        heap[best] = t;
        at = best;
    }
}

}  // namespace

Result allocateErrorBudget(const ErrorBudgetJob& job, const Logger& log, LodBudgetReport* out_report) noexcept {
    if (job.level_count < 1 || job.level_count > kMaxLodLevels)
        return fail(log, Result::InvalidArgument, "error budget: level_count %u is outside 1..%u", job.level_count,
                    kMaxLodLevels);
    const uint32_t n = job.character_count;
    if (n > 0 && (!job.pixels_per_unit || !job.level_errors || !job.level_costs || !job.requested_levels ||
                  !job.scratch || !job.out_levels))
        return fail(log, Result::InvalidArgument, "error budget: null arrays for %u characters", n);
    for (uint32_t i = 0; i < n; ++i) {
        if (!(job.pixels_per_unit[i] >= 0.0f) || !std::isfinite(job.pixels_per_unit[i]))
            return fail(log, Result::InvalidArgument, "error budget: pixels_per_unit[%u] is not a finite value >= 0", i);
        if (job.requested_levels[i] >= job.level_count)
            return fail(log, Result::InvalidArgument, "error budget: requested_levels[%u] = %u is not below %u", i,
                        job.requested_levels[i], job.level_count);
        const size_t row = static_cast<size_t>(i) * job.level_count;
        for (uint32_t l = 1; l < job.level_count; ++l) {
            if (job.level_costs[row + l] > job.level_costs[row + l - 1] ||
                !(job.level_errors[row + l] >= job.level_errors[row + l - 1]))
                return fail(log, Result::InvalidArgument,
                            "error budget: character %u: costs must not grow and errors must not shrink with the level",
                            i);
        }
    }
    const uint32_t coarsest = job.level_count - 1;
    uint64_t total = 0, floor_total = 0;
    for (uint32_t i = 0; i < n; ++i) {
        const size_t row = static_cast<size_t>(i) * job.level_count;
        job.out_levels[i] = job.requested_levels[i];
        total += job.level_costs[row + job.requested_levels[i]];
        floor_total += job.level_costs[row + coarsest];
    }
    LodBudgetReport report;
    if (floor_total > job.budget) {
        for (uint32_t i = 0; i < n; ++i) {
            report.demoted_count += job.out_levels[i] != coarsest ? 1u : 0u;
            job.out_levels[i] = static_cast<uint8_t>(coarsest);
        }
        report.total_cost = floor_total;
        report.feasible = false;
        if (out_report) *out_report = report;
        return fail(log, Result::InvalidArgument,
                    "error budget: %llu cannot be met (all %u characters at the coarsest level cost %llu); all set to "
                    "the coarsest level",
                    static_cast<unsigned long long>(job.budget), n, static_cast<unsigned long long>(floor_total));
    }
    if (total > job.budget) {
        const Steps steps(job);
        uint32_t size = 0;
        for (uint32_t i = 0; i < n; ++i)
            if (steps.next(i).saving > 0) job.scratch[size++] = i;
        for (uint32_t k = size / 2; k-- > 0;) siftDown(steps, job.scratch, size, k);
        while (total > job.budget && size > 0) {
            const uint32_t i = job.scratch[0];
            const Step s = steps.next(i);
            if (job.out_levels[i] == job.requested_levels[i]) ++report.demoted_count;
            total -= s.saving;
            job.out_levels[i] = static_cast<uint8_t>(s.to);
            if (steps.next(i).saving == 0) job.scratch[0] = job.scratch[--size];
            siftDown(steps, job.scratch, size, 0);
        }
    }
    report.total_cost = total;
    if (out_report) *out_report = report;
    return Result::Ok;
}

}  // namespace mlod
