# The SDK: one static module per folder (cmake/MlodModule.cmake); mlod::core gathers
# them for the C ABI, the CLI, the tests and the benchmarks.
#   base      model, arena, logging, math, reference pose and skinning (sdk/src/core, src/simd/pose)
#   gltf/bvh  importers; io dispatches on the extension
#   skeleton  labeling, joint energy, multiresolution skeletal graph, reduced skeletons
#   mesh      BindGraphMesh, collapse records, Power Skinning, per-character mesh state
#   motion    multiresolution motion tree and its sampler
#   fidelity  pose-space error between two skinned characters (ALGORITHMS.md 6)
#   export    glTF writer (LoD levels chained with MSFT_lod)
#   offline   the offline side: a character type (every layer's run-time data, built once)
#   runtime   LoD control and the crowd context (per frame: no allocation)

# src/simd/pose: the pose path's palette products per ISA (simd.cmake gives their flags); in
# base because core's skinningPalette calls them.
mlod_add_module(base DIRS src/core src/simd/pose DEPS glm::glm)
mlod_add_module(gltf FUZZ_COVERAGE DIRS src/io/gltf DEPS mlod::base PRIVATE_DEPS TinyGLTF::TinyGLTF PRECOMPILE <tiny_gltf.h>)
mlod_add_module(bvh FUZZ_COVERAGE DIRS src/io/bvh DEPS mlod::base)
mlod_add_module(io FUZZ_COVERAGE DIRS src/io DEPS mlod::gltf mlod::bvh)
mlod_add_module(skeleton DIRS src/skeleton DEPS mlod::base)
mlod_add_module(motion DIRS src/motion DEPS mlod::skeleton)
mlod_add_module(simd DIRS src/simd DEPS mlod::base)
include(${CMAKE_CURRENT_SOURCE_DIR}/src/simd/simd.cmake)
mlod_add_module(fidelity DIRS src/fidelity DEPS mlod::base)
mlod_add_module(mesh DIRS src/mesh DEPS mlod::base mlod::fidelity)  # fidelity: the near-tie rule's point-triangle distance
mlod_add_module(export DIRS src/io/export DEPS mlod::base PRIVATE_DEPS TinyGLTF::TinyGLTF PRECOMPILE <tiny_gltf.h>)
mlod_add_module(offline DIRS src/offline DEPS mlod::skeleton mlod::mesh mlod::motion mlod::simd mlod::fidelity)
mlod_add_module(runtime DIRS src/runtime DEPS mlod::offline)
# fuzz_cache's aim: the cache file reader and its validation (not the type build around them).
mlod_fuzz_coverage_sources(src/offline/type_cache.cpp src/offline/cache_validate.cpp)

set(MLOD_MODULES base gltf bvh io skeleton mesh motion simd fidelity export offline runtime)
add_library(mlod_core INTERFACE)
add_library(mlod::core ALIAS mlod_core)
foreach(m IN LISTS MLOD_MODULES)
  target_link_libraries(mlod_core INTERFACE mlod::${m})
endforeach()
set(MLOD_MODULES ${MLOD_MODULES} PARENT_SCOPE)

add_subdirectory(cli)
