#include "host_hooks.hpp"

#include <cstdlib>
#include <new>

namespace mlod::capi {
namespace {

void* MLOD_CALL defaultAlloc(size_t size, size_t alignment, void*) {
#if defined(_WIN32)
    return _aligned_malloc(size, alignment);
#else
    if (alignment <= alignof(std::max_align_t)) return std::malloc(size);
    void* p = nullptr;
    if (alignment < sizeof(void*)) alignment = sizeof(void*);
    return posix_memalign(&p, alignment, size) == 0 ? p : nullptr;
#endif
}

void MLOD_CALL defaultFree(void* ptr, size_t, void*) {
#if defined(_WIN32)
    _aligned_free(ptr);
#else
    std::free(ptr);
#endif
}

void forwardLog(LogLevel level, const char* message, void* user_data) {
    const mlod_logger* host = static_cast<const mlod_logger*>(user_data);
    host->log(static_cast<mlod_log_level>(level), message, host->user_data);
}

static_assert(static_cast<int32_t>(LogLevel::Error) == MLOD_LOG_ERROR, "log levels must match mlod.h");
static_assert(static_cast<int32_t>(LogLevel::Warning) == MLOD_LOG_WARNING, "log levels must match mlod.h");
static_assert(static_cast<int32_t>(LogLevel::Info) == MLOD_LOG_INFO, "log levels must match mlod.h");

}  // namespace

bool resolveAllocator(const mlod_allocator& in, const Logger& log, const char* context, mlod_allocator& out) noexcept {
    if (!in.alloc && !in.free) {
        out = mlod_allocator{defaultAlloc, defaultFree, nullptr};
        return true;
    }
    if (!in.alloc || !in.free) {
        fail(log, Result::InvalidArgument, "%s: allocator.%s is set but allocator.%s is NULL (set both or neither)",
             context, in.alloc ? "alloc" : "free", in.alloc ? "free" : "alloc");
        return false;
    }
    out = in;
    return true;
}

void* allocateBytes(const mlod_allocator& a, size_t size, size_t alignment) noexcept {
    return a.alloc(size ? size : 1, alignment, a.user_data);
}

void freeBytes(const mlod_allocator& a, void* ptr, size_t size) noexcept {
    if (ptr) a.free(ptr, size ? size : 1, a.user_data);
}

void* HostMemoryResource::do_allocate(size_t bytes, size_t alignment) {
    void* p = allocateBytes(allocator_, bytes, alignment);
    if (!p) throw std::bad_alloc();
    return p;
}

void HostMemoryResource::do_deallocate(void* p, size_t bytes, size_t) { freeBytes(allocator_, p, bytes); }

Logger coreLogger(const mlod_logger* host) noexcept {
    Logger l;
    if (host && host->log) {
        l.fn = forwardLog;
        l.user_data = const_cast<mlod_logger*>(host);
    }
    return l;
}

}  // namespace mlod::capi
