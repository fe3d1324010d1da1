# Khronos's glTF-Validator over files written by mlod's glTF LoD writer. The validator is an
# npm package pinned by package-lock.json and installed by scripts/deps test
# (`npm ci --prefix tests/export`); nothing downloads at build or test time.
add_executable(mlod_export_validation_set write_validation_set.cpp)
target_link_libraries(mlod_export_validation_set PRIVATE mlod_test_support)
mlod_warnings(mlod_export_validation_set)

find_program(MLOD_NODE_EXECUTABLE NAMES node nodejs)
if(NOT MLOD_NODE_EXECUTABLE)
  # Still registered, so a machine without Node fails the test instead of skipping it.
  message(WARNING "node not found: the gltf-validator test will fail (scripts/deps test installs nodejs)")
  set(MLOD_NODE_EXECUTABLE node)
endif()

set(validation_dir ${CMAKE_CURRENT_BINARY_DIR}/validation_set)

# Setup 1: every bundled asset and the generated rigs, 1 to 3 levels (makes the directory).
add_test(NAME "export: write the validation set" COMMAND mlod_export_validation_set ${validation_dir})
set_tests_properties("export: write the validation set" PROPERTIES
                     FIXTURES_SETUP "mlod_export_dir;mlod_export_files")

# Setup 2: `mlod bake` end to end, with the mesh layer's real simplification.
add_test(NAME "export: mlod bake writes a 3-level file"
         COMMAND mlod_cli bake ${PROJECT_SOURCE_DIR}/samples/assets/cesium-man/CesiumMan.glb
                 -o ${validation_dir}/baked_cesium_man.glb --ratio 0.75 --ratio 0.5)
set_tests_properties("export: mlod bake writes a 3-level file" PROPERTIES
                     FIXTURES_REQUIRED mlod_export_dir FIXTURES_SETUP mlod_export_files
                     PASS_REGULAR_EXPRESSION "baked_cesium_man.glb: 3 levels")

# Setup 3: `mlod bake` keeps what the input holds besides the mesh (materials, textures, images,
# samplers, nodes, animations, extensions; a VRM avatar), checked against the input, and its
# files join the validation set; it refuses to overwrite its input and leaves no partial file.
find_package(Python3 COMPONENTS Interpreter)
foreach(mode bundled avatar)
  if(NOT Python3_Interpreter_FOUND)
    break()
  endif()
  if(mode STREQUAL "bundled")
    set(what "every bundled asset keeps its materials, textures, samplers, image bytes and nodes")
  else()
    set(what "a VRM avatar keeps its extensions and references; overwrite and bad input refused")
  endif()
  add_test(NAME "export: mlod bake: ${what}"
           COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tests/cli/test_cli_bake_keep.py ${mode}
                   $<TARGET_FILE:mlod_cli> ${PROJECT_SOURCE_DIR}/samples/assets ${validation_dir}
                   ${CMAKE_CURRENT_BINARY_DIR}/tmp_bake_${mode})
  set_tests_properties("export: mlod bake: ${what}" PROPERTIES
                       FIXTURES_REQUIRED mlod_export_dir FIXTURES_SETUP mlod_export_files)
endforeach()

add_test(NAME "export: gltf-validator reports no error or warning"
         COMMAND ${MLOD_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs ${validation_dir})
set_tests_properties("export: gltf-validator reports no error or warning" PROPERTIES FIXTURES_REQUIRED mlod_export_files)

# The harness itself must be able to fail: a file with a dangling mesh index has errors.
add_test(NAME "export: gltf-validator flags a broken file"
         COMMAND ${MLOD_NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/validate.mjs
                 ${CMAKE_CURRENT_SOURCE_DIR}/data/unresolved_mesh.gltf)
set_tests_properties("export: gltf-validator flags a broken file" PROPERTIES
                     PASS_REGULAR_EXPRESSION "unresolved_mesh.gltf: errors [1-9]")
