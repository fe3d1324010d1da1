// Symmetric surface distance between two posed meshes: points sampled on each surface,
// each measured to the nearest point of the other surface's triangles.
#pragma once
#include <cstdint>

#include "mlod/fidelity/posed_mesh.hpp"
#include "mlod/fidelity/surface_sampling.hpp"
#include "mlod/fidelity/triangle_bvh.hpp"

namespace mlod {

// From the samples of one surface to the other surface.
struct DirectedDistance {
    double sum_squared = 0.0;  // sum of squared distances (exact RMS merging across frames)
    double max = 0.0;  // over the samples and, with SamplingOptions::vertices_in_max, the vertices
    uint32_t samples = 0;
    double rms() const noexcept;
};

struct SurfaceDistance {
    DirectedDistance a_to_b;
    DirectedDistance b_to_a;
    double rms = 0.0;  // over the samples of both surfaces together
    double max = 0.0;  // Hausdorff: the larger directed max
};

// Distances from `samples` to the surface held by `target`.
DirectedDistance directedDistance(const Array<Vec3>& samples, const TriangleBvh& target) noexcept;

// Largest distance from the vertices `mesh` uses to the surface held by `target`; `seen` is scratch.
double vertexMaxDistance(const PosedMesh& mesh, const TriangleBvh& target, Array<uint8_t>& seen) noexcept;

// Combines the two directions. Symmetric by construction: swapping them gives bit-identical rms and max.
SurfaceDistance combineDirections(const DirectedDistance& a_to_b, const DirectedDistance& b_to_a) noexcept;

// Reusable buffers, so a measure over many frames allocates once.
struct SurfaceDistanceScratch {
    Array<Vec3> samples_a, samples_b;
    TriangleBvh bvh_a, bvh_b;
    Array<uint8_t> seen;
};

// Both meshes are validated first (InvalidArgument with a message naming "a" or "b").
// Deterministic; d(a, b) and d(b, a) agree bit for bit.
Result symmetricDistance(const PosedMesh& a, const PosedMesh& b, const SamplingOptions& options, const Logger& log,
                         SurfaceDistance& out);
Result symmetricDistance(const PosedMesh& a, const PosedMesh& b, const SamplingOptions& options, const Logger& log,
                         SurfaceDistanceScratch& scratch, SurfaceDistance& out);

}  // namespace mlod
