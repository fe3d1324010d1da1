# Catch2 (Debian's 2.13) suites, one binary per area so each layer builds and fails alone.
include(Catch)

add_library(mlod_catch_main OBJECT support/catch_main.cpp)
# Catch2's runner is third-party code: the sanitizer trees build it uninstrumented (a third of
# its compile; the tests' own code stays instrumented).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=" AND CMAKE_CXX_COMPILER_ID MATCHES "Clang|GNU")
  target_compile_options(mlod_catch_main PRIVATE -fno-sanitize=all)
endif()
target_link_libraries(mlod_catch_main PUBLIC Catch2::Catch2)

file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
list(FILTER support_sources EXCLUDE REGEX "catch_main\\.cpp$")
add_library(mlod_test_support STATIC ${support_sources})
target_include_directories(mlod_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mlod_test_support PUBLIC mlod::core)
target_compile_definitions(mlod_test_support PUBLIC
  MLOD_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
mlod_warnings(mlod_test_support)

function(mlod_add_test_suite area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(mlod_tests_${area} ${sources})
  target_link_libraries(mlod_tests_${area} PRIVATE mlod_catch_main mlod_test_support ${ARGN})
  # Catch2's single header is the bulk of every test file's compile time.
  target_precompile_headers(mlod_tests_${area} PRIVATE <catch2/catch.hpp>)
  mlod_warnings(mlod_tests_${area})
  catch_discover_tests(mlod_tests_${area} TEST_PREFIX "${area}: " PROPERTIES ${mlod_suite_properties_${area}})
endfunction()

# Default types of the bundled assets are cooked once per ctest run and loaded by later test
# processes (tests/runtime/cooked_test_types.hpp). The fixture empties the directory at the
# start of every run, so no cooked copy outlives the code that built it.
set(mlod_cooked_types_dir ${CMAKE_CURRENT_BINARY_DIR}/cooked_types)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/empty_cooked_types.cmake
  "file(REMOVE_RECURSE \"${mlod_cooked_types_dir}\")\nfile(MAKE_DIRECTORY \"${mlod_cooked_types_dir}\")\n")
add_test(NAME "cooked test types: emptied for this run" COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_BINARY_DIR}/empty_cooked_types.cmake)
set_tests_properties("cooked test types: emptied for this run" PROPERTIES FIXTURES_SETUP mlod_cooked_types)
set(mlod_suite_properties_runtime FIXTURES_REQUIRED mlod_cooked_types ENVIRONMENT MLOD_TEST_COOKED_TYPES=${mlod_cooked_types_dir})

foreach(area IN ITEMS core io skeleton mesh motion simd offline runtime fidelity)
  mlod_add_test_suite(${area})
endforeach()

foreach(dir IN ITEMS capi abi package cli export fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The pose quadrics' lane kernels are internal to the mesh module (sdk/src/mesh/pose_quadric_lanes.hpp).
if(TARGET mlod_tests_mesh)
  target_include_directories(mlod_tests_mesh PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
endif()

# The pose products' per-ISA tables are internal to the base module (sdk/src/simd/pose).
if(TARGET mlod_tests_core)
  target_include_directories(mlod_tests_core PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
endif()

# The glTF importer tests read raw node transforms and positions through tinygltf as an
# independent reference for rigid-attachment placement.
if(TARGET mlod_tests_io)
  target_link_libraries(mlod_tests_io PRIVATE TinyGLTF::TinyGLTF)
  # test_import_content_and_limits checks the content sniffer (sdk/src/core/file_bytes.hpp).
  target_include_directories(mlod_tests_io PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
endif()

# The cache tests forge files with the encoder's member offsets (sdk/src/offline).
if(TARGET mlod_tests_offline)
  target_include_directories(mlod_tests_offline PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
endif()
