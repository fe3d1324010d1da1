// The last step kind of the aggressive stage: removing a whole connected component (a
// record that removes its live triangles and adds none). A character made of many pieces
// (eyes, teeth, buttons, a hat) cannot go below one triangle per open piece and a
// tetrahedron per closed one by collapses; once no collapse is left above the floor, the
// pieces go, cheapest first, and the largest piece (by area) always stays. Removing a piece
// that shares no vertex with the rest opens no hole and changes no other triangle, so every
// dependency-closed cut stays a manifold without cracks. Internal to the mesh module.
#pragma once
#include <cstdint>
#include <memory_resource>
#include <vector>

#include "mlod/core/math.hpp"

namespace mlod {

struct ComponentRemoval {
    uint32_t first = 0, count = 0;  // its live triangles: ComponentPlan::triangles[first, first + count)
    uint32_t representative = 0;    // the node of the largest piece nearest its centroid (bind pose)
    float cost = 0.0f;              // bind area x squared distance from its centroid to the representative
};

struct ComponentPlan {
    std::pmr::vector<uint32_t> triangles;
    std::pmr::vector<ComponentRemoval> removals;  // every piece but the largest, cheapest first (ties: first triangle)
    explicit ComponentPlan(std::pmr::memory_resource* r) : triangles(r), removals(r) {}
};

// Groups the `live` triangles (3 node ids each in tri_nodes) into pieces that share nodes and
// plans the removal of all but the largest. O(live triangles x alpha) for the grouping plus
// O(pieces x nodes of the largest piece) for the representatives.
void planComponentRemovals(const std::pmr::vector<uint32_t>& live, const uint32_t* tri_nodes, const Vec3* node_positions,
                           uint32_t node_count, ComponentPlan& out);

}  // namespace mlod
