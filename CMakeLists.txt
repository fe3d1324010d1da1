cmake_minimum_required(VERSION 3.25)
project(mlod VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Multi-layer run-time level of detail for crowds of skinned characters")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MLOD_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(MLOD_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(MLOD_BUILD_SAMPLES "Build the sample hosts" ${PROJECT_IS_TOP_LEVEL})
option(MLOD_FORCE_SCALAR "Use only the scalar reference kernels" OFF)
option(MLOD_BUILD_FUZZERS "Build the libFuzzer targets (clang; the fuzz preset)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(MlodModule)

find_package(glm REQUIRED)
# The sanitizer trees build at -O1, where clang leaves GLM's small templates out of line: a mat4
# product became a call plus a 128-byte checked memcpy of its result, half of the ASan+UBSan
# tests' time. GLM_FORCE_INLINE marks them always_inline (4.6-6.5x faster skeleton tests there,
# the same compile time); the instrumentation of every access is unchanged.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  add_compile_definitions(GLM_FORCE_INLINE)
endif()
find_package(TinyGLTF REQUIRED)

add_subdirectory(sdk)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/capi/CMakeLists.txt)
  add_subdirectory(capi)
endif()

if(MLOD_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
if(MLOD_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bindings/CMakeLists.txt)
  add_subdirectory(bindings)
endif()
if(MLOD_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
if(MLOD_BUILD_SAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/samples/CMakeLists.txt)
  add_subdirectory(samples)
endif()

include(MlodInstall OPTIONAL)
