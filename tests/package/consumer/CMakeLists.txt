# A project that uses an installed mlod the way an engine would: find_package + mlod::mlod.
cmake_minimum_required(VERSION 3.16)
project(mlod_consumer LANGUAGES C)

find_package(mlod 0.1 REQUIRED)
add_executable(mlod_consumer main.c)
target_link_libraries(mlod_consumer PRIVATE mlod::mlod)
set_target_properties(mlod_consumer PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
