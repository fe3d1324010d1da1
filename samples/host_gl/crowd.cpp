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

bool buildTypes(std::vector<CharacterType>& types, std::string& error) {
    for (CharacterType& t : types) {
        mlod_character_type_desc desc;
        MLOD_INIT(&desc);
        desc.logger.log = logToStderr;
        mlod_character_type* built = nullptr;
        mlod_result r = mlod_character_type_create(t.asset, &desc, MLOD_HEADER_VERSION, &built);
        if (r != MLOD_OK) {
            error = t.path + ": " + failed("mlod_character_type_create", r);
            return false;
        }
        t.built.reset(built, [](mlod_character_type* p) { mlod_character_type_destroy(p); });
        MLOD_INIT(&t.info);
        mlod_character_type_get_info(built, &t.info);
        VertexArrays vertices;
        t.gpu = std::make_shared<GpuMesh>();
        if (!readVertices(built, vertices, error) || !t.gpu->create(vertices, t.asset, t.materials, error)) {
            error = t.path + ": " + error;
            return false;
        }
    }
    return true;
}

bool Crowd::create(const std::vector<CharacterType>& types, const CrowdOptions& options, std::string& error) {
    options_ = options;
    types_ = types;
    std::vector<const mlod_character_type*> built;
    for (const CharacterType& t : types) built.push_back(t.built.get());
    mlod_context_desc desc;
    MLOD_INIT(&desc);
    desc.max_characters = options.max_characters;
    desc.mesh_mode = options.incremental ? MLOD_CROWD_MESH_INCREMENTAL : MLOD_CROWD_MESH_SHARED_LEVELS;
    desc.full_detail_layers = options.full_detail ? 0x7u : 0u;
    desc.metric = MLOD_LOD_SCREEN_ERROR;  // the frames give the camera's fov and viewport height
    desc.pixel_tolerance = options.pixel_tolerance;
    desc.logger.log = logToStderr;
    const mlod_result r =
        mlod_context_create_for_types(built.data(), uint32_t(built.size()), &desc, MLOD_HEADER_VERSION, &context_);
    if (r != MLOD_OK) {
        error = failed("mlod_context_create_for_types", r);
        return false;
    }
    MLOD_INIT(&info_);
    mlod_context_get_info(context_, &info_);
    scratch_.resize(info_.scratch_size);
    indices_.resize(info_.max_index_count);
    return true;
}

bool Crowd::spawn(uint32_t type, const mlod_character_desc& desc, std::string& error) {
    CrowdMember m;
    m.type = type;
    mlod_character_desc d = desc;
    d.type = type;
    const mlod_result r = mlod_character_create(context_, &d, &m.id);
    if (r != MLOD_OK) {
        error = failed("mlod_character_create", r);
        return false;
    }
    m.model = modelMatrix(desc.position, desc.yaw);
    m.palette_base = uint32_t(palettes_.size() / 16);
    palettes_.resize(palettes_.size() + 16 * size_t(types_[type].info.joint_count));  // outside the frame
    MLOD_INIT(&m.lod);
    members_.push_back(m);
    return true;
}

bool Crowd::updateIndices(CrowdMember& m, std::string& error) {
    CharacterType& t = types_[m.type];
    if (!options_.incremental && t.gpu->hasLevel(m.lod.level[MLOD_LAYER_MESH])) {
        m.index_count = t.gpu->levelIndexCount(m.lod.level[MLOD_LAYER_MESH]);
        return true;
    }
    uint32_t count = 0;
    const mlod_result r = mlod_character_write_indices(context_, m.id, 4, indices_.data(),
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
    mlod_result r = mlod_context_begin_frame(context_, &desc);
    if (r != MLOD_OK) {
        error = failed("mlod_context_begin_frame", r);
        return false;
    }
    // Disjoint slot ranges, as jobs on an engine's job system would run them (here one
    // after the other; each job would own its scratch).
    const uint32_t per_job = (info_.max_characters + options_.jobs - 1) / options_.jobs;
    for (uint32_t first = 0; first < info_.max_characters; first += per_job) {
        const uint32_t count = std::min(per_job, info_.max_characters - first);
        r = mlod_context_update_range(context_, first, count, scratch_.data(), uint32_t(scratch_.size()));
        if (r != MLOD_OK) {
            error = failed("mlod_context_update_range", r);
            return false;
        }
    }
    for (CrowdMember& m : members_) {
        r = mlod_character_get_lod(context_, m.id, &m.lod);
        if (r == MLOD_OK && (m.lod.updated || first_frame_))
            r = mlod_character_get_palette(context_, m.id, &palettes_[16 * size_t(m.palette_base)],
                                           types_[m.type].info.joint_count);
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

void Crowd::drawOne(Renderer& renderer, size_t member) const {
    const CrowdMember& m = members_[member];
    MeshStyle style;
    style.mode = MeshStyle::kFlat;
    style.color[0] = style.color[1] = style.color[2] = 1.0f;
    renderer.drawMesh(*types_[m.type].gpu, indexBufferOf(m), m.index_count, m.model, m.palette_base, style);
    // Every triangle's edges too, as one-sample lines: a part thinner than a sample (a staff
    // far away) covers only the samples its centre line happens to hit, so its filled render
    // is a dotted line whose gaps move when the part moves a fraction of a sample; the lines
    // (GL's diamond-exit rule: one sample per step along the major axis, each within half a
    // sample of the edge) leave a connected trace of every part, however thin.
    style.wireframe = true;
    renderer.drawMesh(*types_[m.type].gpu, indexBufferOf(m), m.index_count, m.model, m.palette_base, style);
}

mlod_frame_stats Crowd::stats() const {
    mlod_frame_stats s;
    MLOD_INIT(&s);
    mlod_context_get_stats(context_, &s);
    return s;
}

Crowd::~Crowd() {
    for (CrowdMember& m : members_)
        if (m.own_indices && gl::DeleteBuffers) gl::DeleteBuffers(1, &m.own_indices);
    mlod_context_destroy(context_);
}
