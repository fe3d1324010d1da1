// Per-frame cost budget handed out by significance (in the spirit of Unreal's Animation
// Budget Allocator): start from the requested levels, then demote the least significant
// characters first, each only as far as the remaining excess requires.
#include <algorithm>

#include "mlod/runtime/lod_control.hpp"

namespace mlod {
namespace {

uint32_t requestedLevel(const LodBudgetJob& job, uint32_t i) noexcept {
    return job.requested_levels ? job.requested_levels[i] : 0u;
}

uint32_t costAt(const LodBudgetJob& job, uint32_t i, uint32_t level) noexcept {
    return job.level_costs[static_cast<size_t>(i) * job.level_count + level];
}

}  // namespace

Result validateLodBudgetJob(const LodBudgetJob& job, const Logger& log) noexcept {
    if (job.level_count < 1 || job.level_count > kMaxLodLevels) {
        return fail(log, Result::InvalidArgument, "lod budget: level_count %u is outside 1..%u", job.level_count,
                    kMaxLodLevels);
    }
    if (job.character_count == 0) return Result::Ok;
    if (!job.significance || !job.level_costs || !job.scratch || !job.out_levels) {
        return fail(log, Result::InvalidArgument,
                    "lod budget: significance, level_costs, scratch and out_levels must be non-null for %u characters",
                    job.character_count);
    }
    for (uint32_t i = 0; i < job.character_count; ++i) {
        if (!isFinite(job.significance[i])) {
            return fail(log, Result::InvalidArgument, "lod budget: significance[%u] is not finite", i);
        }
        if (requestedLevel(job, i) >= job.level_count) {
            return fail(log, Result::InvalidArgument, "lod budget: requested_levels[%u] = %u is not below level_count %u",
                        i, requestedLevel(job, i), job.level_count);
        }
        for (uint32_t l = 1; l < job.level_count; ++l) {
            if (costAt(job, i, l) > costAt(job, i, l - 1)) {
                return fail(log, Result::InvalidArgument,
                            "lod budget: level_costs of character %u grow from level %u to %u (must not increase)", i,
                            l - 1, l);
            }
        }
    }
    return Result::Ok;
}

Result allocateLodBudget(const LodBudgetJob& job, const Logger& log, LodBudgetReport* out_report) noexcept {
    const Result valid = validateLodBudgetJob(job, log);
    if (valid != Result::Ok) return valid;
    const uint32_t n = job.character_count;
    const uint32_t coarsest = job.level_count - 1;

    uint64_t total = 0;
    uint64_t floor_total = 0;  // everyone at the coarsest level: the cheapest possible frame
    for (uint32_t i = 0; i < n; ++i) {
        job.out_levels[i] = static_cast<uint8_t>(requestedLevel(job, i));
        total += costAt(job, i, requestedLevel(job, i));
        floor_total += costAt(job, i, coarsest);
    }

    LodBudgetReport report;
    if (floor_total > job.budget) {
        for (uint32_t i = 0; i < n; ++i) job.out_levels[i] = static_cast<uint8_t>(coarsest);
        report.total_cost = floor_total;
        report.feasible = false;
        for (uint32_t i = 0; i < n; ++i) report.demoted_count += requestedLevel(job, i) != coarsest ? 1u : 0u;
        if (out_report) *out_report = report;
        return fail(log, Result::InvalidArgument,
                    "lod budget: %llu cannot be met (all %u characters at the coarsest level cost %llu); all set to "
                    "the coarsest level",
                    static_cast<unsigned long long>(job.budget), n, static_cast<unsigned long long>(floor_total));
    }

    if (total > job.budget) {
        // Least significant first; equal significance: higher index first (a strict total order,
        // so std::sort, which never allocates, is deterministic here).
        for (uint32_t i = 0; i < n; ++i) job.scratch[i] = i;
        const float* sig = job.significance;
        std::sort(job.scratch, job.scratch + n, [sig](uint32_t a, uint32_t b) {
            return sig[a] != sig[b] ? sig[a] < sig[b] : a > b;
        });
        for (uint32_t k = 0; k < n && total > job.budget; ++k) {
            const uint32_t i = job.scratch[k];
            const uint32_t from = job.out_levels[i];
            uint32_t level = from;
            // Costs are non-increasing, so the first level that fits is the finest one that does.
            while (level < coarsest && total - costAt(job, i, from) + costAt(job, i, level) > job.budget) ++level;
            total = total - costAt(job, i, from) + costAt(job, i, level);
            job.out_levels[i] = static_cast<uint8_t>(level);
            if (level != from) ++report.demoted_count;
        }
    }
    report.total_cost = total;
    if (out_report) *out_report = report;
    return Result::Ok;
}

}  // namespace mlod
