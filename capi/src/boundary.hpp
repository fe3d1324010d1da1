// The C boundary: version checks, reading and writing versioned structs, and the catch-all that
// keeps every exception (std::bad_alloc from the host allocator, or a bug) out of C.
#pragma once
#include <cstddef>
#include <cstring>
#include <new>
#include <type_traits>

#include "desc_fields.hpp"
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
// anything else Internal, each logged naming `function` (and `subject`, the file, when known).
// The only catch in the library: the SDK below lets exceptions through to here.
template <class Body>
mlod_result guarded(const Logger& log, const char* function, const char* subject, Body&& body) noexcept {
    const char* sep = subject ? ": " : "";
    if (!subject) subject = "";
    try {
        return static_cast<mlod_result>(body());
    } catch (const std::bad_alloc&) {
        logf(log, LogLevel::Error, "%s: %s%sout of memory (the allocator returned NULL)", function, subject, sep);
        return MLOD_ERROR_OUT_OF_MEMORY;
    } catch (...) {
        logf(log, LogLevel::Error, "%s: %s%sinternal error (unexpected exception)", function, subject, sep);
        return MLOD_ERROR_INTERNAL;
    }
}

template <class Body>
mlod_result guarded(const Logger& log, const char* function, Body&& body) noexcept {
    return guarded(log, function, nullptr, static_cast<Body&&>(body));
}

// Copies field `offset` of a caller struct of `size` bytes into `dst` when the field lies
// wholly inside the caller's prefix; otherwise leaves `dst` (zero) alone. For the one field
// read before a desc is checked: its logger.
template <class Field>
void readPrefixField(const void* src, uint32_t size, size_t offset, Field& dst) noexcept {
    if (offset + sizeof(Field) <= size) std::memcpy(&dst, static_cast<const char*>(src) + offset, sizeof(Field));
}

// The end of `field` in struct `Type`: the minimal struct_size that includes it.
#define MLOD_PREFIX_END(Type, field) (offsetof(Type, field) + sizeof(Type::field))

// A caller's struct_size for a versioned struct: at least `minimal` (the prefix the call
// needs) and not ending inside a field (a field is read or written whole, or not at all).
// InvalidArgument, logged naming `function` and `name`, otherwise.
template <class T>
Result checkStructSize(const Logger& log, const char* function, const char* name, uint32_t size,
                       size_t minimal) noexcept {
    if (size < minimal)
        return fail(log, Result::InvalidArgument, "%s: %s->struct_size is %u (at least %zu; use MLOD_INIT)", function,
                    name, size, minimal);
    for (const FieldSpan& f : DescFields<T>::list)
        if (f.offset < size && size < f.end)
            return fail(log, Result::InvalidArgument, "%s: %s->struct_size is %u, which ends inside a field (use MLOD_INIT)",
                        function, name, size);
    return Result::Ok;
}

// Reads a versioned desc: the caller's struct_size prefix (what its header knew) is copied
// into `out`, which starts zeroed, so every field past it reads as zero ("default"). A newer
// caller's fields past ours are ignored. NULL, a size below `minimal` or one ending inside a
// field is refused (InvalidArgument, logged).
template <class T>
Result readDesc(const Logger& log, const char* function, const char* name, const T* in, size_t minimal,
                T& out) noexcept {
    out = T{};
    if (!in) return fail(log, Result::InvalidArgument, "%s: %s is NULL", function, name);
    const Result r = checkStructSize<T>(log, function, name, in->struct_size, minimal);
    if (!ok(r)) return r;
    std::memcpy(&out, in, in->struct_size < sizeof(T) ? in->struct_size : sizeof(T));
    return Result::Ok;
}

// Writes a versioned output: the fields of `value` that lie inside the caller's struct_size
// (its own struct_size untouched). NULL, a size below `minimal` or one ending inside a field
// is refused and nothing is written.
template <class T>
Result writeOutput(const Logger& log, const char* function, const char* name, T* out, size_t minimal,
                   const T& value) noexcept {
    if (!out) return fail(log, Result::InvalidArgument, "%s: %s is NULL", function, name);
    const uint32_t size = out->struct_size;
    const Result r = checkStructSize<T>(log, function, name, size, minimal);
    if (!ok(r)) return r;
    const size_t skip = sizeof(uint32_t);  // struct_size
    const size_t end = size < sizeof(T) ? size : sizeof(T);
    if (end > skip)
        std::memcpy(reinterpret_cast<char*>(out) + skip, reinterpret_cast<const char*>(&value) + skip, end - skip);
    return Result::Ok;
}

}  // namespace mlod::capi
