#include "crowd.hpp"

#include <algorithm>
#include <cstdio>

const float kLevelColors[8][3] = {{0.20f, 0.75f, 0.30f}, {0.95f, 0.85f, 0.20f}, {0.95f, 0.50f, 0.15f},
                                  {0.85f, 0.20f, 0.20f}, {0.65f, 0.25f, 0.80f}, {0.25f, 0.45f, 0.95f},
                                  {0.20f, 0.80f, 0.85f}, {0.60f, 0.60f, 0.60f}};

namespace {
void MLOD_CALL logToStderr(mlod_log_level level, const char* message, void*) {
    if (level == MLOD_LOG_INFO) return;
    std::fprintf(stderr, "mlod %s: %s\n", level == MLOD_LOG_ERROR ? "error" : "warning", message);
}

std::string failed(const char* call, mlod_result r) { return std::string(call) + ": " + mlod_result_string(r); }
}  // namespace

bool Crowd::create(const std::vector<CharacterType>& types, const CrowdOptions& options, std::string& error) {
    options_ = options;
    size_t scratch = 0;
    for (const CharacterType& t : types) {
        TypeState s;
        mlod_context_desc desc;
        MLOD_INIT(&desc);
        desc.max_characters = options.max_characters;
        desc.mesh_mode = options.incremental ? MLOD_CROWD_MESH_INCREMENTAL : MLOD_CROWD_MESH_SHARED_LEVELS;
        desc.full_detail_layers = options.full_detail ? 0x7u : 0u;
        desc.logger.log = logToStderr;
        mlod_result r = mlod_context_create(t.asset, &desc, MLOD_HEADER_VERSION, &s.context);
        if (r != MLOD_OK) {
            error = t.path + ": " + failed("mlod_context_create", r);
            return false;
        }
        MLOD_INIT(&s.info);
        mlod_context_get_info(s.context, &s.info);
        scratch = std::max<size_t>(scratch, s.info.scratch_size);
        s.gpu.reset(new GpuMesh);
        VertexArrays vertices;
        if (!readVertices(s.context, vertices, error) || !s.gpu->create(vertices, t.asset, t.materials, error)) {
            error = t.path + ": " + error;
            mlod_context_destroy(s.context);
            return false;
        }
        indices_.resize(std::max<size_t>(indices_.size(), s.info.max_index_count));
        types_.push_back(std::move(s));
    }
    scratch_.resize(scratch);
    return true;
}

bool Crowd::spawn(uint32_t type, const mlod_character_desc& desc, std::string& error) {
    CrowdMember m;
    m.type = type;
    const mlod_result r = mlod_character_create(types_[type].context, &desc, &m.id);
    if (r != MLOD_OK) {
        error = failed("mlod_character_create", r);
        return false;
    }
    m.model = modelMatrix(desc.position, desc.yaw);
    m.palette_base = uint32_t(palettes_.size() / 16);
    palettes_.resize(palettes_.size() + 16 * size_t(types_[type].info.joint_count));
    MLOD_INIT(&m.lod);
    members_.push_back(m);
    return true;
}

bool Crowd::updateIndices(CrowdMember& m, std::string& error) {
    TypeState& t = types_[m.type];
    if (!options_.incremental && t.gpu->hasLevel(m.lod.level[MLOD_LAYER_MESH])) {
        m.index_count = t.gpu->levelIndexCount(m.lod.level[MLOD_LAYER_MESH]);
        return true;
    }
    uint32_t count = 0;
    const mlod_result r = mlod_character_write_indices(t.context, m.id, 4, indices_.data(),
                                                       uint32_t(indices_.size()), &count);
    if (r != MLOD_OK) {
        error = failed("mlod_character_write_indices", r);
        return false;
    }
    m.index_count = count;
    if (!options_.incremental) {
        t.gpu->levelBuffer(m.lod.level[MLOD_LAYER_MESH], indices_.data(), count);
        return true;
    }
    t.gpu->learnMaterials(indices_.data(), count);
    if (!m.own_indices) gl::GenBuffers(1, &m.own_indices);
    gl::BindBuffer(GL_ARRAY_BUFFER, m.own_indices);
    gl::BufferData(GL_ARRAY_BUFFER, GLsizeiptr(count) * 4, indices_.data(), GL_DYNAMIC_DRAW);
    return true;
}

