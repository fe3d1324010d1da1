// One character type on the GPU: the build's vertex buffer (uploaded once, every level of
// every character indexes it), the host's material index per vertex, the shared level
// index buffers (uploaded the first time a character uses the level) and the base color
// textures.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <mlod/mlod.h>

#include "gl_api.hpp"
#include "materials.hpp"

constexpr uint32_t kMaxMaterials = 16;       // u_base_color[] in the shader
constexpr uint32_t kMaxTexturedMaterials = 4;  // samplers u_texture0..3

// The build's vertex buffer in host memory (from a context or a mesh LoD).
struct VertexArrays {
    uint32_t count = 0;
    std::vector<float> positions, normals, uv, weights;  // 3, 3, 2, 4 per vertex
    std::vector<uint16_t> joints;                        // 4 per vertex
    void resize(uint32_t n);
};
bool readVertices(const mlod_character_type* type, VertexArrays& out, std::string& error);
bool readVertices(const mlod_mesh_lod* lod, VertexArrays& out, std::string& error);

class GpuMesh {
public:
    GpuMesh() = default;
    GpuMesh(const GpuMesh&) = delete;
    GpuMesh& operator=(const GpuMesh&) = delete;
    ~GpuMesh();

    // Uploads the vertex buffer; source vertices take their material from the asset's
    // material ranges.
    bool create(const VertexArrays& vertices, const mlod_asset* asset, const MaterialSet& materials,
                std::string& error);

    // Index buffer of shared level `level`: uploaded from `indices` on first use.
    GLuint levelBuffer(uint32_t level, const uint32_t* indices, uint32_t index_count);
    bool hasLevel(uint32_t level) const { return level < levels_.size() && levels_[level].buffer != 0; }
    uint32_t levelIndexCount(uint32_t level) const { return levels_[level].index_count; }

    // New vertices (made by collapses) take the material of a triangle they belong to.
    void learnMaterials(const uint32_t* indices, uint32_t index_count);

    // Binds the vertex array, textures and material uniforms for `program`.
    void bind(GLuint program) const;
    uint32_t vertexCount() const { return vertex_count_; }
    // Model-space bounds of the bind shape (the host frames its camera with them).
    const float* boundsMin() const { return bounds_min_; }
    const float* boundsMax() const { return bounds_max_; }

private:
    struct Level {
        GLuint buffer = 0;
        uint32_t index_count = 0;
    };
    GLuint vao_ = 0, vertices_ = 0, material_buffer_ = 0;
    uint32_t vertex_count_ = 0;
    std::vector<uint8_t> material_;  // per vertex; 255 = not known yet
    std::vector<Level> levels_;
    std::vector<GLuint> textures_;   // one per textured material slot
    float base_color_[kMaxMaterials][4] = {};
    int texture_slot_[kMaxMaterials] = {};
    float bounds_min_[3] = {0, 0, 0}, bounds_max_[3] = {0, 0, 0};
};
