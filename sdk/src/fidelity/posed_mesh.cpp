#include "mlod/fidelity/posed_mesh.hpp"

namespace mlod {

Result validatePosedMesh(const PosedMesh& mesh, const char* what, const Logger& log) {
    if (mesh.vertex_count == 0 || !mesh.positions)
        return fail(log, Result::InvalidArgument, "%s: the mesh has no vertices", what);
    if (mesh.triangle_count == 0 || !mesh.indices)
        return fail(log, Result::InvalidArgument, "%s: the mesh has no triangles", what);
    for (uint32_t i = 0; i < 3 * mesh.triangle_count; ++i)
        if (mesh.indices[i] >= mesh.vertex_count)
            return fail(log, Result::InvalidArgument, "%s: index %u is %u but the mesh has %u vertices", what, i,
                        mesh.indices[i], mesh.vertex_count);
    for (uint32_t v = 0; v < mesh.vertex_count; ++v)
        if (!isFinite(mesh.positions[v]))
            return fail(log, Result::InvalidArgument, "%s: vertex %u has a non-finite position", what, v);
    return Result::Ok;
}

}  // namespace mlod
