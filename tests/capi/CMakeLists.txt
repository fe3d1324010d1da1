# C tests of the ABI: C99, mlod.h only, linked against the shared library.
mlod_add_c99_executable(mlod_test_capi test_capi.c test_capi_create.c test_capi_skeleton.c test_capi_motion.c
  test_capi_mesh.c test_capi_mesh_selective.c capi_test_util.c)
set(capi_tmp_dir ${CMAKE_CURRENT_BINARY_DIR}/tmp)
file(MAKE_DIRECTORY ${capi_tmp_dir})
target_compile_definitions(mlod_test_capi PRIVATE
  MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_TMP_DIR="${capi_tmp_dir}")

set(capi_tests version result_strings load_cesium_man too_small_buffers missing_file bad_files
    version_mismatch struct_size invalid_handles default_allocator load_out_of_memory
    host_data_round_trip host_data_rejected host_data_out_of_memory host_data_wide_influences
    skeleton_sweep skeleton_palette skeleton_level_info skeleton_bad_arguments skeleton_out_of_memory
    motion_levels motion_cursor motion_bad_arguments motion_out_of_memory
    mesh_levels mesh_steps mesh_state_material_ranges mesh_vertex_buffer mesh_bad_arguments mesh_out_of_memory
    mesh_records mesh_selective mesh_view_dependent mesh_shared_levels mesh_selective_bad_arguments
    mesh_shared_levels_out_of_memory)
foreach(name IN LISTS capi_tests)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi ${name})
endforeach()

# Every file of tests/data/bad must fail to load with a message naming it.
file(GLOB bad_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/data/bad/*.gltf
  ${PROJECT_SOURCE_DIR}/tests/data/bad/*.glb ${PROJECT_SOURCE_DIR}/tests/data/bad/*.bvh)
foreach(path IN LISTS bad_files)
  get_filename_component(bad_name ${path} NAME)
  add_test(NAME "capi: bad file ${bad_name}" COMMAND mlod_test_capi bad_file ${path})
endforeach()

# The crowd context: its own binary (same rules: C99, mlod.h only).
mlod_add_c99_executable(mlod_test_capi_context test_capi_context.c capi_test_util.c)
target_compile_definitions(mlod_test_capi_context PRIVATE MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_TMP_DIR="${capi_tmp_dir}")
foreach(name context_crowd context_budget context_ids context_bad_arguments context_out_of_memory context_isa
    context_screen_error context_jobs)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi_context ${name})
endforeach()

# Character types: shared by contexts, mixed crowds, clip-less assets (C99, mlod.h only).
mlod_add_c99_executable(mlod_test_capi_types test_capi_types.c capi_test_util.c)
target_compile_definitions(mlod_test_capi_types PRIVATE MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_TMP_DIR="${capi_tmp_dir}")
foreach(name type_shared type_mixed type_clipless type_bad_arguments type_out_of_memory versioned_struct_sizes)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi_types ${name})
endforeach()

# The LoD cache file: save and load, round trip, bad files and arguments, allocation failures.
mlod_add_c99_executable(mlod_test_capi_type_cache test_capi_type_cache.c capi_test_util.c)
target_compile_definitions(mlod_test_capi_type_cache PRIVATE MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_TMP_DIR="${capi_tmp_dir}")
foreach(name type_cache_round_trip type_cache_bad type_cache_out_of_memory type_cache_compact_skinning type_cache_no_baked_palettes)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi_type_cache ${name})
endforeach()

# Issue 14 (hardening) through the ABI: content sniffing, load options, limits, frame order.
mlod_add_c99_executable(mlod_test_capi_hardening test_capi_hardening.c capi_test_util.c)
target_compile_definitions(mlod_test_capi_hardening PRIVATE MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets"
  MLOD_TEST_TMP_DIR="${capi_tmp_dir}")
foreach(name load_by_content load_bvh_unit load_limits pool_and_frame_order)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi_hardening ${name})
endforeach()

# Allocation-failure sweeps: every creation path, the k-th allocation failing for every k.
mlod_add_c99_executable(mlod_test_capi_alloc_sweep test_capi_alloc_sweep.c capi_test_util.c)
target_compile_definitions(mlod_test_capi_alloc_sweep PRIVATE MLOD_TEST_ASSET_DIR="${PROJECT_SOURCE_DIR}/samples/assets")
foreach(name sweep_loads sweep_layers sweep_children sweep_crowd)
  add_test(NAME "capi: ${name}" COMMAND mlod_test_capi_alloc_sweep ${name})
endforeach()

# Every C test may load the default types cooked earlier in the same ctest run (default_type in
# capi_test_util.c; the fixture is in tests/CMakeLists.txt).
get_property(capi_all_tests DIRECTORY PROPERTY TESTS)
set_tests_properties(${capi_all_tests} PROPERTIES FIXTURES_REQUIRED mlod_cooked_types
  ENVIRONMENT MLOD_TEST_COOKED_TYPES=${mlod_cooked_types_dir})
