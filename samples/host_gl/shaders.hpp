// The host's GLSL 3.30 programs: linear blend skinning with the palette read from a
// texture buffer, and flat-colored lines, points and ground for overlays.
#pragma once
#include <string>

#include "gl_api.hpp"

namespace shaders {
extern const char* const kSkinnedVertex;
extern const char* const kSkinnedFragment;
extern const char* const kFlatVertex;
extern const char* const kFlatFragment;

// Compiles and links; 0 with `error` holding the driver's log on failure.
GLuint buildProgram(const char* vertex, const char* fragment, std::string& error);
}  // namespace shaders
