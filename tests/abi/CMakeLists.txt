# ABI checks: the exported symbol set (nm -D vs mlod.sym, mlod.def and mlod.h) and the
# frozen layout of every public struct (C99), plus mlod.h compiled as C++.
find_package(Python3 COMPONENTS Interpreter)
if(CMAKE_NM)
  set(MLOD_NM ${CMAKE_NM})
else()
  find_program(MLOD_NM NAMES nm)
endif()
if(Python3_Interpreter_FOUND AND MLOD_NM AND NOT WIN32 AND NOT APPLE)
  add_test(NAME "abi: exported symbols"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.py
      --nm ${MLOD_NM} --library $<TARGET_FILE:mlod>
      --sym ${PROJECT_SOURCE_DIR}/capi/mlod.sym --def ${PROJECT_SOURCE_DIR}/capi/mlod.def
      --header ${PROJECT_SOURCE_DIR}/capi/include/mlod/mlod.h)
endif()

add_executable(mlod_test_abi_layout test_layout.c)
target_link_libraries(mlod_test_abi_layout PRIVATE mlod::mlod)
set_target_properties(mlod_test_abi_layout PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
add_executable(mlod_test_abi_header_cxx header_cxx.cpp)
target_link_libraries(mlod_test_abi_header_cxx PRIVATE mlod::mlod)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(mlod_test_abi_layout PRIVATE -std=c99 -pedantic -Wall -Wextra -Werror)
  target_compile_options(mlod_test_abi_header_cxx PRIVATE -pedantic -Wall -Wextra -Werror)
endif()
add_test(NAME "abi: struct layout" COMMAND mlod_test_abi_layout)
add_test(NAME "abi: mlod.h as C++" COMMAND mlod_test_abi_header_cxx)

# The layout as this compiler lays it out, for the bindings' tests to compare their own
# declarations with (fixture: the file is written before any binding test runs).
add_executable(mlod_print_abi_layout print_layout.c)
target_link_libraries(mlod_print_abi_layout PRIVATE mlod::mlod)
set_target_properties(mlod_print_abi_layout PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
set(MLOD_ABI_LAYOUT_FILE ${CMAKE_BINARY_DIR}/abi_layout.txt CACHE INTERNAL "struct layout printed for the bindings")
add_test(NAME "abi: print layout for bindings" COMMAND mlod_print_abi_layout ${MLOD_ABI_LAYOUT_FILE})
set_tests_properties("abi: print layout for bindings" PROPERTIES FIXTURES_SETUP mlod_abi_layout)

# The ABI baseline of the release (baseline/libmlod.so.0.abi, libabigail's abidw) against
# the built library: only compatible additions pass; the SONAME is the major version
# (docs/abi_policy.md says how the baseline is updated). x86-64 Linux, where it was made.
find_program(MLOD_ABIDIFF abidiff)
find_program(MLOD_ABIDW abidw)
find_program(MLOD_READELF readelf)
if(Python3_Interpreter_FOUND AND MLOD_ABIDIFF AND MLOD_ABIDW AND MLOD_READELF AND CMAKE_SYSTEM_NAME STREQUAL "Linux"
   AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  set(abi_args --library $<TARGET_FILE:mlod> --baseline ${CMAKE_CURRENT_SOURCE_DIR}/baseline/libmlod.so.0.abi
    --header ${PROJECT_SOURCE_DIR}/capi/include/mlod/mlod.h)
  add_test(NAME "abi: baseline (abidiff)" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/abi_baseline.py check ${abi_args})
  add_test(NAME "abi: baseline classifier" COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_abi_baseline.py)
  # Regenerates the baseline in the source tree: when a release is cut (docs/abi_policy.md).
  add_custom_target(mlod_abi_baseline_update
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/abi_baseline.py update ${abi_args}
    DEPENDS mlod VERBATIM)
elseif(NOT WIN32 AND NOT APPLE AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  message(STATUS "tests/abi: abidiff/abidw not found (scripts/deps test installs abigail-tools); the ABI baseline check is not registered")
endif()
