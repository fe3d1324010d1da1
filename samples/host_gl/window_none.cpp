#include <cstdio>

#include "window.hpp"

int runWindow(const PictureJob&) {
    std::fprintf(stderr, "mlod_host_gl: built without GLFW (install libglfw3-dev and reconfigure) - no --window\n");
    return 2;
}
