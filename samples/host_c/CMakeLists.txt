# The first host and the smoke test: an engine-like frame loop in C99 over mlod.h only.
mlod_add_c99_executable(mlod_host_c main.c host_options.c host_report.c host_checksum.c)
if(MLOD_BUILD_TESTS)
  set(host_asset ${PROJECT_SOURCE_DIR}/samples/assets/cesium-man/CesiumMan.glb)
  add_test(NAME "host_c: short crowd run" COMMAND mlod_host_c ${host_asset} --characters 60 --frames 20 --compare)
  set_tests_properties("host_c: short crowd run" PROPERTIES
    PASS_REGULAR_EXPRESSION "LoD against full detail.*skinned vertices")
  add_test(NAME "host_c: incremental mesh mode" COMMAND mlod_host_c ${host_asset} --characters 30 --frames 10 --incremental)
  set_tests_properties("host_c: incremental mesh mode" PROPERTIES PASS_REGULAR_EXPRESSION "characters per level")
  # A mixed crowd: three bundled character types in one context under one controller.
  add_test(NAME "host_c: mixed crowd of three types" COMMAND mlod_host_c ${host_asset}
    ${PROJECT_SOURCE_DIR}/samples/assets/fox/Fox.glb ${PROJECT_SOURCE_DIR}/samples/assets/rigged-figure/RiggedFigure.glb
    --characters 60 --frames 20 --compare)
  set_tests_properties("host_c: mixed crowd of three types" PROPERTIES
    PASS_REGULAR_EXPRESSION "3 character types.*LoD against full detail.*skinned vertices")
  add_test(NAME "host_c: missing file" COMMAND mlod_host_c ${PROJECT_SOURCE_DIR}/no/such/file.glb)
  set_tests_properties("host_c: missing file" PROPERTIES WILL_FAIL ON)
  add_test(NAME "host_c: bad option" COMMAND mlod_host_c ${host_asset} --characters 0)
  set_tests_properties("host_c: bad option" PROPERTIES WILL_FAIL ON)
  # The bindings' shared scenario: its hash, for every binding's test to compare with.
  if(NOT MLOD_SCENARIO_CHECKSUM_FILE)
    set(MLOD_SCENARIO_CHECKSUM_FILE ${CMAKE_BINARY_DIR}/scenario_checksum.txt)
  endif()
  add_test(NAME "host_c: bindings scenario checksum"
    COMMAND mlod_host_c ${host_asset} --checksum ${MLOD_SCENARIO_CHECKSUM_FILE})
  set_tests_properties("host_c: bindings scenario checksum" PROPERTIES FIXTURES_SETUP mlod_scenario_checksum)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME "host_c: options and exit codes as the CLI's; --compare warns once"
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/cli/test_cli_options.py host
        $<TARGET_FILE:mlod_host_c> ${PROJECT_SOURCE_DIR}/samples/assets)
    # A type cooked by `mlod cook` (an .mlod cache file) runs as its glTF does, mixed with glTF types.
    add_test(NAME "host_c: a cooked .mlod type runs as its glTF, alone and mixed"
      COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/cli/test_cli_cook.py $<TARGET_FILE:mlod_cli>
        ${PROJECT_SOURCE_DIR}/samples/assets ${CMAKE_CURRENT_BINARY_DIR}/tmp_cook_host $<TARGET_FILE:mlod_host_c>)
  endif()
endif()
