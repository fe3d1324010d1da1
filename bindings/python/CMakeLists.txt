# The Python binding's tests (ctypes over the shared library; numpy). Not in sanitizer builds:
# a Python interpreter cannot load an ASan-instrumented library without preloading the runtime.
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  return()
endif()
# An interpreter with numpy: the system one first (scripts/deps installs python3-numpy there;
# a pyenv or venv python earlier on PATH may lack it).
find_package(Python3 COMPONENTS Interpreter)
set(mlod_python_candidates /usr/bin/python3 ${Python3_EXECUTABLE})
set(mlod_python "")
foreach(candidate IN LISTS mlod_python_candidates)
  if(NOT mlod_python AND EXISTS "${candidate}")
    execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
    if(numpy_missing EQUAL 0)
      set(mlod_python ${candidate})
    endif()
  endif()
endforeach()
if(NOT mlod_python)
  message(WARNING "bindings/python: no Python 3 with numpy found; its test is not registered")
  return()
endif()
add_test(NAME "bindings: python"
  COMMAND ${mlod_python} ${CMAKE_CURRENT_SOURCE_DIR}/test_mlod.py $<TARGET_FILE:mlod> ${PROJECT_SOURCE_DIR}/samples/assets)
