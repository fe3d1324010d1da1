# Bindings over mlod.h (the shared library) only, each with its own tests. Every binding's
# test compares its struct declarations with the library's layout (tests/abi/print_layout.c)
# and runs the shared scenario, whose hash samples/host_c --checksum writes (docs/bindings.md).
# Not in sanitizer builds: an interpreter or runtime cannot load an ASan-instrumented
# library without preloading the sanitizer runtime.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  return()
endif()
set(MLOD_SCENARIO_CHECKSUM_FILE ${CMAKE_BINARY_DIR}/scenario_checksum.txt CACHE INTERNAL "bindings scenario hash")
# What every binding's test reads from its environment.
set(MLOD_BINDING_TEST_ENV
  "MLOD_LIBRARY=$<TARGET_FILE:mlod>"
  "MLOD_ASSETS=${PROJECT_SOURCE_DIR}/samples/assets"
  "MLOD_ABI_LAYOUT=${MLOD_ABI_LAYOUT_FILE}"
  "MLOD_SCENARIO_CHECKSUM=${MLOD_SCENARIO_CHECKSUM_FILE}")
set(MLOD_BINDING_TEST_FIXTURES "mlod_abi_layout;mlod_scenario_checksum")
add_subdirectory(python)
add_subdirectory(csharp)
add_subdirectory(rust)
