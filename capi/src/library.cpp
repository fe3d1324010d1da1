// Library-wide calls: versions and result strings; the checks that mlod.h and the core agree.
#include "boundary.hpp"
#include "mlod/core/result.hpp"

#ifndef MLOD_LIBRARY_VERSION_MAJOR
#error "capi/CMakeLists.txt passes the project version as MLOD_LIBRARY_VERSION_*"
#endif

static_assert(MLOD_VERSION_MAJOR == MLOD_LIBRARY_VERSION_MAJOR && MLOD_VERSION_MINOR == MLOD_LIBRARY_VERSION_MINOR &&
                  MLOD_VERSION_PATCH == MLOD_LIBRARY_VERSION_PATCH,
              "mlod.h's MLOD_VERSION_* must equal project(VERSION) in the top CMakeLists.txt");

#define MLOD_SAME_CODE(c, r) static_assert((c) == static_cast<int32_t>(mlod::Result::r), #c " must equal mlod::Result::" #r)
MLOD_SAME_CODE(MLOD_OK, Ok);
MLOD_SAME_CODE(MLOD_ERROR_INVALID_ARGUMENT, InvalidArgument);
MLOD_SAME_CODE(MLOD_ERROR_INVALID_HANDLE, InvalidHandle);
MLOD_SAME_CODE(MLOD_ERROR_OUT_OF_MEMORY, OutOfMemory);
MLOD_SAME_CODE(MLOD_ERROR_VERSION_MISMATCH, VersionMismatch);
MLOD_SAME_CODE(MLOD_ERROR_FILE_NOT_FOUND, FileNotFound);
MLOD_SAME_CODE(MLOD_ERROR_IO, IoError);
MLOD_SAME_CODE(MLOD_ERROR_INVALID_FORMAT, InvalidFormat);
MLOD_SAME_CODE(MLOD_ERROR_INVALID_DATA, InvalidData);
MLOD_SAME_CODE(MLOD_ERROR_UNSUPPORTED, Unsupported);
MLOD_SAME_CODE(MLOD_ERROR_NOT_FOUND, NotFound);
MLOD_SAME_CODE(MLOD_ERROR_LIMIT_EXCEEDED, LimitExceeded);
MLOD_SAME_CODE(MLOD_ERROR_CALL_ORDER, CallOrder);
MLOD_SAME_CODE(MLOD_ERROR_INTERNAL, Internal);
#undef MLOD_SAME_CODE

namespace mlod::capi {

Result checkHeaderVersion(uint32_t header_version, const Logger& log, const char* function) noexcept {
    const uint32_t major = MLOD_VERSION_GET_MAJOR(header_version);
    const uint32_t minor = MLOD_VERSION_GET_MINOR(header_version);
    if (major == MLOD_VERSION_MAJOR && minor <= MLOD_VERSION_MINOR) return Result::Ok;
    return fail(log, Result::VersionMismatch,
                "%s: compiled against mlod.h %u.%u.%u but the library is %u.%u.%u (%s)", function, major, minor,
                MLOD_VERSION_GET_PATCH(header_version), MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR, MLOD_VERSION_PATCH,
                major != MLOD_VERSION_MAJOR ? "the major version is the ABI and must match"
                                            : "the header is newer than the library");
}

}  // namespace mlod::capi

extern "C" {

MLOD_API uint32_t MLOD_CALL mlod_get_version(void) { return MLOD_HEADER_VERSION; }

MLOD_API const char* MLOD_CALL mlod_result_string(mlod_result result) {
    return mlod::resultString(static_cast<mlod::Result>(result));
}

}  // extern "C"
