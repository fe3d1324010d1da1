// MLOD_TEST_UNDER_ASAN: 1 when AddressSanitizer instruments this build. gcc says so with
// __SANITIZE_ADDRESS__, clang only through __has_feature (the asan preset is clang).
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define MLOD_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MLOD_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef MLOD_TEST_UNDER_ASAN
#define MLOD_TEST_UNDER_ASAN 0
#endif
