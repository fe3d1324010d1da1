// Logger hook: the host's reentrant callback. Formatting uses a stack buffer, so
// logging never allocates (it may be called from per-frame code).
#pragma once
#include "mlod/core/result.hpp"

namespace mlod {

enum class LogLevel : int32_t { Error = 0, Warning = 1, Info = 2 };

struct Logger {
    void (*fn)(LogLevel level, const char* message, void* user_data) = nullptr;
    void* user_data = nullptr;
};

// printf-style; truncates at 1 KiB. Silent when logger.fn is null.
void logf(const Logger& logger, LogLevel level, const char* format, ...) noexcept
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

// Logs an error and returns its code, so a failing path reads `return fail(log, Result::X, ...)`.
Result fail(const Logger& logger, Result code, const char* format, ...) noexcept
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

}  // namespace mlod
