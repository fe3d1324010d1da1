#include "mlod/core/log.hpp"

#include <cstdarg>
#include <cstdio>

namespace mlod {
namespace {

void vlog(const Logger& logger, LogLevel level, const char* format, va_list args) noexcept {
    if (!logger.fn) return;
    char buffer[1024];
    std::vsnprintf(buffer, sizeof(buffer), format, args);
    logger.fn(level, buffer, logger.user_data);
}

}  // namespace

void logf(const Logger& logger, LogLevel level, const char* format, ...) noexcept {
    va_list args;
    va_start(args, format);
    vlog(logger, level, format, args);
    va_end(args);
}

Result fail(const Logger& logger, Result code, const char* format, ...) noexcept {
    va_list args;
    va_start(args, format);
    vlog(logger, LogLevel::Error, format, args);
    va_end(args);
    return code;
}

}  // namespace mlod
