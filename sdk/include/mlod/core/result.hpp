// Result codes shared by the C++ core and the C ABI (values equal the MLOD_* codes in mlod.h).
#pragma once
#include <cstdint>

namespace mlod {

enum class Result : int32_t {
    Ok = 0,
    InvalidArgument = -1,  // a caller passed a value outside the documented domain
    InvalidHandle = -2,    // stale, forged or null handle
    OutOfMemory = -3,
    VersionMismatch = -4,  // header and library disagree
    FileNotFound = -5,     // missing path, or a directory where a file was expected
    IoError = -6,          // the file exists but could not be read
    InvalidFormat = -7,    // not a well-formed file of its kind (magic, syntax, truncation)
    InvalidData = -8,      // well-formed, but the content breaks an invariant (indices, NaN, weights)
    Unsupported = -9,      // valid but uses a feature mlod does not handle
    NotFound = -10,        // a named item (clip, joint) does not exist
    LimitExceeded = -11,   // a fixed capacity is full or an input passes a configured limit
    CallOrder = -12,       // a call out of its documented order (update before begin_frame)
    Internal = -100,
};

const char* resultString(Result r) noexcept;

inline bool ok(Result r) noexcept { return r == Result::Ok; }

}  // namespace mlod
