# mlod_simd: per-file ISA flags. Only the kernel files get -msse4.1 / -mavx2 -mfma / -mavx512f -mavx512vl, so
# everything else stays baseline x86-64 and skinning_dispatch.cpp picks a kernel by
# cpuid at run time. MLOD_FORCE_SCALAR builds the scalar reference only.
set(_mlod_simd_dir ${CMAKE_CURRENT_SOURCE_DIR}/src/simd)
if(TARGET mlod_simd)
  get_target_property(_mlod_simd_type mlod_simd TYPE)
endif()
if(_mlod_simd_type STREQUAL "STATIC_LIBRARY")
  # -ffp-contract=off is every module's (MlodModule.cmake). Under UBSan the kernel files skip
  # its pointer-overflow check alone: on their many template instances it triples the compile
  # (skin_avx2.cpp: 85 s against 31 s, clang-14 -O1 with ASan), the test command's longest step,
  # and ASan still checks every access the kernels make.
  set(_mlod_kernel_options "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
    set(_mlod_kernel_options "-fno-sanitize=pointer-overflow")
  endif()
  set_source_files_properties(${_mlod_simd_dir}/skin_scalar.cpp PROPERTIES COMPILE_OPTIONS "${_mlod_kernel_options}")
  if(MLOD_FORCE_SCALAR)
    target_compile_definitions(mlod_simd PRIVATE MLOD_FORCE_SCALAR=1)
  elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(${_mlod_simd_dir}/skin_sse41.cpp PROPERTIES COMPILE_OPTIONS "-msse4.1;${_mlod_kernel_options}")
    set_source_files_properties(${_mlod_simd_dir}/skin_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma;${_mlod_kernel_options}")
    set_source_files_properties(${_mlod_simd_dir}/skin_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx512vl;-mavx2;-mfma;${_mlod_kernel_options}")
    target_compile_definitions(mlod_simd PRIVATE MLOD_SIMD_X86_KERNELS=1)
  endif()
endif()

# The pose products (src/simd/pose, compiled into mlod_base): AVX2 without FMA and AVX-512,
# picked by cpuid per call; the baseline's bits on every ISA (-ffp-contract=off, MlodModule.cmake).
if(NOT MLOD_FORCE_SCALAR AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i.86)$"
   AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(${_mlod_simd_dir}/pose/pose_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
  set_source_files_properties(${_mlod_simd_dir}/pose/pose_avx512.cpp PROPERTIES COMPILE_OPTIONS "-mavx512f;-mavx2")
  target_compile_definitions(mlod_base PRIVATE MLOD_POSE_X86_KERNELS=1)
endif()
