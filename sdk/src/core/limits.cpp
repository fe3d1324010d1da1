#include "mlod/core/limits.hpp"

#include <algorithm>
#include <vector>

namespace mlod {

Result checkLimit(const Logger& log, const char* context, const char* what, double value, double limit,
                  const char* field) noexcept {
    if (!(value > limit)) return Result::Ok;
    return fail(log, Result::LimitExceeded, "%s: %.10g %s, more than the limit of %.10g (limits.%s)", context, value,
                what, limit, field);
}

uint32_t chainDepth(const int32_t* parents, uint32_t joint_count) {
    // Depth of each joint from its parent's (parents come first); one pass, no recursion.
    std::vector<uint32_t> depth(joint_count);
    uint32_t deepest = 0;
    for (uint32_t j = 0; j < joint_count; ++j) {
        const int32_t p = parents[j];
        depth[j] = p >= 0 && static_cast<uint32_t>(p) < j ? depth[static_cast<uint32_t>(p)] + 1 : 1;
        deepest = std::max(deepest, depth[j]);
    }
    return deepest;
}

}  // namespace mlod
