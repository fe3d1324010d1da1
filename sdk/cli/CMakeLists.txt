# The `mlod` command-line tool: one file per command, built on the C++ core.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(mlod_cli ${cli_sources})
set_target_properties(mlod_cli PROPERTIES OUTPUT_NAME mlod)
target_link_libraries(mlod_cli PRIVATE mlod::core)
mlod_warnings(mlod_cli)
install(TARGETS mlod_cli RUNTIME DESTINATION bin)
