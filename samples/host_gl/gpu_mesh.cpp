#include "gpu_mesh.hpp"

#include <algorithm>

namespace {
constexpr uint8_t kUnknown = 255;

GLuint uploadTexture(const MaterialImage& image) {
    GLuint t = 0;
    gl::GenTextures(1, &t);
    gl::BindTexture(GL_TEXTURE_2D, t);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width, image.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                   image.rgba.data());
    gl::GenerateMipmap(GL_TEXTURE_2D);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return t;
}
}  // namespace

void VertexArrays::resize(uint32_t n) {
    count = n;
    positions.assign(3 * size_t(n), 0.0f);
    normals.assign(3 * size_t(n), 0.0f);
    uv.assign(2 * size_t(n), 0.0f);
    weights.assign(4 * size_t(n), 0.0f);
    joints.assign(4 * size_t(n), 0);
}

bool readVertices(const mlod_character_type* type, VertexArrays& out, std::string& error) {
    mlod_character_type_info info;
    MLOD_INIT(&info);
    mlod_result r = mlod_character_type_get_info(type, &info);
    if (r == MLOD_OK) {
        out.resize(info.vertex_buffer_size);
        r = mlod_character_type_get_vertex_buffer(type, out.positions.data(), out.normals.data(), out.uv.data(),
                                                  out.joints.data(), out.weights.data(), out.count);
    }
    if (r != MLOD_OK) error = std::string("mlod_character_type_get_vertex_buffer: ") + mlod_result_string(r);
    return r == MLOD_OK;
}

bool readVertices(const mlod_mesh_lod* lod, VertexArrays& out, std::string& error) {
    mlod_mesh_lod_info info;
    MLOD_INIT(&info);
    mlod_result r = mlod_mesh_lod_get_info(lod, &info);
    if (r == MLOD_OK) {
        out.resize(info.vertex_count);
        r = mlod_mesh_lod_get_positions(lod, out.positions.data(), out.count);
    }
    if (r == MLOD_OK) r = mlod_mesh_lod_get_joints(lod, 4, out.joints.data(), out.count);
    if (r == MLOD_OK) r = mlod_mesh_lod_get_weights(lod, 4, out.weights.data(), out.count);
    // Normals and uv0 are optional (MLOD_ERROR_NOT_FOUND leaves the zeros).
    if (r == MLOD_OK && mlod_mesh_lod_get_normals(lod, out.normals.data(), out.count) != MLOD_OK)
        std::fill(out.normals.begin(), out.normals.end(), 0.0f);
    if (r == MLOD_OK) mlod_mesh_lod_get_uv0(lod, out.uv.data(), out.count);
    if (r != MLOD_OK) error = std::string("mlod_mesh_lod vertex buffer: ") + mlod_result_string(r);
    return r == MLOD_OK;
}

bool GpuMesh::create(const VertexArrays& vertices, const mlod_asset* asset, const MaterialSet& materials,
                     std::string& error) {
    mlod_asset_info asset_info;
    MLOD_INIT(&asset_info);
    if (mlod_asset_get_info(asset, &asset_info) != MLOD_OK) {
        error = "cannot read the asset's info";
        return false;
    }
    const uint32_t n = vertices.count;
    vertex_count_ = n;
    const std::vector<float>&positions = vertices.positions, &normals = vertices.normals, &uv = vertices.uv,
                             &weights = vertices.weights;
    const std::vector<uint16_t>& joints = vertices.joints;
    for (uint32_t v = 0; v < asset_info.vertex_count && v < n; ++v)
        for (int c = 0; c < 3; ++c) {
            const float p = positions[3 * size_t(v) + c];
            if (v == 0 || p < bounds_min_[c]) bounds_min_[c] = p;
            if (v == 0 || p > bounds_max_[c]) bounds_max_[c] = p;
        }

    // Materials of the source vertices from the asset's ranges over its index buffer.
    material_.assign(n, kUnknown);
    std::vector<mlod_material_range> ranges(asset_info.material_range_count);
    std::vector<uint32_t> indices(3 * size_t(asset_info.triangle_count));
    if (!ranges.empty() &&
        mlod_asset_get_mesh_material_ranges(asset, ranges.data(), uint32_t(ranges.size())) == MLOD_OK &&
        mlod_asset_get_mesh_indices(asset, indices.data(), uint32_t(indices.size())) == MLOD_OK) {
        for (const mlod_material_range& range : ranges) {
            const uint8_t m = range.material >= 0 && range.material < int32_t(kMaxMaterials) ? uint8_t(range.material)
                                                                                              : uint8_t(kMaxMaterials - 1);
            for (uint32_t t = range.first_triangle; t < range.first_triangle + range.triangle_count; ++t)
                for (int k = 0; k < 3; ++k) {
                    const uint32_t v = indices[3 * size_t(t) + k];
                    if (v < n && material_[v] == kUnknown) material_[v] = m;
                }
        }
    } else {
        std::fill(material_.begin(), material_.begin() + std::min<uint32_t>(asset_info.vertex_count, n), 0);
    }

    // Material table: base colors, and up to four base color images bound as textures.
    for (uint32_t m = 0; m < kMaxMaterials; ++m) {
        const Material fallback;
        const Material& src = m < materials.materials.size() ? materials.materials[m] : fallback;
        std::copy(src.base_color, src.base_color + 4, base_color_[m]);
        texture_slot_[m] = -1;
        if (src.image >= 0 && textures_.size() < kMaxTexturedMaterials) {
            texture_slot_[m] = int(textures_.size());
            textures_.push_back(uploadTexture(materials.images[size_t(src.image)]));
        }
    }

    gl::GenVertexArrays(1, &vao_);
    gl::BindVertexArray(vao_);
    gl::GenBuffers(1, &vertices_);
    gl::BindBuffer(GL_ARRAY_BUFFER, vertices_);
    const size_t pos_bytes = positions.size() * 4, uv_bytes = uv.size() * 4, joint_bytes = joints.size() * 2,
                 weight_bytes = weights.size() * 4;
    const size_t normal_at = pos_bytes, uv_at = normal_at + pos_bytes, joint_at = uv_at + uv_bytes,
                 weight_at = joint_at + joint_bytes;
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(weight_at + weight_bytes), nullptr, GL_STATIC_DRAW);
    gl::BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(pos_bytes), positions.data());
    gl::BufferSubData(GL_ARRAY_BUFFER, GLintptr(normal_at), GLsizeiptr(pos_bytes), normals.data());
    gl::BufferSubData(GL_ARRAY_BUFFER, GLintptr(uv_at), GLsizeiptr(uv_bytes), uv.data());
    gl::BufferSubData(GL_ARRAY_BUFFER, GLintptr(joint_at), GLsizeiptr(joint_bytes), joints.data());
    gl::BufferSubData(GL_ARRAY_BUFFER, GLintptr(weight_at), GLsizeiptr(weight_bytes), weights.data());
    auto at = [](size_t offset) { return reinterpret_cast<const void*>(offset); };
    gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, at(0));
    gl::VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 0, at(normal_at));
    gl::VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 0, at(uv_at));
    gl::VertexAttribIPointer(3, 4, GL_UNSIGNED_SHORT, 0, at(joint_at));
    gl::VertexAttribPointer(4, 4, GL_FLOAT, GL_FALSE, 0, at(weight_at));
    for (GLuint a = 0; a < 5; ++a) gl::EnableVertexAttribArray(a);
    gl::GenBuffers(1, &material_buffer_);
    gl::BindBuffer(GL_ARRAY_BUFFER, material_buffer_);
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(n), material_.data(), GL_DYNAMIC_DRAW);
    gl::VertexAttribIPointer(5, 1, GL_UNSIGNED_BYTE, 0, at(0));
    gl::EnableVertexAttribArray(5);
    gl::BindVertexArray(0);
    return true;
}

