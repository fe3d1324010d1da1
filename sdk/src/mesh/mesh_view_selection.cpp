// View-dependent selective LoD: back-facing and off-screen patches collapse first.
#include <cmath>

#include "mlod/mesh/mesh_lod_state.hpp"

namespace mlod {

// How much a patch shows: 0 hidden (outside a frustum plane, or the eye behind the plane of
// every triangle in its normal cone: Hoppe 1997's cone test with the sphere radius as
// margin), 1 turned away on average (its mean normal points away from the eye), 2 facing.
uint32_t MeshLodState::recordVisibility(uint32_t r, const MeshLodView& view) const noexcept {
    const RecordBounds& b = lod_->bounds[r];
    if (view.use_frustum)
        for (const Vec4& p : view.planes)
            if (glm::dot(Vec3(p), b.center) + p.w < -b.radius) return 0;
    const Vec3 d = b.center - view.eye;
    const float along = glm::dot(b.cone_axis, d);
    if (b.cone_sin < 1.0f && along > b.cone_sin * glm::length(d) + b.radius) return 0;
    return along > 0.0f ? 1 : 2;
}

Result MeshLodState::setViewDependent(uint32_t count, const MeshLodView& view) noexcept {
    if (!lod_ || !isFinite(view.eye)) return Result::InvalidArgument;
    const uint32_t nr = lod_->recordCount();
    // 1. Refine the patches facing the eye (newest first, so children go before parents).
    for (uint32_t r = nr; r-- > 0;)
        if (testBit(applied_, r) && recordVisibility(r, view) == 2 && canUndo(r)) undoRecord(r);
    // 2. Coarsen down to `count`: hidden patches, then turned-away ones, then the rest, each in build order.
    for (uint32_t pass = 0; pass < 3 && triangle_count_ > count; ++pass)
        for (uint32_t r = 0; r < nr && triangle_count_ > count; ++r)
            if (!testBit(applied_, r) && recordVisibility(r, view) <= pass && canApply(r)) applyRecord(r);
    // 3. Too coarse (patches collapsed for an earlier view): give triangles back, most visible first.
    for (uint32_t pass = 0; pass < 3; ++pass)
        for (uint32_t r = nr; r-- > 0;) {
            const CollapseRecord& rec = lod_->records[r];
            if (triangle_count_ + rec.removed_count - rec.added_count > count) continue;
            if (testBit(applied_, r) && recordVisibility(r, view) >= 2 - pass && canUndo(r)) undoRecord(r);
        }
    return Result::Ok;
}

}  // namespace mlod
