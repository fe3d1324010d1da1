# Fuzzing (docs/reliability.md). Two kinds of binaries from the same target sources:
# - fuzz_replay_NAME (any compiler, every test build): runs LLVMFuzzerTestOneInput over the
#   regression corpus (tests/fuzz/corpus/NAME: inputs that once failed) and the seeds, in ctest;
# - fuzz_NAME (MLOD_BUILD_FUZZERS=ON, clang-14: the asan preset, whose tree scripts/test reuses
#   for a bounded run, and the fuzz preset, coverage on every module, for scripts/fuzz's long
#   runs): libFuzzer binaries. Target: mlod_fuzzers.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(fuzz_corpus ${fuzz_dir}/corpus)

function(mlod_fuzz_target name source)
  cmake_parse_arguments(F "" "" "LIBS;FUZZ_LIBS" ${ARGN})
  add_executable(fuzz_replay_${name} ${source} fuzz_replay.cpp)
  add_executable(mlod_fuzz_replay_${name} ALIAS fuzz_replay_${name})
  target_include_directories(fuzz_replay_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/sdk/src)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${F_LIBS})
  target_compile_definitions(fuzz_replay_${name} PRIVATE
    MLOD_FUZZ_ASSET="${PROJECT_SOURCE_DIR}/samples/assets/rigged-simple/RiggedSimple.glb"
    MLOD_FUZZ_ASSET_2="${PROJECT_SOURCE_DIR}/samples/assets/simple-skin/SimpleSkin.gltf")
  mlod_warnings(fuzz_replay_${name})
  if(MLOD_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${source})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/sdk/src)
    if(F_FUZZ_LIBS)
      target_link_libraries(fuzz_${name} PRIVATE ${F_FUZZ_LIBS})
    else()
      target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
    endif()
    target_compile_definitions(fuzz_${name} PRIVATE
      MLOD_FUZZ_ASSET="${PROJECT_SOURCE_DIR}/samples/assets/rigged-simple/RiggedSimple.glb"
    MLOD_FUZZ_ASSET_2="${PROJECT_SOURCE_DIR}/samples/assets/simple-skin/SimpleSkin.gltf")
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(mlod_fuzzers fuzz_${name})
  endif()
endfunction()

if(MLOD_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MLOD_BUILD_FUZZERS needs clang (libFuzzer): use the asan or fuzz preset (clang-14)")
  endif()
  add_custom_target(mlod_fuzzers)
  # clang links its sanitizer runtimes into executables only, and libmlod.so is linked with
  # --no-undefined: the C API fuzzer links the same sources as a static library instead.
  file(GLOB capi_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/capi/src/*.cpp)
  add_library(mlod_capi_static STATIC ${capi_sources})
  target_include_directories(mlod_capi_static PUBLIC ${PROJECT_SOURCE_DIR}/capi/include)
  target_link_libraries(mlod_capi_static PUBLIC mlod::core)
  mlod_fuzz_coverage(mlod_capi_static)
  target_compile_definitions(mlod_capi_static PRIVATE MLOD_BUILDING_LIBRARY
    MLOD_LIBRARY_VERSION_MAJOR=${PROJECT_VERSION_MAJOR} MLOD_LIBRARY_VERSION_MINOR=${PROJECT_VERSION_MINOR}
    MLOD_LIBRARY_VERSION_PATCH=${PROJECT_VERSION_PATCH})
endif()

mlod_fuzz_target(gltf fuzz_gltf.cpp LIBS mlod::gltf TinyGLTF::TinyGLTF)
mlod_fuzz_target(bvh fuzz_bvh.cpp LIBS mlod::bvh)
mlod_fuzz_target(capi fuzz_capi.cpp LIBS mlod FUZZ_LIBS mlod_capi_static)
mlod_fuzz_target(cache fuzz_cache.cpp LIBS mlod::core)

# The regression corpus (and, for the importers, the seeds) replayed in every ctest run.
add_test(NAME "fuzz: glTF regression corpus and seeds replay cleanly"
  COMMAND fuzz_replay_gltf ${fuzz_corpus}/gltf ${PROJECT_SOURCE_DIR}/tests/data/bad
    ${PROJECT_SOURCE_DIR}/tests/data/quantized ${PROJECT_SOURCE_DIR}/samples/assets/simple-skin
    ${PROJECT_SOURCE_DIR}/samples/assets/rigged-simple ${PROJECT_SOURCE_DIR}/samples/assets/fox)
add_test(NAME "fuzz: BVH regression corpus and seeds replay cleanly"
  COMMAND fuzz_replay_bvh ${fuzz_corpus}/bvh ${PROJECT_SOURCE_DIR}/tests/data/bad ${PROJECT_SOURCE_DIR}/tests/data/bvh)
add_test(NAME "fuzz: C API call-sequence regression corpus replays cleanly"
  COMMAND fuzz_replay_capi ${fuzz_corpus}/capi)
# The cache fuzzer's seeds are cooked by this build (tests/fuzz/cook_seeds.cmake), then replayed
# with the regression corpus.
set(cache_seeds ${CMAKE_CURRENT_BINARY_DIR}/cache_seeds)
add_test(NAME "fuzz: cache file seeds cooked"
  COMMAND ${CMAKE_COMMAND} -DMLOD=$<TARGET_FILE:mlod_cli> -DASSETS=${PROJECT_SOURCE_DIR}/samples/assets
    -DOUT=${cache_seeds} -P ${fuzz_dir}/cook_seeds.cmake)
set_tests_properties("fuzz: cache file seeds cooked" PROPERTIES FIXTURES_SETUP mlod_cache_seeds)
add_test(NAME "fuzz: cache file regression corpus and seeds replay cleanly"
  COMMAND fuzz_replay_cache ${fuzz_corpus}/cache ${cache_seeds})
set_tests_properties("fuzz: cache file regression corpus and seeds replay cleanly" PROPERTIES
  FIXTURES_REQUIRED mlod_cache_seeds)