void GpuMesh::learnMaterials(const uint32_t* indices, uint32_t index_count) {
    bool changed = false;
    // A new vertex's triangles all lie in one material (collapses never cross a material
    // border); a few passes reach vertices whose triangles hold only new vertices.
    for (int pass = 0; pass < 4; ++pass) {
        bool progress = false;
        for (uint32_t t = 0; t + 2 < index_count; t += 3) {
            uint8_t m = kUnknown;
            for (int k = 0; k < 3; ++k)
                if (indices[t + k] < vertex_count_ && material_[indices[t + k]] != kUnknown)
                    m = material_[indices[t + k]];
            if (m == kUnknown) continue;
            for (int k = 0; k < 3; ++k)
                if (indices[t + k] < vertex_count_ && material_[indices[t + k]] == kUnknown) {
                    material_[indices[t + k]] = m;
                    progress = changed = true;
                }
        }
        if (!progress) break;
    }
    if (changed) {
        gl::BindBuffer(GL_ARRAY_BUFFER, material_buffer_);
        gl::BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(vertex_count_), material_.data());
    }
}

GLuint GpuMesh::levelBuffer(uint32_t level, const uint32_t* indices, uint32_t index_count) {
    if (level >= levels_.size()) levels_.resize(level + 1);
    Level& l = levels_[level];
    if (l.buffer) return l.buffer;
    learnMaterials(indices, index_count);
    gl::GenBuffers(1, &l.buffer);
    gl::BindBuffer(GL_ARRAY_BUFFER, l.buffer);  // buffers are untyped: bound as indices at draw time
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(index_count) * 4, indices, GL_STATIC_DRAW);
    l.index_count = index_count;
    return l.buffer;
}

void GpuMesh::bind(GLuint program) const {
    gl::BindVertexArray(vao_);
    gl::Uniform4fv(gl::GetUniformLocation(program, "u_base_color"), kMaxMaterials, &base_color_[0][0]);
    gl::Uniform1iv(gl::GetUniformLocation(program, "u_texture_slot"), kMaxMaterials, texture_slot_);
    for (size_t i = 0; i < textures_.size(); ++i) {
        gl::ActiveTexture(GLenum(GL_TEXTURE1 + i));
        gl::BindTexture(GL_TEXTURE_2D, textures_[i]);
    }
    gl::ActiveTexture(GL_TEXTURE0);
}

GpuMesh::~GpuMesh() {
    if (!gl::DeleteBuffers) return;
    for (Level& l : levels_)
        if (l.buffer) gl::DeleteBuffers(1, &l.buffer);
    if (!textures_.empty()) gl::DeleteTextures(GLsizei(textures_.size()), textures_.data());
    if (vertices_) gl::DeleteBuffers(1, &vertices_);
    if (material_buffer_) gl::DeleteBuffers(1, &material_buffer_);
    if (vao_) gl::DeleteVertexArrays(1, &vao_);
}
