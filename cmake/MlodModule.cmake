# One SDK module per folder: every .cpp in it, one static library, one job.
# Globbing (CONFIGURE_DEPENDS) keeps a new algorithm file from needing a CMake edit.
function(mlod_add_module name)
  cmake_parse_arguments(M "FUZZ_COVERAGE" "" "DIRS;DEPS;PRIVATE_DEPS;PRECOMPILE" ${ARGN})
  set(sources)
  foreach(dir IN LISTS M_DIRS)
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  if(NOT sources)
    # A module still being written: link-through only, so the rest configures.
    add_library(mlod_${name} INTERFACE)
    add_library(mlod::${name} ALIAS mlod_${name})
    target_link_libraries(mlod_${name} INTERFACE ${M_DEPS})
    return()
  endif()
  add_library(mlod_${name} STATIC ${sources})
  add_library(mlod::${name} ALIAS mlod_${name})
  target_include_directories(mlod_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/sdk/include>
    $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
  target_link_libraries(mlod_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  mlod_warnings(mlod_${name})
  # Floating point as written: the compiler may not fuse a multiply and an add the code keeps
  # apart, so a build with FMA enabled (-march=x86-64-v3, AArch64) makes the baseline build's
  # bits (the kernels' fused steps are explicit FMA intrinsics; the compact decode relies on
  # its separate multiplies and adds, simd.hpp decodeGroup).
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(mlod_${name} PRIVATE -ffp-contract=off)
  endif()
  # Heavy third-party headers (tinygltf pulls in nlohmann/json) are parsed once per module.
  if(M_PRECOMPILE)
    target_precompile_headers(mlod_${name} PRIVATE ${M_PRECOMPILE})
  endif()
  if(M_FUZZ_COVERAGE)
    mlod_fuzz_coverage(mlod_${name})
  endif()
  set_target_properties(mlod_${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

function(mlod_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wno-missing-field-initializers)
  endif()
endfunction()

# A C99 program over mlod.h only (C ABI tests, sample hosts): the shared library, libm,
# strict C99 with warnings as errors, so nothing past the header's promise compiles.
function(mlod_add_c99_executable target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE mlod::mlod)
  if(NOT WIN32)
    target_link_libraries(${target} PRIVATE m)
  endif()
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
  endif()
endfunction()

# libFuzzer's coverage feedback, in a tree that builds the fuzz targets (MLOD_BUILD_FUZZERS),
# on the code the fuzzers aim at only (the parsers, the C layer): the rest of the asan tree's
# tests stay free of per-comparison callbacks. The fuzz preset instruments everything.
function(mlod_fuzz_coverage target)
  if(MLOD_BUILD_FUZZERS AND NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
  endif()
endfunction()
# The same for some files of a module (call it from the directory that made the module).
function(mlod_fuzz_coverage_sources)
  if(MLOD_BUILD_FUZZERS AND NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
    set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
  endif()
endfunction()
