#include "mlod/core/result.hpp"

namespace mlod {

const char* resultString(Result r) noexcept {
    switch (r) {
        case Result::Ok: return "ok";
        case Result::InvalidArgument: return "invalid argument";
        case Result::InvalidHandle: return "invalid handle";
        case Result::OutOfMemory: return "out of memory";
        case Result::VersionMismatch: return "version mismatch between header and library";
        case Result::FileNotFound: return "file not found";
        case Result::IoError: return "i/o error";
        case Result::InvalidFormat: return "invalid file format";
        case Result::InvalidData: return "invalid data";
        case Result::Unsupported: return "unsupported feature";
        case Result::NotFound: return "not found";
        case Result::LimitExceeded: return "limit exceeded";
        case Result::CallOrder: return "call out of order";
        case Result::Internal: return "internal error";
    }
    return "unknown result code";
}

}  // namespace mlod
