# Install the build tree, then build tests/package/consumer against the installed package.
# Needs the installable targets (mlod, mlod_cli) built first: the usual `cmake --build` does.
add_test(NAME "package: find_package(mlod) consumer"
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DASSET=${PROJECT_SOURCE_DIR}/samples/assets/cesium-man/CesiumMan.glb
    -DCONFIG=$<CONFIG>
    -DC_COMPILER=${CMAKE_C_COMPILER}
    "-DC_FLAGS=${CMAKE_C_FLAGS}"
    "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_package_test.cmake)
set_tests_properties("package: find_package(mlod) consumer" PROPERTIES
  RUN_SERIAL ON TIMEOUT 300)
