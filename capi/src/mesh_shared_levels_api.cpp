// Shared mesh levels behind the C ABI: the N progressive index buffers built with the mesh
// LoD (desc.shared_level_count) that a whole crowd draws, so a character's mesh state is
// one level number. Read-only queries; nothing here allocates.
#include <cstring>

#include "boundary.hpp"
#include "mesh_lod_handle.hpp"

namespace mlod::capi {
namespace {

Result checkSharedLevel(const mlod_mesh_lod& l, const char* fn, uint32_t level) {
    if (level < l.shared.levelCount()) return Result::Ok;
    return fail(l.log, Result::InvalidArgument, "%s: %s: shared level %u is out of range (%u shared levels)", fn,
                context(l), level, l.shared.levelCount());
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level_count(const mlod_mesh_lod* lod,
                                                                    uint32_t* out_level_count) {
    constexpr const char* fn = "mlod_mesh_lod_get_shared_level_count";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        if (!out_level_count) return fail(l.log, Result::InvalidArgument, "%s: out_level_count is NULL", fn);
        *out_level_count = l.shared.levelCount();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level(const mlod_mesh_lod* lod, uint32_t level,
                                                              mlod_mesh_shared_level* out_level) {
    constexpr const char* fn = "mlod_mesh_lod_get_shared_level";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        constexpr size_t kMinimal = MLOD_PREFIX_END(mlod_mesh_shared_level, triangle_count);
        if (!out_level) return fail(l.log, Result::InvalidArgument, "%s: out_level is NULL", fn);
        const Result size = checkStructSize<mlod_mesh_shared_level>(l.log, fn, "out_level", out_level->struct_size, kMinimal);
        if (!ok(size)) return size;
        const Result r = checkSharedLevel(l, fn, level);
        if (!ok(r)) return r;
        mlod_mesh_shared_level info{};
        info.triangle_count = l.shared.levelTriangleCount(level);
        info.record_level = l.shared.record_level[level];
        info.max_error_m = l.shared.levelError(level).max_m;
        info.rms_error_m = l.shared.levelError(level).rms_m;
        return writeOutput(l.log, fn, "out_level", out_level, kMinimal, info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level_ranges(const mlod_mesh_lod* lod, uint32_t level,
                                                                     mlod_material_range* out_ranges,
                                                                     uint32_t range_capacity,
                                                                     uint32_t* out_range_count) {
    constexpr const char* fn = "mlod_mesh_lod_get_shared_level_ranges";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        const Result r = checkSharedLevel(l, fn, level);
        if (!ok(r)) return r;
        const uint32_t count = l.shared.materials_per_level;
        if (count > 0 && (!out_ranges || range_capacity < count))
            return fail(l.log, Result::InvalidArgument, "%s: %s: output is NULL or range_capacity %u is below %u ranges",
                        fn, context(l), range_capacity, count);
        const MaterialRange* in = l.shared.levelRanges(level);
        for (uint32_t i = 0; i < count; ++i)
            out_ranges[i] = mlod_material_range{in[i].first_triangle, in[i].triangle_count, in[i].material};
        if (out_range_count) *out_range_count = count;
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_write_shared_level_indices(const mlod_mesh_lod* lod, uint32_t level,
                                                                        void* out_indices, uint32_t index_size,
                                                                        uint32_t index_capacity,
                                                                        uint32_t* out_index_count) {
    constexpr const char* fn = "mlod_mesh_lod_write_shared_level_indices";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        Result r = checkSharedLevel(l, fn, level);
        if (!ok(r)) return r;
        const uint32_t count = l.shared.levelTriangleCount(level) * 3u;
        r = checkIndexOutput(l, fn, out_indices, index_size, index_capacity, count);
        if (!ok(r)) return r;
        const uint32_t* in = l.shared.levelIndices(level);
        if (index_size == 4) {
            if (count > 0) std::memcpy(out_indices, in, sizeof(uint32_t) * count);
        } else {
            uint16_t* out = static_cast<uint16_t*>(out_indices);  // fits: checkIndexOutput bounds the vertex count
            for (uint32_t i = 0; i < count; ++i) out[i] = static_cast<uint16_t>(in[i]);
        }
        if (out_index_count) *out_index_count = count;
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_shared_level_for_ratio(const mlod_mesh_lod* lod, float ratio,
                                                                    uint32_t* out_level) {
    constexpr const char* fn = "mlod_mesh_lod_shared_level_for_ratio";
    return lodQuery(lod, fn, [&](const mlod_mesh_lod& l) -> Result {
        if (!out_level) return fail(l.log, Result::InvalidArgument, "%s: out_level is NULL", fn);
        if (l.shared.levelCount() == 0)
            return fail(l.log, Result::InvalidArgument,
                        "%s: %s: the mesh LoD has no shared levels (built with shared_level_count 0)", fn, context(l));
        if (!(ratio > 0.0f && ratio <= 1.0f))
            return fail(l.log, Result::InvalidArgument, "%s: %s: ratio %g is outside (0, 1]", fn, context(l),
                        static_cast<double>(ratio));
        return l.shared.levelForRatio(ratio, out_level);
    });
}

}  // extern "C"
