# Bindings over mlod.h (the shared library) only, each with its own tests.
add_subdirectory(python)
