// The C boundary: version checks, reading a desc's known prefix, and the catch-all that
// keeps every exception (std::bad_alloc from the host allocator, or a bug) out of C.
#pragma once
#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>

#include "mlod/core/log.hpp"
#include "mlod/mlod.h"

namespace mlod::capi {

// A desc from another major may have another layout: check this before reading anything
// but struct_size (which every desc of every version starts with).
inline bool sameMajorVersion(uint32_t header_version) noexcept {
    return MLOD_VERSION_GET_MAJOR(header_version) == MLOD_VERSION_MAJOR;
}

// VersionMismatch (logged, naming `function`) when header_version's major differs from
// the library's or its minor is newer.
Result checkHeaderVersion(uint32_t header_version, const Logger& log, const char* function) noexcept;

// Runs `body` (returning mlod::Result); an escaping std::bad_alloc becomes OutOfMemory,
// anything else Internal, each logged naming `function`.
template <class Body>
mlod_result guarded(const Logger& log, const char* function, Body&& body) noexcept {
    try {
        return static_cast<mlod_result>(body());
    } catch (const std::bad_alloc&) {
        logf(log, LogLevel::Error, "%s: out of memory (the allocator returned NULL)", function);
        return MLOD_ERROR_OUT_OF_MEMORY;
    } catch (...) {
        logf(log, LogLevel::Error, "%s: internal error (unexpected exception)", function);
        return MLOD_ERROR_INTERNAL;
    }
}

// Copies field `offset` of a caller struct of `size` bytes into `dst` when the field lies
// wholly inside the caller's prefix; otherwise leaves `dst` (zero) alone.
template <class Field>
void readPrefixField(const void* src, uint32_t size, size_t offset, Field& dst) noexcept {
    if (offset + sizeof(Field) <= size) std::memcpy(&dst, static_cast<const char*>(src) + offset, sizeof(Field));
}

// Writes a field into a caller struct of `size` bytes only when it fits wholly.
template <class Field>
void writePrefixField(void* dst, uint32_t size, size_t offset, const Field& value) noexcept {
    if (offset + sizeof(Field) <= size) std::memcpy(static_cast<char*>(dst) + offset, &value, sizeof(Field));
}

// An output struct argument: non-null with a struct_size of at least `minimal` (the prefix
// the call always writes). InvalidArgument, logged naming `function` and `name`, otherwise.
template <class Struct>
Result checkOutputStruct(const Logger& log, const char* function, const char* name, const Struct* out,
                         size_t minimal) noexcept {
    if (!out) return fail(log, Result::InvalidArgument, "%s: %s is NULL", function, name);
    if (out->struct_size < minimal)
        return fail(log, Result::InvalidArgument, "%s: %s->struct_size is %u (at least %zu; use MLOD_INIT)", function,
                    name, out->struct_size, minimal);
    return Result::Ok;
}

// The end of `field` in struct `Type`: the minimal struct_size that includes it.
#define MLOD_PREFIX_END(Type, field) (offsetof(Type, field) + sizeof(Type::field))
#define MLOD_READ_FIELD(src, size, dst, field) \
    ::mlod::capi::readPrefixField((src), (size), offsetof(std::remove_reference_t<decltype(dst)>, field), (dst).field)
#define MLOD_WRITE_FIELD(dst, field, value)                                                              \
    ::mlod::capi::writePrefixField((dst), (dst)->struct_size, offsetof(std::remove_pointer_t<decltype(dst)>, field), \
                                   static_cast<decltype((dst)->field)>(value))

}  // namespace mlod::capi
