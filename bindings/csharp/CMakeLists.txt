# The C# binding's test: Mlod.cs and tests/CrowdTest.cs compiled with Mono's mcs, run with
# mono (scripts/deps test installs mono-mcs and mono-runtime). The .exe.config maps the
# DllImport name "mlod" to the SONAME, as a Unity or Mono host's dllmap would.
find_program(MLOD_MCS mcs)
find_program(MLOD_MONO mono)
if(NOT MLOD_MCS OR NOT MLOD_MONO)
  message(WARNING "bindings/csharp: mcs or mono not found (scripts/deps test installs them); its test is not registered")
  return()
endif()
set(exe ${CMAKE_CURRENT_BINARY_DIR}/CrowdTest.exe)
set(sources ${CMAKE_CURRENT_SOURCE_DIR}/Mlod.cs ${CMAKE_CURRENT_SOURCE_DIR}/tests/CrowdTest.cs)
add_custom_command(OUTPUT ${exe}
  COMMAND ${MLOD_MCS} -nologo -unsafe -warn:4 -warnaserror -out:${exe} ${sources}
  DEPENDS ${sources} COMMENT "mcs CrowdTest.exe" VERBATIM)
add_custom_target(mlod_csharp_test ALL DEPENDS ${exe})
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/CrowdTest.exe.config
  "<configuration>\n  <dllmap dll=\"mlod\" target=\"libmlod.so.${PROJECT_VERSION_MAJOR}\" os=\"!windows\"/>\n</configuration>\n")
add_test(NAME "bindings: csharp" COMMAND ${MLOD_MONO} --debug ${exe})
set_tests_properties("bindings: csharp" PROPERTIES
  ENVIRONMENT "${MLOD_BINDING_TEST_ENV};LD_LIBRARY_PATH=$<TARGET_FILE_DIR:mlod>"
  FIXTURES_REQUIRED "${MLOD_BINDING_TEST_FIXTURES}" PASS_REGULAR_EXPRESSION "all checks passed")
