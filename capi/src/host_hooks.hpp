// Adapters from the host's C hooks (mlod_allocator, mlod_logger) to the core's
// std::pmr::memory_resource and mlod::Logger. Nothing global: each object keeps its own.
#pragma once
#include <memory_resource>

#include "mlod/core/log.hpp"
#include "mlod/mlod.h"

namespace mlod::capi {

// The host's allocator with the zero-means-malloc default filled in.
// Returns false (and logs, naming `context`) when only one of alloc/free is set.
bool resolveAllocator(const mlod_allocator& in, const Logger& log, const char* context, mlod_allocator& out) noexcept;

// Raw calls through a resolved allocator; zero sizes are passed as 1 so a NULL return
// always means failure. freeBytes must be told the same size.
void* allocateBytes(const mlod_allocator& a, size_t size, size_t alignment) noexcept;
void freeBytes(const mlod_allocator& a, void* ptr, size_t size) noexcept;

// The pmr view of a resolved allocator. do_allocate throws std::bad_alloc on NULL (the
// memory_resource contract); the C boundary turns that into MLOD_ERROR_OUT_OF_MEMORY.
class HostMemoryResource final : public std::pmr::memory_resource {
public:
    explicit HostMemoryResource(const mlod_allocator& allocator) noexcept : allocator_(allocator) {}
    const mlod_allocator& allocator() const noexcept { return allocator_; }

private:
    void* do_allocate(size_t bytes, size_t alignment) override;
    void do_deallocate(void* p, size_t bytes, size_t alignment) override;
    bool do_is_equal(const std::pmr::memory_resource& other) const noexcept override { return this == &other; }

    mlod_allocator allocator_;
};

// A core Logger that forwards to `host` (which must outlive it).
Logger coreLogger(const mlod_logger* host) noexcept;

}  // namespace mlod::capi
