// Internal invariants (a broken one is a bug in mlod, never bad input: bad input gets a
// Result and a message). MLOD_ASSERT is compiled in when NDEBUG is not defined (the debug
// and asan presets) or MLOD_ENABLE_ASSERTS is; it prints the condition and where, then
// aborts. Release builds compile it out, so it must not have side effects.
#pragma once

#if !defined(NDEBUG) || defined(MLOD_ENABLE_ASSERTS)
#define MLOD_ASSERTS_ENABLED 1
#define MLOD_ASSERT(cond) ((cond) ? static_cast<void>(0) : ::mlod::assertionFailed(#cond, __FILE__, __LINE__))
#else
#define MLOD_ASSERTS_ENABLED 0
#define MLOD_ASSERT(cond) static_cast<void>(0)
#endif

namespace mlod {

// Prints "mlod: internal assertion failed: COND (FILE:LINE)" to stderr and aborts.
[[noreturn]] void assertionFailed(const char* condition, const char* file, int line) noexcept;

}  // namespace mlod
