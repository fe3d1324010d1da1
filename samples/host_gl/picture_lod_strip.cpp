#include <cstdio>

#include "pictures.hpp"
#include "strip_common.hpp"

// One character at every mesh level (the mesh layer's shared levels, as many as the
// crowd's contexts use), wireframe over shading, triangles under each.
bool writeLodStripPicture(const PictureJob& job, std::string& error) {
    const CharacterType& type = job.types[0];
    Crowd posed;
    if (!poseOneCharacter(type, posed, 3, error)) return false;
    const uint32_t levels = type.info.level_count[MLOD_LAYER_MESH];

    mlod_mesh_lod_desc desc;
    MLOD_INIT(&desc);
    desc.shared_level_count = levels;
    mlod_mesh_lod* lod = nullptr;
    mlod_result r = mlod_mesh_lod_create(type.asset, &desc, MLOD_HEADER_VERSION, &lod);
    if (r != MLOD_OK) {
        error = std::string("mlod_mesh_lod_create: ") + mlod_result_string(r);
        return false;
    }
    VertexArrays vertices;
    GpuMesh mesh;
    bool ok = readVertices(lod, vertices, error) && mesh.create(vertices, type.asset, type.materials, error);
    std::vector<Image> panels;
    std::vector<std::string> captions;
    mlod_mesh_lod_info info;
    MLOD_INIT(&info);
    mlod_mesh_lod_get_info(lod, &info);
    std::vector<uint32_t> indices(3 * size_t(info.source_triangle_count));
    V3 lo, hi;
    skinnedBounds(vertices, posed.palette(0), lo, hi);
    Renderer& rr = *job.renderer;
    const int w = 320, h = 460;
    // Coarsest first, so materials of new vertices are known before the finer levels
    // (which use fewer new vertices) are drawn.
    for (uint32_t l = levels; ok && l-- > 0;) {
        uint32_t count = 0;
        r = mlod_mesh_lod_write_shared_level_indices(lod, l, indices.data(), 4, uint32_t(indices.size()), &count);
        if (r != MLOD_OK) {
            error = std::string("mlod_mesh_lod_write_shared_level_indices: ") + mlod_result_string(r);
            ok = false;
            break;
        }
        const GLuint buffer = mesh.levelBuffer(l, indices.data(), count);
        rr.begin(w, h, 4, Rgba{236, 240, 244, 255});
        rr.setViewProjection(panelViewProjection(lo, hi, w, h));
        rr.uploadPalettes(posed.palette(0), type.info.joint_count);
        MeshStyle shaded;
        rr.drawMesh(mesh, buffer, count, M4{}, 0, shaded);
        MeshStyle wire;
        wire.mode = MeshStyle::kFlat;
        wire.wireframe = true;
        wire.color[0] = 0.05f, wire.color[1] = 0.1f, wire.color[2] = 0.2f;
        rr.drawMesh(mesh, buffer, count, M4{}, 0, wire);
        panels.insert(panels.begin(), rr.finish());
        char caption[96];
        std::snprintf(caption, sizeof caption, "level %u\n%u triangles", l, count / 3);
        captions.insert(captions.begin(), caption);
    }
    mlod_mesh_lod_destroy(lod);
    if (!ok) return false;
    char title[160];
    std::snprintf(title, sizeof title, "mesh levels of %s", type.path.substr(type.path.find_last_of('/') + 1).c_str());
    return composeStrip(panels, captions, title).writePng(job.out_dir + "/lod_strip.png", error);
}
