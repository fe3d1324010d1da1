// Selective and view-dependent mesh LoD behind the C ABI: record queries, apply / undo of
// single records with their dependencies checked (and named in the log), progressive level
// set / get, and the view-dependent selection. Nothing here allocates.
#include <cstring>

#include "boundary.hpp"
#include "mesh_lod_handle.hpp"

namespace mlod::capi {
namespace {

const uint32_t* parentsOf(const MeshLod& lod, const CollapseRecord& rec) noexcept {
    return lod.dependencies.data() + rec.parents_first;
}
const uint32_t* childrenOf(const MeshLod& lod, const CollapseRecord& rec) noexcept {
    return lod.dependencies.data() + rec.children_first;
}

// Says why apply(record) is refused, naming the record and the blocking parent.
Result refuseApply(const mlod_mesh_lod& l, const MeshLodState& state, const char* fn, uint32_t record) {
    if (state.isApplied(record))
        return fail(l.log, Result::InvalidArgument, "%s: %s: record %u is already applied", fn, context(l), record);
    const CollapseRecord& rec = l.lod.records[record];
    for (uint32_t i = 0; i < rec.parents_count; ++i) {
        const uint32_t parent = parentsOf(l.lod, rec)[i];
        if (!state.isApplied(parent))
            return fail(l.log, Result::InvalidArgument, "%s: %s: record %u needs its parent %u applied first", fn,
                        context(l), record, parent);
    }
    return fail(l.log, Result::Internal, "%s: %s: record %u was refused for no known reason", fn, context(l), record);
}

Result refuseUndo(const mlod_mesh_lod& l, const MeshLodState& state, const char* fn, uint32_t record) {
    if (!state.isApplied(record))
        return fail(l.log, Result::InvalidArgument, "%s: %s: record %u is not applied", fn, context(l), record);
    const CollapseRecord& rec = l.lod.records[record];
    for (uint32_t i = 0; i < rec.children_count; ++i) {
        const uint32_t child = childrenOf(l.lod, rec)[i];
        if (state.isApplied(child))
            return fail(l.log, Result::InvalidArgument, "%s: %s: record %u needs its child %u undone first", fn,
                        context(l), record, child);
    }
    return fail(l.log, Result::Internal, "%s: %s: record %u was refused for no known reason", fn, context(l), record);
}

// The caller's view -> MeshLodView; InvalidArgument (logged) for a short struct, unknown
// flags or a non-finite value.
Result readView(const mlod_mesh_lod& l, const char* fn, const mlod_mesh_view* in, MeshLodView& out) {
    mlod_mesh_view view;
    const Result read = readDesc(l.log, fn, "view", in, MLOD_PREFIX_END(mlod_mesh_view, eye), view);
    if (!ok(read)) return read;
    if ((view.flags & ~MLOD_MESH_VIEW_FRUSTUM) != 0u)
        return fail(l.log, Result::InvalidArgument, "%s: view->flags 0x%x has unknown bits (MLOD_MESH_VIEW_FRUSTUM only)",
                    fn, view.flags);
    out.eye = Vec3(view.eye[0], view.eye[1], view.eye[2]);
    if (!isFinite(out.eye))
        return fail(l.log, Result::InvalidArgument, "%s: %s: view->eye (%g, %g, %g) is not finite", fn, context(l),
                    static_cast<double>(view.eye[0]), static_cast<double>(view.eye[1]),
                    static_cast<double>(view.eye[2]));
    out.use_frustum = (view.flags & MLOD_MESH_VIEW_FRUSTUM) != 0u;
    if (!out.use_frustum) return Result::Ok;
    if (in->struct_size < MLOD_PREFIX_END(mlod_mesh_view, planes))
        return fail(l.log, Result::InvalidArgument,
                    "%s: view->struct_size is %u: too short for the planes MLOD_MESH_VIEW_FRUSTUM asks for (%zu)", fn,
                    in->struct_size, MLOD_PREFIX_END(mlod_mesh_view, planes));
    for (uint32_t p = 0; p < 6; ++p) {
        const float* q = view.planes + 4 * p;
        out.planes[p] = Vec4(q[0], q[1], q[2], q[3]);
        if (!(isFinite(q[0]) && isFinite(q[1]) && isFinite(q[2]) && isFinite(q[3])))
            return fail(l.log, Result::InvalidArgument, "%s: %s: view->planes: plane %u is not finite", fn, context(l),
                        p);
    }
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_record(const mlod_mesh_lod* lod, uint32_t record,
                                                        mlod_mesh_record_info* out_info) {
    constexpr const char* fn = "mlod_mesh_lod_get_record";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        constexpr size_t kMinimal = MLOD_PREFIX_END(mlod_mesh_record_info, added_triangle_count);
        if (!out_info) return fail(l.log, Result::InvalidArgument, "%s: out_info is NULL", fn);
        const Result size = checkStructSize<mlod_mesh_record_info>(l.log, fn, "out_info", out_info->struct_size, kMinimal);
        if (!ok(size)) return size;
        const Result r = checkRecord(l, fn, record);
        if (!ok(r)) return r;
        const CollapseRecord& rec = l.lod.records[record];
        mlod_mesh_record_info info{};
        info.removed_triangle_count = rec.removed_count;
        info.added_triangle_count = rec.added_count;
        info.vertex_first = rec.vertex_first;
        info.vertex_count = rec.vertex_count;
        info.parent_count = rec.parents_count;
        info.child_count = rec.children_count;
        return writeOutput(l.log, fn, "out_info", out_info, kMinimal, info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_record_dependencies(const mlod_mesh_lod* lod, uint32_t record,
                                                                     uint32_t* out_parents, uint32_t parent_capacity,
                                                                     uint32_t* out_children, uint32_t child_capacity) {
    constexpr const char* fn = "mlod_mesh_lod_get_record_dependencies";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        const Result r = checkRecord(l, fn, record);
        if (!ok(r)) return r;
        const CollapseRecord& rec = l.lod.records[record];
        if (out_parents && parent_capacity < rec.parents_count)
            return fail(l.log, Result::InvalidArgument, "%s: %s: parent_capacity is %u but record %u has %u parents", fn,
                        context(l), parent_capacity, record, rec.parents_count);
        if (out_children && child_capacity < rec.children_count)
            return fail(l.log, Result::InvalidArgument, "%s: %s: child_capacity is %u but record %u has %u children", fn,
                        context(l), child_capacity, record, rec.children_count);
        if (out_parents && rec.parents_count > 0)
            std::memcpy(out_parents, parentsOf(l.lod, rec), sizeof(uint32_t) * rec.parents_count);
        if (out_children && rec.children_count > 0)
            std::memcpy(out_children, childrenOf(l.lod, rec), sizeof(uint32_t) * rec.children_count);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_apply_record(mlod_mesh_state* state, uint32_t record) {
    constexpr const char* fn = "mlod_mesh_state_apply_record";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const Result r = checkRecord(l, fn, record);
        if (!ok(r)) return r;
        if (!s.state.canApply(record)) return refuseApply(l, s.state, fn, record);
        return s.state.apply(record);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_undo_record(mlod_mesh_state* state, uint32_t record) {
    constexpr const char* fn = "mlod_mesh_state_undo_record";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const Result r = checkRecord(l, fn, record);
        if (!ok(r)) return r;
        if (!s.state.canUndo(record)) return refuseUndo(l, s.state, fn, record);
        return s.state.undo(record);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_record_status(const mlod_mesh_state* state, uint32_t record,
                                                                 uint32_t* out_status) {
    constexpr const char* fn = "mlod_mesh_state_get_record_status";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        if (!out_status) return fail(l.log, Result::InvalidArgument, "%s: out_status is NULL", fn);
        const Result r = checkRecord(l, fn, record);
        if (!ok(r)) return r;
        *out_status = (s.state.isApplied(record) ? MLOD_MESH_RECORD_APPLIED : 0u) |
                      (s.state.canApply(record) ? MLOD_MESH_RECORD_CAN_APPLY : 0u) |
                      (s.state.canUndo(record) ? MLOD_MESH_RECORD_CAN_UNDO : 0u);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_level(mlod_mesh_state* state, uint32_t level) {
    constexpr const char* fn = "mlod_mesh_state_set_level";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        if (level > l.lod.recordCount())
            return fail(l.log, Result::InvalidArgument, "%s: %s: level %u is above the record count %u", fn,
                        context(l), level, l.lod.recordCount());
        return s.state.setLevel(level);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_level(const mlod_mesh_state* state,
                                                         mlod_mesh_state_level* out_level) {
    constexpr const char* fn = "mlod_mesh_state_get_level";
    return stateCall(state, fn, [&](const mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        const MeshLodState& m = s.state;
        mlod_mesh_state_level level{};
        level.level = m.level();
        level.applied_count = m.appliedCount();
        level.progressive = m.isProgressive() ? 1u : 0u;
        level.triangle_count = m.triangleCount();
        level.vertex_count = m.vertexCount();
        return writeOutput(l.log, fn, "out_level", out_level, MLOD_PREFIX_END(mlod_mesh_state_level, level), level);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_view_dependent(mlod_mesh_state* state, uint32_t triangle_count,
                                                                  const mlod_mesh_view* view) {
    constexpr const char* fn = "mlod_mesh_state_set_view_dependent";
    return stateCall(state, fn, [&](mlod_mesh_state& s, const mlod_mesh_lod& l) -> Result {
        MeshLodView v;
        const Result r = readView(l, fn, view, v);
        if (!ok(r)) return r;
        return s.state.setViewDependent(triangle_count, v);
    });
}

}  // extern "C"
