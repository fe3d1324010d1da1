// The BindGraphMesh without the parts the collapse builder never reads. Internal to the
// mesh module.
#pragma once
#include "mlod/mesh/bind_graph_mesh.hpp"

namespace mlod {

// As buildBindGraphMesh; with dual_graph false, adjacency, edge_flags and the influence
// sets are left empty (every other field and count is the same).
Result buildBindGraphMeshParts(const SkinnedMesh& mesh, const char* context, const Logger& log, bool dual_graph,
                               BindGraphMesh& out);

}  // namespace mlod
