# Google Benchmark suites: one binary per file, benchmarks/bench_<layer>.cpp.
# Run with --benchmark_format=json (or --benchmark_out=FILE) to track numbers by name.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
find_package(meshoptimizer QUIET)
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mlod_test_support benchmark::benchmark)
  if(meshoptimizer_FOUND)
    target_link_libraries(${name} PRIVATE meshoptimizer::meshoptimizer)
    target_compile_definitions(${name} PRIVATE MLOD_HAVE_MESHOPTIMIZER=1)
  endif()
  mlod_warnings(${name})
endforeach()
# The host method's crowd frames go through the C ABI only (the shared library).
target_link_libraries(bench_crowd_host PRIVATE mlod::mlod)
# bench_skeleton's per-ISA pose rows name the pose products (sdk/src/simd/pose, internal).
target_include_directories(bench_skeleton PRIVATE ${PROJECT_SOURCE_DIR}/sdk/src)
