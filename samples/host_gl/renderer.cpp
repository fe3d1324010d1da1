#include "renderer.hpp"

#include "shaders.hpp"

bool Renderer::init(std::string& error) {
    skinned_ = shaders::buildProgram(shaders::kSkinnedVertex, shaders::kSkinnedFragment, error);
    if (!skinned_) return false;
    flat_ = shaders::buildProgram(shaders::kFlatVertex, shaders::kFlatFragment, error);
    if (!flat_) return false;
    gl::UseProgram(skinned_);
    gl::Uniform1i(gl::GetUniformLocation(skinned_, "u_palettes"), 0);
    const char* samplers[kMaxTexturedMaterials] = {"u_texture0", "u_texture1", "u_texture2", "u_texture3"};
    for (uint32_t i = 0; i < kMaxTexturedMaterials; ++i)
        gl::Uniform1i(gl::GetUniformLocation(skinned_, samplers[i]), GLint(1 + i));
    gl::GenBuffers(1, &palette_buffer_);
    gl::GenTextures(1, &palette_texture_);
    gl::GenVertexArrays(1, &flat_vao_);
    gl::GenBuffers(1, &flat_vbo_);
    gl::BindVertexArray(flat_vao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, flat_vbo_);
    gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(FlatVertex), nullptr);
    gl::VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(FlatVertex),
                            reinterpret_cast<const void*>(3 * sizeof(float)));
    gl::EnableVertexAttribArray(0);
    gl::EnableVertexAttribArray(1);
    gl::BindVertexArray(0);
    if (gl::GetError() != GL_NO_ERROR) {
        error = "OpenGL error while setting up the renderer";
        return false;
    }
    return true;
}

void Renderer::releaseTargets() {
    if (fbo_) gl::DeleteFramebuffers(1, &fbo_);
    if (resolve_fbo_) gl::DeleteFramebuffers(1, &resolve_fbo_);
    const GLuint rbs[3] = {color_rb_, depth_rb_, resolve_rb_};
    for (GLuint rb : rbs)
        if (rb) gl::DeleteRenderbuffers(1, &rb);
    fbo_ = resolve_fbo_ = color_rb_ = depth_rb_ = resolve_rb_ = 0;
}

void Renderer::begin(int width, int height, int samples, Rgba background) {
    if (width != width_ || height != height_ || samples != samples_) {
        releaseTargets();
        width_ = width, height_ = height, samples_ = samples;
        gl::GenFramebuffers(1, &fbo_);
        gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
        gl::GenRenderbuffers(1, &color_rb_);
        gl::BindRenderbuffer(GL_RENDERBUFFER, color_rb_);
        gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
        gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color_rb_);
        gl::GenRenderbuffers(1, &depth_rb_);
        gl::BindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
        gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, width, height);
        gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
        gl::GenFramebuffers(1, &resolve_fbo_);
        gl::BindFramebuffer(GL_FRAMEBUFFER, resolve_fbo_);
        gl::GenRenderbuffers(1, &resolve_rb_);
        gl::BindRenderbuffer(GL_RENDERBUFFER, resolve_rb_);
        gl::RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
        gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, resolve_rb_);
    }
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    clearTarget(width, height, background);
}

void Renderer::beginWindow(int width, int height, Rgba background) {
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    clearTarget(width, height, background);
}

void Renderer::clearTarget(int width, int height, Rgba background) {
    gl::Viewport(0, 0, width, height);
    gl::ClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
    gl::Enable(GL_DEPTH_TEST);
    gl::DepthFunc(GL_LEQUAL);
    gl::DepthMask(GL_TRUE);
    gl::Disable(GL_CULL_FACE);  // some assets are not closed or consistently wound
    gl::Enable(GL_PROGRAM_POINT_SIZE);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

void Renderer::setViewProjection(const M4& view_projection) { view_projection_ = view_projection; }

void Renderer::uploadPalettes(const float* matrices, size_t matrix_count) {
    gl::BindBuffer(GL_TEXTURE_BUFFER, palette_buffer_);
    if (matrix_count > palette_capacity_) {
        palette_capacity_ = matrix_count;
        gl::BufferData(GL_TEXTURE_BUFFER, GLsizeiptr(matrix_count * 64), nullptr, GL_STREAM_DRAW);
        gl::ActiveTexture(GL_TEXTURE0);
        gl::BindTexture(GL_TEXTURE_BUFFER, palette_texture_);
        gl::TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, palette_buffer_);
    }
    gl::BufferSubData(GL_TEXTURE_BUFFER, 0, GLsizeiptr(matrix_count * 64), matrices);
}

