// Cutting a sequence of items with integer costs into contiguous jobs of about equal cost:
// the crowd's balanced job ranges (CrowdContext::jobRanges, docs/crowd.md "Threading").
#pragma once
#include <cstdint>

namespace mlod {

// Writes job_count ranges {first, count} (any struct with those two uint32_t fields) that
// cover [0, n) in order, each item exactly once; job j ends where the running cost is
// nearest (j + 1) * total / job_count, so an item goes to the job whose end it leaves nearer
// that target (a range may be empty). cost(i) is called twice per item and must return the
// same both times; the total must fit 64 bits and 1 <= job_count <= 2^32 - 1, so that
// (total % job_count) * (j + 1) < job_count^2 fits too. Deterministic; no allocation.
template <class Cost, class Range>
void splitByCost(uint32_t n, uint32_t job_count, Cost&& cost, Range* out) noexcept {
    uint64_t total = 0;
    for (uint32_t i = 0; i < n; ++i) total += cost(i);
    const uint64_t share = total / job_count, rest = total % job_count;
    auto target = [&](uint32_t j) { return share * (j + 1) + rest * (j + 1) / job_count; };
    uint32_t job = 0;
    out[0].first = 0;
    auto cut = [&](uint32_t at) {
        out[job].count = at - out[job].first;
        ++job;
        out[job].first = at;
    };
    uint64_t prefix = 0;
    for (uint32_t i = 0; i < n; ++i) {
        while (job + 1 < job_count && target(job) <= prefix) cut(i);  // the last item overshot: end here
        const uint64_t c = cost(i);
        // The item crosses the target: cut before it when that leaves the job nearer the target.
        while (job + 1 < job_count && target(job) < prefix + c && target(job) - prefix <= prefix + c - target(job))
            cut(i);
        prefix += c;
    }
    while (job + 1 < job_count) cut(n);
    out[job].count = n - out[job].first;
}

}  // namespace mlod
