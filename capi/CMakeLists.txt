# The C ABI: shared library `mlod` (mlod::mlod) over the static SDK modules.
# Only the names in mlod.sym (ELF) / mlod.def (Windows) are exported.
include(GNUInstallDirs)
file(GLOB capi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(mlod SHARED ${capi_sources})
add_library(mlod::mlod ALIAS mlod)

target_include_directories(mlod PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mlod PRIVATE mlod::core)
target_compile_definitions(mlod PRIVATE
  MLOD_BUILDING_LIBRARY
  MLOD_LIBRARY_VERSION_MAJOR=${PROJECT_VERSION_MAJOR}
  MLOD_LIBRARY_VERSION_MINOR=${PROJECT_VERSION_MINOR}
  MLOD_LIBRARY_VERSION_PATCH=${PROJECT_VERSION_PATCH})
mlod_warnings(mlod)

set_target_properties(mlod PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  C_VISIBILITY_PRESET hidden
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  PUBLIC_HEADER ${CMAKE_CURRENT_SOURCE_DIR}/include/mlod/mlod.h)

# Debug info in test builds: tests/abi compares the library's ABI (read from DWARF by
# abidw) with the stored baseline. -g changes no generated code.
if(MLOD_BUILD_TESTS AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT WIN32)
  target_compile_options(mlod PRIVATE -g)
endif()

if(WIN32)
  target_sources(mlod PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mlod.def)
elseif(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang" AND NOT APPLE)
  target_link_options(mlod PRIVATE "LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mlod.sym")
  # clang links its sanitizer runtimes into executables only: a sanitized libmlod.so leaves
  # them to the executable that loads it.
  if(NOT (CMAKE_CXX_COMPILER_ID STREQUAL "Clang" AND CMAKE_CXX_FLAGS MATCHES "sanitize"))
    target_link_options(mlod PRIVATE "LINKER:--no-undefined")
  endif()
  set_property(TARGET mlod APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mlod.sym)
endif()
