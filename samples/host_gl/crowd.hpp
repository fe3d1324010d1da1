// The host's character types (each built once: mlod_character_type, and its GPU mesh) and
// crowds: one mlod context over every type (a mixed crowd), the characters, and what one
// frame hands the GPU: every character's palette, in one texture buffer, and its index
// buffer (a shared level's, uploaded once per type and level, or its own in incremental
// mode, re-uploaded when its mesh changed).
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <mlod/mlod.h>

#include "gpu_mesh.hpp"
#include "materials.hpp"
#include "math3d.hpp"
#include "renderer.hpp"

struct CharacterType {
    std::string path;
    const mlod_asset* asset = nullptr;  // outlives every crowd
    MaterialSet materials;
    uint32_t clip = 0;
    // Built once by buildTypes (after the GL context exists), shared by every crowd.
    std::shared_ptr<mlod_character_type> built;
    std::shared_ptr<GpuMesh> gpu;
    mlod_character_type_info info{};
};

// Builds every type's layers (mlod_character_type_create) and uploads its vertex buffer.
bool buildTypes(std::vector<CharacterType>& types, std::string& error);

struct CrowdOptions {
    uint32_t max_characters = 1024;
    bool full_detail = false;  // every layer held at level 0 (the reference)
    bool incremental = false;  // MLOD_CROWD_MESH_INCREMENTAL
    uint32_t jobs = 4;         // update_range calls per frame, as a job system would split them
    float pixel_tolerance = 0; // MLOD_LOD_SCREEN_ERROR: each character's projected error bound, pixels;
                               // 0 -> mlod's default
};

struct CrowdMember {
    uint32_t type = 0;
    mlod_character_id id = MLOD_CHARACTER_NONE;
    M4 model;
    uint32_t palette_base = 0;  // first matrix in the crowd's palette buffer
    GLuint own_indices = 0;     // incremental mode
    uint32_t index_count = 0;
    uint32_t mesh_records = ~0u;
    mlod_character_lod lod{};
};

class Crowd {
public:
    Crowd() = default;
    Crowd(const Crowd&) = delete;
    Crowd& operator=(const Crowd&) = delete;
    ~Crowd();

    bool create(const std::vector<CharacterType>& types, const CrowdOptions& options, std::string& error);
    bool spawn(uint32_t type, const mlod_character_desc& desc, std::string& error);
    // One frame: begin_frame, update_range in jobs, then the outputs the GPU needs.
    bool frame(const mlod_frame_desc& desc, std::string& error);
    // Every character; tint_by_level mixes in kLevelColors[mesh level].
    void draw(Renderer& renderer, bool tint_by_level);
    // Every character in one flat color (silhouette renders): color i + 1 encodes member i.
    void drawIds(Renderer& renderer);
    // Member i alone in white (its own silhouette, nothing in front), filled and with every
    // triangle's edges as lines (so no part vanishes between samples); palettes uploaded first
    // with uploadPalettes.
    void drawOne(Renderer& renderer, size_t member) const;
    void uploadPalettes(Renderer& renderer) const { renderer.uploadPalettes(palettes_.data(), palettes_.size() / 16); }

    const std::vector<CrowdMember>& members() const { return members_; }
    const GpuMesh& mesh(uint32_t type) const { return *types_[type].gpu; }
    const mlod_character_type_info& typeInfo(uint32_t type) const { return types_[type].info; }
    uint32_t typeCount() const { return uint32_t(types_.size()); }
    // Member i's palette after the last frame (joint_count column-major matrices).
    const float* palette(size_t member) const { return &palettes_[16 * size_t(members_[member].palette_base)]; }
    // Member i's current index buffer.
    GLuint indexBuffer(size_t member) const { return indexBufferOf(members_[member]); }
    mlod_frame_stats stats() const;

private:
    bool updateIndices(CrowdMember& m, std::string& error);
    GLuint indexBufferOf(const CrowdMember& m) const;

    CrowdOptions options_;
    std::vector<CharacterType> types_;  // shared handles to the built types
    mlod_context* context_ = nullptr;
    mlod_context_info info_{};
    std::vector<CrowdMember> members_;
    std::vector<float> palettes_;      // 16 floats per matrix, members' palettes back to back
    std::vector<uint8_t> scratch_;     // update_range scratch (a job system keeps one per thread)
    std::vector<uint32_t> indices_;    // staging for index uploads
    bool first_frame_ = true;
};

// Level colors for tints and legends (level 0 first).
extern const float kLevelColors[8][3];
