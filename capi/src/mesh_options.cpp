#include "mesh_options.hpp"

#include "boundary.hpp"

namespace mlod::capi {

Result readMeshLodOptions(const mlod_mesh_lod_desc* in, const char* function, const char* context, const Logger& log,
                          MeshLodOptions& options) {
    mlod_mesh_lod_desc desc{};  // NULL: every option at its default
    if (in) {
        const Result read = readDesc(log, function, "mesh desc", in, sizeof(uint32_t), desc);
        if (!ok(read)) return read;
    }
    if (desc.cost > MLOD_MESH_COST_COMPACTNESS)
        return fail(log, Result::InvalidArgument, "%s: %s: cost %u is not an MLOD_MESH_COST_* value", function, context,
                    desc.cost);
    if (desc.eligibility > MLOD_MESH_ELIGIBILITY_ALL)
        return fail(log, Result::InvalidArgument, "%s: %s: eligibility %u is not an MLOD_MESH_ELIGIBILITY_* value",
                    function, context, desc.eligibility);
    if ((desc.flags & ~MLOD_MESH_LOCK_SEAMS) != 0u)
        return fail(log, Result::InvalidArgument, "%s: %s: flags 0x%x has unknown bits (MLOD_MESH_LOCK_SEAMS only)",
                    function, context, desc.flags);
    options.cost = desc.cost == MLOD_MESH_COST_COMPACTNESS ? CollapseCost::Compactness : CollapseCost::PoseQuadric;
    // The pose quadric orders edge steps (the default); compactness, a triangle measure, the
    // paper's triangle steps.
    options.step = options.cost == CollapseCost::Compactness ? CollapseStep::Triangle : CollapseStep::Edge;
    options.eligibility = static_cast<EligibilityRule>(desc.eligibility);
    if (desc.tau != 0.0f) options.tau = desc.tau;
    if (desc.max_influences != 0u) options.max_influences = desc.max_influences;
    if (desc.max_normal_change_degrees != 0.0f) options.max_normal_change_degrees = desc.max_normal_change_degrees;
    if (desc.max_valence != 0u) options.max_valence = desc.max_valence;
    options.lock_seams = (desc.flags & MLOD_MESH_LOCK_SEAMS) != 0u;
    if (desc.pose_samples != 0u) options.pose_samples = desc.pose_samples;
    options.max_records = desc.max_records;
    return Result::Ok;
}

}  // namespace mlod::capi
