// Deterministic, area-weighted point samples on a triangle surface.
#pragma once
#include <cstdint>

#include "mlod/core/containers.hpp"
#include "mlod/fidelity/posed_mesh.hpp"

namespace mlod {

struct SamplingOptions {
    uint32_t samples = 4096;           // points per surface (per frame); 0 is taken as 1
    uint64_t seed = 0x6d6c6f6466696431; // our own generator (SplitMix64): same seed, same points
    // Also measure from every vertex used by a triangle, for the max only (the RMS stays area-weighted):
    // a simplifier's worst error usually sits on a removed tip, which random points would miss.
    bool vertices_in_max = true;
};

// Stratified over the cumulative area: sample i lands at area fraction (i + r_i) / samples,
// so every triangle gets its share and no two runs differ. A surface of zero total area
// (every triangle degenerate) is sampled at its triangles' corners instead.
// The mesh must have passed validatePosedMesh. Replaces the contents of `out`.
void sampleSurface(const PosedMesh& mesh, const SamplingOptions& options, Array<Vec3>& out);

}  // namespace mlod
