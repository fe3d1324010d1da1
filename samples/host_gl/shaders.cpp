#include "shaders.hpp"

namespace shaders {

// Attributes: the build's vertex buffer as mlod_context_get_vertex_buffer gives it, plus
// the host's material index per vertex. The palette (joint_count column-major matrices per
// character, model space) sits in one RGBA32F texture buffer for the whole crowd: four
// texels per matrix, the character's first at u_palette_base.
const char* const kSkinnedVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in uvec4 a_joints;
layout(location = 4) in vec4 a_weights;
layout(location = 5) in uint a_material;
uniform samplerBuffer u_palettes;
uniform int u_palette_base;
uniform mat4 u_model;
uniform mat4 u_view_projection;
out vec3 v_normal;
out vec2 v_uv;
flat out uint v_material;
mat4 joint(uint j) {
    int t = u_palette_base + int(j) * 4;
    return mat4(texelFetch(u_palettes, t), texelFetch(u_palettes, t + 1), texelFetch(u_palettes, t + 2),
                texelFetch(u_palettes, t + 3));
}
void main() {
    mat4 skin = a_weights.x * joint(a_joints.x) + a_weights.y * joint(a_joints.y) +
                a_weights.z * joint(a_joints.z) + a_weights.w * joint(a_joints.w);
    mat4 m = u_model * skin;
    v_normal = mat3(m) * a_normal;
    v_uv = a_uv;
    v_material = a_material;
    gl_Position = u_view_projection * m * vec4(a_position, 1.0);
}
)";

// u_mode 0: lit base color (times its texture), mixed with u_tint by u_tint.a;
// 1: u_color unlit (wireframe, id renders).
const char* const kSkinnedFragment = R"(#version 330 core
in vec3 v_normal;
in vec2 v_uv;
flat in uint v_material;
uniform int u_mode;
uniform vec4 u_color;
uniform vec4 u_tint;
uniform vec4 u_base_color[16];
uniform int u_texture_slot[16];
uniform sampler2D u_texture0;
uniform sampler2D u_texture1;
uniform sampler2D u_texture2;
uniform sampler2D u_texture3;
out vec4 o_color;
void main() {
    if (u_mode == 1) { o_color = u_color; return; }
    uint m = min(v_material, 15u);
    vec4 base = u_base_color[m];
    int slot = u_texture_slot[m];
    if (slot == 0) base *= texture(u_texture0, v_uv);
    else if (slot == 1) base *= texture(u_texture1, v_uv);
    else if (slot == 2) base *= texture(u_texture2, v_uv);
    else if (slot == 3) base *= texture(u_texture3, v_uv);
    vec3 albedo = mix(base.rgb, u_tint.rgb, u_tint.a);
    vec3 n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
    float key = max(dot(n, normalize(vec3(0.4, 0.8, 0.45))), 0.0);
    float sky = 0.5 + 0.5 * n.y;
    vec3 lit = albedo * (0.25 + 0.2 * sky + 0.7 * key);
    o_color = vec4(pow(lit, vec3(1.0 / 1.6)), 1.0);
}
)";

// World-space positions with one color per vertex; u_checker > 0 shades a ground grid.
const char* const kFlatVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view_projection;
uniform float u_point_size;
out vec4 v_color;
out vec3 v_world;
void main() {
    v_color = a_color;
    v_world = a_position;
    gl_PointSize = u_point_size;
    gl_Position = u_view_projection * vec4(a_position, 1.0);
}
)";

const char* const kFlatFragment = R"(#version 330 core
in vec4 v_color;
in vec3 v_world;
uniform float u_checker;
out vec4 o_color;
void main() {
    if (u_checker > 0.0) {
        vec2 cell = floor(v_world.xz / u_checker);
        float odd = mod(cell.x + cell.y, 2.0);
        o_color = vec4(v_color.rgb * (0.93 + 0.07 * odd), 1.0);
        return;
    }
    o_color = v_color;
}
)";

namespace {
GLuint compile(GLenum kind, const char* source, std::string& error) {
    const GLuint s = gl::CreateShader(kind);
    gl::ShaderSource(s, 1, &source, nullptr);
    gl::CompileShader(s);
    GLint ok = 0;
    gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048] = {0};
        gl::GetShaderInfoLog(s, sizeof log, nullptr, log);
        error = std::string(kind == GL_VERTEX_SHADER ? "vertex" : "fragment") + " shader: " + log;
        gl::DeleteShader(s);
        return 0;
    }
    return s;
}
}  // namespace

GLuint buildProgram(const char* vertex, const char* fragment, std::string& error) {
    const GLuint vs = compile(GL_VERTEX_SHADER, vertex, error);
    if (!vs) return 0;
    const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment, error);
    if (!fs) {
        gl::DeleteShader(vs);
        return 0;
    }
    const GLuint p = gl::CreateProgram();
    gl::AttachShader(p, vs);
    gl::AttachShader(p, fs);
    gl::LinkProgram(p);
    gl::DeleteShader(vs);
    gl::DeleteShader(fs);
    GLint ok = 0;
    gl::GetProgramiv(p, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[2048] = {0};
        gl::GetProgramInfoLog(p, sizeof log, nullptr, log);
        error = std::string("program link: ") + log;
        gl::DeleteProgram(p);
        return 0;
    }
    return p;
}
}  // namespace shaders
