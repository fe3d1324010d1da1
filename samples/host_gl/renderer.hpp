// Draws skinned characters (GPU linear blend skinning, palettes from a texture buffer),
// wireframes, lines, points and a ground into an offscreen framebuffer, and reads it back.
#pragma once
#include <string>
#include <vector>

#include "gl_api.hpp"
#include "gpu_mesh.hpp"
#include "image.hpp"
#include "math3d.hpp"

struct FlatVertex {
    float position[3];
    float color[4];
};

struct MeshStyle {
    enum Mode { kShaded = 0, kFlat = 1 } mode = kShaded;
    float color[4] = {0, 0, 0, 1};  // kFlat
    float tint[4] = {0, 0, 0, 0};   // kShaded: rgb mixed in by a
    bool wireframe = false;         // kFlat as lines over what is drawn
};

class Renderer {
public:
    Renderer() = default;
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;
    ~Renderer();
    bool init(std::string& error);

    // Starts a picture of width x height with `samples` (0: no multisampling, exact
    // coverage for measurements), cleared to `background`.
    void begin(int width, int height, int samples, Rgba background);
    // Starts a frame in the window's own framebuffer (no read-back: the window swaps it).
    void beginWindow(int width, int height, Rgba background);
    void setViewProjection(const M4& view_projection);
    // Every character's palette, joint-major matrices; a character's base is in matrices.
    void uploadPalettes(const float* matrices, size_t matrix_count);
    void drawMesh(const GpuMesh& mesh, GLuint index_buffer, uint32_t index_count, const M4& model,
                  uint32_t palette_base, const MeshStyle& style);
    void drawGround(float half_size, float cell, Rgba color);
    // GL_LINES, GL_LINE_STRIP or GL_POINTS; drawn over everything when on_top.
    void drawFlat(const std::vector<FlatVertex>& vertices, GLenum primitive, float size, bool on_top);
    Image finish();
    // Clears the rectangle (rows from the top) of the current picture; later draws go only there.
    void beginRegion(int x, int y, int w, int h, Rgba background);
    // Reads the rectangle back (multisampled pictures are resolved first) and ends the region.
    Image readRegion(int x, int y, int w, int h);

private:
    GLuint skinned_ = 0, flat_ = 0;
    GLuint palette_buffer_ = 0, palette_texture_ = 0;
    size_t palette_capacity_ = 0;  // matrices
    GLuint flat_vao_ = 0, flat_vbo_ = 0;
    GLuint fbo_ = 0, color_rb_ = 0, depth_rb_ = 0, resolve_fbo_ = 0, resolve_rb_ = 0;
    int width_ = 0, height_ = 0, samples_ = -1;
    M4 view_projection_;
    void releaseTargets();
    void clearTarget(int width, int height, Rgba background);
};
