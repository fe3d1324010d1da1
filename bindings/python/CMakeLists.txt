# The Python binding's tests (unittest; ctypes over the shared library; numpy).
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
  message(WARNING "bindings/python: no Python 3 with numpy found (scripts/deps test installs it); its test is not registered")
  return()
endif()
add_test(NAME "bindings: python"
  COMMAND ${mlod_python} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -t ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties("bindings: python" PROPERTIES
  ENVIRONMENT "${MLOD_BINDING_TEST_ENV}" FIXTURES_REQUIRED "${MLOD_BINDING_TEST_FIXTURES}")
