#include "mlod/core/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace mlod {

void assertionFailed(const char* condition, const char* file, int line) noexcept {
    std::fprintf(stderr, "mlod: internal assertion failed: %s (%s:%d)\n", condition, file, line);
    std::abort();
}

}  // namespace mlod