bool Crowd::frame(const mlod_frame_desc& desc, std::string& error) {
    for (TypeState& t : types_) {
        mlod_result r = mlod_context_begin_frame(t.context, &desc);
        if (r != MLOD_OK) {
            error = failed("mlod_context_begin_frame", r);
            return false;
        }
        // Disjoint slot ranges, as jobs on an engine's job system would run them (here one
        // after the other; each job would own its scratch).
        const uint32_t per_job = (t.info.max_characters + options_.jobs - 1) / options_.jobs;
        for (uint32_t first = 0; first < t.info.max_characters; first += per_job) {
            const uint32_t count = std::min(per_job, t.info.max_characters - first);
            r = mlod_context_update_range(t.context, first, count, scratch_.data(), uint32_t(scratch_.size()));
            if (r != MLOD_OK) {
                error = failed("mlod_context_update_range", r);
                return false;
            }
        }
    }
    for (CrowdMember& m : members_) {
        TypeState& t = types_[m.type];
        mlod_result r = mlod_character_get_lod(t.context, m.id, &m.lod);
        if (r == MLOD_OK && (m.lod.updated || first_frame_))
            r = mlod_character_get_palette(t.context, m.id, &palettes_[16 * size_t(m.palette_base)],
                                           t.info.joint_count);
        if (r != MLOD_OK) {
            error = failed("mlod_character_get_lod/_get_palette", r);
            return false;
        }
        // A new index buffer only when the mesh changed (shared levels: a level number).
        if (m.lod.mesh_records != m.mesh_records || m.index_count == 0) {
            if (!updateIndices(m, error)) return false;
            m.mesh_records = m.lod.mesh_records;
        }
    }
    first_frame_ = false;
    return true;
}

GLuint Crowd::indexBufferOf(const CrowdMember& m) const {
    if (options_.incremental) return m.own_indices;
    // levelBuffer returns the cached buffer (the indices argument is read only on first use).
    return types_[m.type].gpu->levelBuffer(m.lod.level[MLOD_LAYER_MESH], nullptr, 0);
}

void Crowd::draw(Renderer& renderer, bool tint_by_level) {
    renderer.uploadPalettes(palettes_.data(), palettes_.size() / 16);
    for (const CrowdMember& m : members_) {
        MeshStyle style;
        if (tint_by_level) {
            const float* c = kLevelColors[std::min<uint32_t>(m.lod.level[MLOD_LAYER_MESH], 7)];
            style.tint[0] = c[0], style.tint[1] = c[1], style.tint[2] = c[2], style.tint[3] = 0.55f;
        }
        renderer.drawMesh(*types_[m.type].gpu, indexBufferOf(m), m.index_count, m.model, m.palette_base, style);
    }
}

void Crowd::drawIds(Renderer& renderer) {
    renderer.uploadPalettes(palettes_.data(), palettes_.size() / 16);
    for (size_t i = 0; i < members_.size(); ++i) {
        const CrowdMember& m = members_[i];
        const uint32_t id = uint32_t(i + 1);
        MeshStyle style;
        style.mode = MeshStyle::kFlat;
        style.color[0] = float(id & 0xFF) / 255.0f;
        style.color[1] = float((id >> 8) & 0xFF) / 255.0f;
        style.color[2] = float((id >> 16) & 0xFF) / 255.0f;
        renderer.drawMesh(*types_[m.type].gpu, indexBufferOf(m), m.index_count, m.model, m.palette_base, style);
    }
}

mlod_frame_stats Crowd::stats() const {
    mlod_frame_stats total;
    MLOD_INIT(&total);
    for (const TypeState& t : types_) {
        mlod_frame_stats s;
        MLOD_INIT(&s);
        if (mlod_context_get_stats(t.context, &s) != MLOD_OK) continue;
        total.characters += s.characters;
        total.updated += s.updated;
        total.joints += s.joints, total.full_joints += s.full_joints;
        total.triangles += s.triangles, total.full_triangles += s.full_triangles;
        total.vertices += s.vertices, total.full_vertices += s.full_vertices;
    }
    return total;
}

Crowd::~Crowd() {
    for (CrowdMember& m : members_)
        if (m.own_indices && gl::DeleteBuffers) gl::DeleteBuffers(1, &m.own_indices);
    for (TypeState& t : types_) {
        t.gpu.reset();
        mlod_context_destroy(t.context);
    }
}
