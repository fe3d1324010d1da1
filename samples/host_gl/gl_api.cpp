#include "gl_api.hpp"

#include <cstdio>
#include <string>

namespace gl {
#define HOST_GL_DEFINE(type, name) type name = nullptr;
HOST_GL_FUNCTIONS(HOST_GL_DEFINE)
#undef HOST_GL_DEFINE

bool load(ProcLoader loader) {
#define HOST_GL_LOAD(type, name)                                                         \
    name = reinterpret_cast<type>(loader("gl" #name));                                  \
    if (!name) {                                                                         \
        std::fprintf(stderr, "host_gl: the OpenGL driver has no gl%s\n", #name);          \
        return false;                                                                    \
    }
    HOST_GL_FUNCTIONS(HOST_GL_LOAD)
#undef HOST_GL_LOAD
    return true;
}
}  // namespace gl
