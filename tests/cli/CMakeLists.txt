# The `mlod` CLI against samples/assets/MANIFEST.json and against bad inputs (Python 3, stdlib).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod info matches the manifest; bad inputs exit 2"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_info.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${PROJECT_SOURCE_DIR}/tests/data/bad
      ${CMAKE_CURRENT_BINARY_DIR}/tmp)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod motion reports levels; bad inputs exit 2"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_motion.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod skeleton keeps trees, hubs and nesting; bad inputs exit 2"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_skeleton.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod bake passes --step/--cost/--eligibility/--tau to the mesh layer; bad values exit 1"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_bake.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${CMAKE_CURRENT_BINARY_DIR}/tmp_bake)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: options refused when unknown or repeated, --help 0, usage 1, input 2, --unit, by content"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_options.py mlod
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${CMAKE_CURRENT_BINARY_DIR}/tmp_options)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod lod reports every layer's levels, errors and distances on every bundled asset"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_lod.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets)
  add_test(NAME "cli: mlod lod of a rig x128 and x1/128 reports the same levels, errors and distances x128 (x1/128)"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_lod_units.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${CMAKE_CURRENT_BINARY_DIR}/tmp_lod_units)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME "cli: mlod cook writes a cache file that info and lod read as the glTF; refusals"
    COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/test_cli_cook.py
      $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${CMAKE_CURRENT_BINARY_DIR}/tmp_cook)
endif()
