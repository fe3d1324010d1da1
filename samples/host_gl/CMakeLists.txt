# The OpenGL host (C++17 over mlod.h only): built when EGL and OpenGL headers are found.
find_package(OpenGL COMPONENTS OpenGL EGL)
if(NOT OpenGL_OpenGL_FOUND OR NOT OpenGL_EGL_FOUND OR NOT EXISTS /usr/include/GL/glcorearb.h)
  message(STATUS "mlod: samples/host_gl skipped (no EGL/OpenGL: scripts/deps installs libegl-dev libgl-dev)")
  return()
endif()
find_path(MLOD_STB_INCLUDE stb/stb_image_write.h)
if(NOT MLOD_STB_INCLUDE)
  message(STATUS "mlod: samples/host_gl skipped (no stb_image_write.h: libstb-dev)")
  return()
endif()
find_package(glfw3 3.3 QUIET)

set(host_gl_sources main.cpp gl_api.cpp gl_headless.cpp bitmap_font.cpp image.cpp materials.cpp shaders.cpp
    gpu_mesh.cpp renderer.cpp crowd.cpp scene.cpp silhouette.cpp strip_common.cpp
    picture_crowd.cpp picture_lod_strip.cpp picture_error.cpp
    picture_skeleton_strip.cpp picture_motion_strip.cpp)
if(glfw3_FOUND)
  list(APPEND host_gl_sources window_glfw.cpp)
else()
  list(APPEND host_gl_sources window_none.cpp)
endif()
add_executable(mlod_host_gl ${host_gl_sources})
target_compile_features(mlod_host_gl PRIVATE cxx_std_17)
target_include_directories(mlod_host_gl PRIVATE ${MLOD_STB_INCLUDE})
# EGL only: GL functions come from eglGetProcAddress (libOpenGL is not linked).
target_link_libraries(mlod_host_gl PRIVATE mlod::mlod OpenGL::EGL TinyGLTF::TinyGLTF)
if(glfw3_FOUND)
  target_link_libraries(mlod_host_gl PRIVATE glfw)
endif()
target_compile_definitions(mlod_host_gl PRIVATE MLOD_HOST_GL_ASSETS="${PROJECT_SOURCE_DIR}/samples/assets")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(mlod_host_gl PRIVATE -Wall -Wextra -Werror)
endif()

if(MLOD_BUILD_TESTS)
  # A sanitizer build (the asan preset) checks CesiumMan and RiggedFigure: building the default
  # Wizard type there took 100 of the deterministic check's 120 s; the release run checks the
  # default assets (CesiumMan, Wizard, RiggedFigure).
  set(host_gl_check_assets "")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
    set(host_gl_check_assets ${PROJECT_SOURCE_DIR}/samples/assets/cesium-man/CesiumMan.glb
                             ${PROJECT_SOURCE_DIR}/samples/assets/rigged-figure/RiggedFigure.glb)
  endif()
  # Headless on llvmpipe, a few seconds: a small crowd rendered twice at full detail must
  # cover pixels (over 1%: 80 characters of the sanitizer build's two assets cover 2.7%), have
  # the asked size and match pixel for pixel (mlod's frames and the GPU path are
  # deterministic; any shift is a bug).
  add_test(NAME "host_gl: headless crowd renders deterministically"
           COMMAND mlod_host_gl --check --identical --tolerance 0.5 --characters 80 --size 320x240 ${host_gl_check_assets})
  set_tests_properties("host_gl: headless crowd renders deterministically" PROPERTIES
    PASS_REGULAR_EXPRESSION "check passed" LABELS gl)
  # The independent check of the screen-error controller: full detail and LoD of the same
  # crowd and frame, each character's own silhouette compared (4x supersampled); the largest
  # shift must stay within the tolerance the controller was given (mlod's default, 1 px).
  # 100 characters reach 200 m, where the Wizard's staff is thinner than a sample: with the
  # silhouettes filled only (no edges), its dotted trace measured 1.3 px here; 0.5 px with them.
  add_test(NAME "host_gl: LoD silhouettes within the screen-error tolerance"
           COMMAND mlod_host_gl --check --tolerance 1 --characters 100 --size 320x240 ${host_gl_check_assets})
  set_tests_properties("host_gl: LoD silhouettes within the screen-error tolerance" PROPERTIES
    PASS_REGULAR_EXPRESSION "check passed" LABELS gl)
  add_test(NAME "host_gl: missing asset" COMMAND mlod_host_gl --check --tolerance 1 ${PROJECT_SOURCE_DIR}/no/such.glb)
  set_tests_properties("host_gl: missing asset" PROPERTIES PASS_REGULAR_EXPRESSION "no/such.glb: file not found")
  add_test(NAME "host_gl: bad option" COMMAND mlod_host_gl --characters 0 --out x)
  set_tests_properties("host_gl: bad option" PROPERTIES PASS_REGULAR_EXPRESSION "--characters takes 1..100000")
endif()
