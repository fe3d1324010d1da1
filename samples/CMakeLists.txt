# Sample hosts: they integrate through mlod.h (the shared library) only.
add_subdirectory(host_c)
add_subdirectory(host_gl)