void Renderer::drawMesh(const GpuMesh& mesh, GLuint index_buffer, uint32_t index_count, const M4& model,
                        uint32_t palette_base, const MeshStyle& style) {
    gl::UseProgram(skinned_);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindTexture(GL_TEXTURE_BUFFER, palette_texture_);
    mesh.bind(skinned_);
    gl::BindBuffer(GL_ELEMENT_ARRAY_BUFFER, index_buffer);
    gl::UniformMatrix4fv(gl::GetUniformLocation(skinned_, "u_model"), 1, GL_FALSE, model.m);
    gl::UniformMatrix4fv(gl::GetUniformLocation(skinned_, "u_view_projection"), 1, GL_FALSE, view_projection_.m);
    gl::Uniform1i(gl::GetUniformLocation(skinned_, "u_palette_base"), GLint(palette_base * 4));
    gl::Uniform1i(gl::GetUniformLocation(skinned_, "u_mode"), style.mode);
    gl::Uniform4fv(gl::GetUniformLocation(skinned_, "u_color"), 1, style.color);
    gl::Uniform4fv(gl::GetUniformLocation(skinned_, "u_tint"), 1, style.tint);
    if (style.wireframe) {
        gl::PolygonMode(GL_FRONT_AND_BACK, GL_LINE);
        gl::Enable(GL_POLYGON_OFFSET_LINE);
        gl::PolygonOffset(-1.0f, -1.0f);
    }
    gl::DrawElements(GL_TRIANGLES, GLsizei(index_count), GL_UNSIGNED_INT, nullptr);
    if (style.wireframe) {
        gl::PolygonMode(GL_FRONT_AND_BACK, GL_FILL);
        gl::Disable(GL_POLYGON_OFFSET_LINE);
    }
    gl::BindVertexArray(0);
}

void Renderer::drawGround(float half_size, float cell, Rgba color) {
    const float c[4] = {color.r / 255.0f, color.g / 255.0f, color.b / 255.0f, 1.0f};
    std::vector<FlatVertex> quad;
    const float xz[6][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}};
    for (auto& p : xz) quad.push_back(FlatVertex{{p[0] * half_size, 0.0f, p[1] * half_size}, {c[0], c[1], c[2], c[3]}});
    gl::UseProgram(flat_);
    gl::Uniform1f(gl::GetUniformLocation(flat_, "u_checker"), cell);
    drawFlat(quad, GL_TRIANGLES, 1.0f, false);
    gl::UseProgram(flat_);
    gl::Uniform1f(gl::GetUniformLocation(flat_, "u_checker"), 0.0f);
}

void Renderer::drawFlat(const std::vector<FlatVertex>& vertices, GLenum primitive, float size, bool on_top) {
    if (vertices.empty()) return;
    gl::UseProgram(flat_);
    gl::UniformMatrix4fv(gl::GetUniformLocation(flat_, "u_view_projection"), 1, GL_FALSE, view_projection_.m);
    gl::Uniform1f(gl::GetUniformLocation(flat_, "u_point_size"), size);
    gl::BindVertexArray(flat_vao_);
    gl::BindBuffer(GL_ARRAY_BUFFER, flat_vbo_);
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(FlatVertex)), vertices.data(),
                   GL_STREAM_DRAW);
    if (on_top) gl::Disable(GL_DEPTH_TEST);
    if (primitive != GL_POINTS && primitive != GL_TRIANGLES) gl::LineWidth(size);
    gl::DrawArrays(primitive, 0, GLsizei(vertices.size()));
    gl::LineWidth(1.0f);
    if (on_top) gl::Enable(GL_DEPTH_TEST);
    gl::BindVertexArray(0);
}

Image Renderer::finish() {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    gl::BlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    Image flipped(width_, height_);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, flipped.data());
    Image out(width_, height_);
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) out.at(x, y) = flipped.at(x, height_ - 1 - y);
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
    return out;
}

void Renderer::beginRegion(int x, int y, int w, int h, Rgba background) {
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl::Enable(GL_SCISSOR_TEST);
    gl::Scissor(x, height_ - y - h, w, h);
    gl::ClearColor(background.r / 255.0f, background.g / 255.0f, background.b / 255.0f, 1.0f);
    gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
}

Image Renderer::readRegion(int x, int y, int w, int h) {
    const int gy = height_ - y - h;
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_fbo_);
    gl::BlitFramebuffer(x, gy, x + w, gy + h, x, gy, x + w, gy + h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, resolve_fbo_);
    Image flipped(w, h), out(w, h);
    gl::PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl::ReadPixels(x, gy, w, h, GL_RGBA, GL_UNSIGNED_BYTE, flipped.data());
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) out.at(i, j) = flipped.at(i, h - 1 - j);
    gl::Disable(GL_SCISSOR_TEST);
    gl::BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    return out;
}

Renderer::~Renderer() {
    if (!gl::DeleteProgram) return;
    releaseTargets();
    if (skinned_) gl::DeleteProgram(skinned_);
    if (flat_) gl::DeleteProgram(flat_);
    if (palette_buffer_) gl::DeleteBuffers(1, &palette_buffer_);
    if (palette_texture_) gl::DeleteTextures(1, &palette_texture_);
    if (flat_vbo_) gl::DeleteBuffers(1, &flat_vbo_);
    if (flat_vao_) gl::DeleteVertexArrays(1, &flat_vao_);
}
