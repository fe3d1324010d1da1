# ctest driver: install the build tree into a fresh prefix, then configure, build and run
# tests/package/consumer against it with find_package(mlod).
# -D BUILD_DIR=... SOURCE_DIR=... WORK_DIR=... ASSET=... CONFIG=... C_COMPILER=... C_FLAGS=... LINKER_FLAGS=...
foreach(var BUILD_DIR SOURCE_DIR WORK_DIR ASSET)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_package_test.cmake needs -D${var}=...")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer-build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(JOIN " " cmdline ${ARGN})
  message("$ ${cmdline}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()

set(config_args)
if(CONFIG)
  set(config_args --config ${CONFIG})
endif()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} ${config_args})
foreach(installed include/mlod/mlod.h bin/mlod)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "the install did not produce ${installed}")
  endif()
endforeach()

# Forward the compiler and sanitizer flags: an ASan libmlod needs an ASan executable.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${consumer_build}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=${CONFIG}
    -DCMAKE_C_COMPILER=${C_COMPILER} "-DCMAKE_C_FLAGS=${C_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
run(${CMAKE_COMMAND} --build ${consumer_build} ${config_args})

find_program(consumer mlod_consumer PATHS ${consumer_build} ${consumer_build}/${CONFIG} NO_DEFAULT_PATH REQUIRED)
run(${consumer} ${ASSET})

# The package refuses another major (SameMajorVersion).
file(WRITE ${WORK_DIR}/major/CMakeLists.txt
  "cmake_minimum_required(VERSION 3.16)\nproject(major_check LANGUAGES NONE)\nfind_package(mlod 99 REQUIRED)\n")
execute_process(COMMAND ${CMAKE_COMMAND} -S ${WORK_DIR}/major -B ${WORK_DIR}/major-build -DCMAKE_PREFIX_PATH=${prefix}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
if(rc EQUAL 0)
  message(FATAL_ERROR "find_package(mlod 99) succeeded against mlod ${prefix}: the version file must use SameMajorVersion")
endif()
message("package test passed")
