// A bounding-volume hierarchy over the triangles of one posed mesh, for nearest-point
// queries. Rebuilt per frame (skinning moves every triangle); building is O(n log n).
#pragma once
#include <cstdint>

#include "mlod/core/containers.hpp"
#include "mlod/fidelity/posed_mesh.hpp"

namespace mlod {

class TriangleBvh {
public:
    struct Nearest {
        float distance_squared = 0.0f;
        uint32_t triangle = 0;
    };

    // Copies the triangles' corners; `mesh` must have passed validatePosedMesh.
    void build(const PosedMesh& mesh);

    // Nearest triangle of the built mesh to p. `hint` is a triangle likely to be near (the
    // previous query's answer): it only speeds the search up, the distance found is the same.
    Nearest nearest(const Vec3& p, uint32_t hint = 0) const noexcept;

    uint32_t triangleCount() const noexcept { return static_cast<uint32_t>(corners_.size() / 3); }

private:
    struct Node {
        Vec3 lo, hi;
        uint32_t first;  // leaf: first triangle slot; inner: index of the left child (right = first + 1)
        uint32_t count;  // leaf: triangle count; inner: 0
    };
    void split(uint32_t node, Array<Vec3>& centroids);

    Array<Node> nodes_;
    Array<Vec3> corners_;      // 3 per triangle slot, in BVH order
    Array<uint32_t> order_;    // triangle slot -> original triangle index
    Array<uint32_t> slot_of_;  // original triangle index -> slot
};

}  // namespace mlod
