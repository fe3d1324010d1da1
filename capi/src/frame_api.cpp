// Crowd frames behind the C ABI: begin_frame, update_range, and the crowd-wide outputs
// (the first type's vertex buffer, totals, level histograms).
#include "character_type_handle.hpp"
#include "context_handle.hpp"

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_context_begin_frame(mlod_context* context, const mlod_frame_desc* desc) {
    constexpr const char* fn = "mlod_context_begin_frame";
    return contextCall(context, fn, [&](mlod_context& c) -> Result {
        mlod_frame_desc d;
        const Result read = readDesc(c.log, fn, "desc", desc, MLOD_PREFIX_END(mlod_frame_desc, dt), d);
        if (!ok(read)) return read;
        CrowdFrame frame;
        frame.camera.eye = Vec3(d.eye[0], d.eye[1], d.eye[2]);
        if (d.vertical_fov != 0.0f) frame.camera.vertical_fov = d.vertical_fov;
        if (d.viewport_height != 0.0f) frame.camera.viewport_height = d.viewport_height;
        frame.camera.forward = Vec3(d.forward[0], d.forward[1], d.forward[2]);
        frame.camera.viewport_width = d.viewport_width;
        frame.dt = d.dt;
        frame.budget = static_cast<CrowdBudget>(d.budget);
        frame.budget_limit = d.budget_limit;
        return c.context.beginFrame(frame);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_context_update_range(mlod_context* context, uint32_t first, uint32_t count,
                                                         void* scratch, uint32_t scratch_size) {
    return contextCall(context, "mlod_context_update_range", [&](mlod_context& c) {
        return c.context.updateRange(first, count, scratch, scratch_size);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_job_ranges(const mlod_context* context, uint32_t phases,
                                                           uint32_t job_count, mlod_job_range* out_ranges) {
    static_assert(MLOD_MAX_JOBS == kMaxCrowdJobs && MLOD_JOB_UPDATE == kCrowdJobUpdate && MLOD_JOB_SKIN == kCrowdJobSkin,
                  "the C constants are the run-time's");
    return contextCall(context, "mlod_context_get_job_ranges",
                       [&](const mlod_context& c) { return c.context.jobRanges(phases, job_count, out_ranges); });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_vertex_buffer(const mlod_context* context, float* out_positions,
                                                              float* out_normals, float* out_uv0,
                                                              uint16_t* out_joints, float* out_weights,
                                                              uint32_t vertex_capacity) {
    constexpr const char* fn = "mlod_context_get_vertex_buffer";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        return copyVertexBuffer(c.context.type(0), fn, c.name(), c.log, out_positions, out_normals, out_uv0, out_joints,
                                out_weights, vertex_capacity);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_stats(const mlod_context* context, mlod_frame_stats* out_stats) {
    constexpr const char* fn = "mlod_context_get_stats";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        const CrowdStats s = c.context.stats();
        mlod_frame_stats out{};
        out.characters = s.characters;
        out.updated = s.updated;
        out.joints = s.joints;
        out.full_joints = s.full_joints;
        out.triangles = s.triangles;
        out.full_triangles = s.full_triangles;
        out.vertices = s.vertices;
        out.full_vertices = s.full_vertices;
        out.budget_feasible = s.budget_feasible ? 1u : 0u;
        out.budget_demoted = s.budget_demoted;
        out.max_error_px = s.max_error_px;
        out.mean_error_px = s.mean_error_px;
        return writeOutput(c.log, fn, "out_stats", out_stats, MLOD_PREFIX_END(mlod_frame_stats, characters), out);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_context_get_level_histogram(const mlod_context* context, uint32_t layer,
                                                                uint32_t* out_counts, uint32_t capacity) {
    constexpr const char* fn = "mlod_context_get_level_histogram";
    return contextCall(context, fn, [&](const mlod_context& c) -> Result {
        if (layer >= kLodLayerCount)
            return fail(c.log, Result::InvalidArgument, "%s: layer %u is not an MLOD_LAYER_* value", fn, layer);
        const uint32_t levels = c.context.levelCount(static_cast<LodLayer>(layer));
        if (!out_counts || capacity < levels)
            return fail(c.log, Result::InvalidArgument, "%s: output is NULL or capacity %u is below %u levels", fn,
                        capacity, levels);
        c.context.levelHistogram(static_cast<LodLayer>(layer), out_counts);
        return Result::Ok;
    });
}

}  // extern "C"
