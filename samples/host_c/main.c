/* mlod_host_c: the first host and the smoke test. An engine-like frame loop in C99 that
 * uses only mlod.h: load characters, build one character type each (once), spawn a mixed
 * crowd on a grid in one context over every type, walk a camera through it,
 * and each frame call begin_frame, update_range (split in jobs, as a job system would)
 * and the outputs (index buffer for the GPU, CPU Power-Skinned vertices). Prints per-frame
 * times and the LoD table; --compare runs the same frames at full detail as well. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host.h"

/* Each distinct warning once: --compare builds the same asset twice, and the build's warnings
 * (a non-manifold edge...) say nothing new the second time. The host is single-threaded. */
typedef struct host_log {
    uint32_t seen[64]; /* FNV-1a hashes of the warnings printed */
    uint32_t seen_count;
} host_log;

static uint32_t hash_message(const char* s) {
    uint32_t h = 2166136261u;
    for (; *s; ++s) h = (h ^ (uint8_t)*s) * 16777619u;
    return h;
}

static void MLOD_CALL log_to_stderr(mlod_log_level level, const char* message, void* user_data) {
    host_log* log = (host_log*)user_data;
    if (level == MLOD_LOG_INFO) return; /* build summaries: not what the smoke test shows */
    if (level == MLOD_LOG_WARNING && log) {
        const uint32_t h = hash_message(message);
        uint32_t k;
        for (k = 0; k < log->seen_count; ++k)
            if (log->seen[k] == h) return;
        if (log->seen_count < sizeof(log->seen) / sizeof(log->seen[0])) log->seen[log->seen_count++] = h;
    }
    fprintf(stderr, "mlod %s: %s\n", level == MLOD_LOG_ERROR ? "error" : "warning", message);
}

static mlod_logger stderr_logger(host_log* log) {
    mlod_logger logger;
    logger.log = log_to_stderr;
    logger.user_data = log;
    return logger;
}

#define TRY(call)                                                                                 \
    do {                                                                                          \
        const mlod_result try_result_ = (call);                                                   \
        if (try_result_ != MLOD_OK) {                                                             \
            fprintf(stderr, "mlod_host_c: %s failed: %s\n", #call, mlod_result_string(try_result_)); \
            goto fail;                                                                            \
        }                                                                                         \
    } while (0)

/* The host's per-frame buffers, sized once from the context's info. */
typedef struct host_buffers {
    void* scratch;
    uint32_t scratch_size;
    uint32_t* indices;
    float* vertices; /* interleaved position + normal, 6 floats */
    mlod_job_range* jobs; /* this frame's update_range calls, from mlod_context_get_job_ranges */
} host_buffers;

/* The loaded character types: one per asset on the command line. */
typedef struct host_types {
    mlod_asset* assets[HOST_MAX_TYPES];
    mlod_character_type* types[HOST_MAX_TYPES];
    int has_normals[HOST_MAX_TYPES];
    uint32_t count;
} host_types;

/* One run of `frames` frames over a fresh context; full_detail holds every layer at level 0. */
static int run_crowd(const host_options* o, const host_types* types, int full_detail, host_totals* totals) {
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_context* ctx = NULL;
    mlod_character_id* ids = NULL;
    uint32_t* mesh_records = NULL; /* per character: the mesh its index buffer was written for */
    host_buffers buffers;
    uint32_t i, frame, layer, side;
    int status = 1;
    memset(&buffers, 0, sizeof(buffers));
    memset(totals, 0, sizeof(*totals));
    MLOD_INIT(&desc);
    desc.max_characters = o->characters;
    desc.mesh_mode = o->incremental ? MLOD_CROWD_MESH_INCREMENTAL : MLOD_CROWD_MESH_SHARED_LEVELS;
    desc.full_detail_layers = full_detail ? 0x7u : 0u;
    /* desc.metric stays 0: screen error, each character within desc.pixel_tolerance (0: 1 px) */
    /* desc.logger stays zero: the context logs through the first type's (deduplicating) logger */
    TRY(mlod_context_create_for_types((const mlod_character_type* const*)types->types, types->count, &desc,
                                      MLOD_HEADER_VERSION, &ctx));
    MLOD_INIT(&info);
    TRY(mlod_context_get_info(ctx, &info));
    totals->state_bytes = info.state_bytes_per_character;
    totals->palette_bytes = info.palette_bytes_per_character;
    buffers.scratch_size = info.scratch_size;
    buffers.scratch = malloc(info.scratch_size);
    buffers.indices = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    buffers.vertices = (float*)malloc(sizeof(float) * 6 * info.vertex_buffer_size);
    buffers.jobs = (mlod_job_range*)malloc(sizeof(mlod_job_range) * o->jobs);
    ids = (mlod_character_id*)malloc(sizeof(mlod_character_id) * o->characters);
    mesh_records = (uint32_t*)calloc(o->characters, sizeof(uint32_t));
    if (!buffers.scratch || !buffers.indices || !buffers.vertices || !buffers.jobs || !ids || !mesh_records) {
        fprintf(stderr, "mlod_host_c: out of memory for the host buffers\n");
        goto fail;
    }

    /* A square grid from x, z = 1 to about 141 m: the far corner is 200 m from the origin. */
    side = (uint32_t)ceil(sqrt((double)o->characters));
    for (i = 0; i < o->characters; ++i) {
        mlod_character_desc c;
        const float step = side > 1 ? 140.0f / (float)(side - 1) : 0.0f;
        MLOD_INIT(&c);
        c.type = i % types->count;
        c.position[0] = 1.0f + step * (float)(i % side);
        c.position[2] = 1.0f + step * (float)(i / side);
        c.time = 0.013f * (float)i;            /* not all in step */
        c.speed = 0.9f + 0.002f * (float)(i % 100);
        c.yaw = 0.7f * (float)i;
        TRY(mlod_character_create(ctx, &c, &ids[i]));
    }

    for (frame = 0; frame < o->frames; ++frame) {
        mlod_frame_desc f;
        mlod_frame_stats stats;
        const float s = o->frames > 1 ? (float)frame / (float)(o->frames - 1) : 0.0f;
        clock_t start;
        double seconds;
        MLOD_INIT(&f);
        /* The camera walks from the near corner halfway into the crowd and looks around. */
        f.eye[0] = 70.0f * s + 5.0f * sinf(6.0f * s);
        f.eye[1] = 1.7f;
        f.eye[2] = 70.0f * s;
        f.dt = 1.0f / 60.0f;
        f.vertical_fov = 1.0471976f; /* 60 degrees at f.viewport_height = 0: 1080 px */
        /* Looking into the crowd (+X +Z), swaying: with the view direction and the width the
         * controller bounds the pixel scale toward the screen's edges too. */
        f.forward[0] = sinf(0.7853982f + 0.4f * sinf(3.0f * s));
        f.forward[2] = cosf(0.7853982f + 0.4f * sinf(3.0f * s));
        f.viewport_width = 1920.0f;
        start = clock();
        TRY(mlod_context_begin_frame(ctx, &f));
        /* Jobs of about equal cost (a job system would hand one to each worker, then, after
         * they all return, the outputs of the same ranges): slots split by this frame's LoD
         * cost, not by count, so the jobs holding the near characters are not the slow ones. */
        TRY(mlod_context_get_job_ranges(ctx, MLOD_JOB_UPDATE | (o->skin ? MLOD_JOB_SKIN : 0u), o->jobs, buffers.jobs));
        for (i = 0; i < o->jobs; ++i)
            TRY(mlod_context_update_range(ctx, buffers.jobs[i].first, buffers.jobs[i].count, buffers.scratch,
                                          buffers.scratch_size));
        for (i = 0; i < o->characters; ++i) {
            /* Outputs, as an engine takes them: a new index buffer only when the mesh changed
             * (shared levels: a level number), skinning only for re-posed characters (the
             * others keep last frame's vertex buffer: update-rate LoD). */
            mlod_character_lod lod;
            MLOD_INIT(&lod);
            TRY(mlod_character_get_lod(ctx, ids[i], &lod));
            if (lod.mesh_records != mesh_records[i] || frame == 0) {
                uint32_t index_count = 0;
                if (o->incremental) { /* a buffer per character: copied */
                    TRY(mlod_character_write_indices(ctx, ids[i], 4, buffers.indices, info.max_index_count, &index_count));
                } else { /* one of the type's shared level buffers: no copy */
                    const uint32_t* shared = NULL;
                    TRY(mlod_character_get_shared_indices(ctx, ids[i], &shared, &index_count));
                }
                mesh_records[i] = lod.mesh_records;
            }
            if (o->skin && lod.updated)
                TRY(mlod_character_skin(ctx, ids[i], buffers.scratch, buffers.scratch_size, buffers.vertices,
                                        6 * sizeof(float), types->has_normals[i % types->count] ? buffers.vertices + 3 : NULL,
                                        6 * sizeof(float), info.vertex_buffer_size));
        }
        seconds = (double)(clock() - start) / CLOCKS_PER_SEC;
        MLOD_INIT(&stats);
        TRY(mlod_context_get_stats(ctx, &stats));
        totals->seconds += seconds;
        totals->joints += (double)stats.joints;
        totals->full_joints += (double)stats.full_joints;
        totals->triangles += (double)stats.triangles;
        totals->full_triangles += (double)stats.full_triangles;
        totals->vertices += (double)stats.vertices;
        totals->full_vertices += (double)stats.full_vertices;
        if (stats.max_error_px > totals->max_error_px) totals->max_error_px = stats.max_error_px;
        ++totals->frames;
        if (!o->quiet && !full_detail && (frame % 50 == 0 || frame + 1 == o->frames))
            host_print_frame(frame, seconds, &stats);
    }
    for (layer = 0; layer < MLOD_LAYER_COUNT; ++layer) {
        totals->level_count[layer] = info.level_count[layer] < 16 ? info.level_count[layer] : 16;
        if (info.level_count[layer] <= 16)
            TRY(mlod_context_get_level_histogram(ctx, layer, totals->histogram[layer], 16));
    }
    status = 0;
fail:
    free(ids);
    free(mesh_records);
    free(buffers.scratch);
    free(buffers.indices);
    free(buffers.vertices);
    free(buffers.jobs);
    mlod_context_destroy(ctx);
    return status;
}

/* True when the file starts with the LoD cache file's magic (mlod cook's output). */
static int is_cache_file(const char* path) {
    char head[8] = {0};
    FILE* f = fopen(path, "rb");
    size_t n;
    if (!f) return 0;
    n = fread(head, 1, sizeof head, f);
    fclose(f);
    return n == sizeof head && memcmp(head, "MLODTYPE", 8) == 0;
}

/* Loads every asset and builds its character type once (the runs share them); an LoD cache
 * file (mlod cook) is loaded as a built type instead, told by its content. */
static int load_types(const host_options* o, host_log* log, host_types* types) {
    uint32_t t;
    for (t = 0; t < o->asset_count; ++t) {
        mlod_asset_load_desc load;
        mlod_asset_info asset_info;
        mlod_character_type_desc type_desc;
        types->count = t + 1;
        if (is_cache_file(o->asset_paths[t])) {
            mlod_character_type_load_desc cached;
            mlod_character_type_info type_info;
            if (o->checksum) {
                fprintf(stderr, "mlod_host_c: %s: --checksum needs a glTF asset, not a cache file\n", o->asset_paths[t]);
                return 1;
            }
            MLOD_INIT(&cached);
            cached.path = o->asset_paths[t];
            cached.logger = stderr_logger(log);
            TRY(mlod_character_type_load(&cached, MLOD_HEADER_VERSION, &types->types[t]));
            MLOD_INIT(&type_info);
            TRY(mlod_character_type_get_info(types->types[t], &type_info));
            types->has_normals[t] = (type_info.flags & MLOD_ASSET_HAS_NORMALS) != 0u;
            continue;
        }
        MLOD_INIT(&load);
        load.path = o->asset_paths[t];
        load.logger = stderr_logger(log);
        TRY(mlod_asset_load(&load, MLOD_HEADER_VERSION, &types->assets[t]));
        MLOD_INIT(&asset_info);
        TRY(mlod_asset_get_info(types->assets[t], &asset_info));
        types->has_normals[t] = (asset_info.flags & MLOD_ASSET_HAS_NORMALS) != 0u;
        if (o->checksum) continue;  /* the scenario makes its own context from the asset */
        MLOD_INIT(&type_desc);
        TRY(mlod_character_type_create(types->assets[t], &type_desc, MLOD_HEADER_VERSION, &types->types[t]));
    }
    return 0;
fail:
    return 1;
}

static void destroy_types(host_types* types) {
    uint32_t t;
    for (t = 0; t < types->count; ++t) {
        mlod_character_type_destroy(types->types[t]);
        mlod_asset_destroy(types->assets[t]);
    }
}

int main(int argc, char** argv) {
    host_options o;
    host_types types;
    host_totals lod, full;
    host_log log;
    int status = HOST_EXIT_INPUT;
    const int parsed = host_parse_options(argc, argv, &o);
    if (parsed != HOST_PARSE_RUN) return parsed;
    memset(&log, 0, sizeof(log));
    memset(&types, 0, sizeof(types));
    if (load_types(&o, &log, &types) != 0) goto fail;
    if (o.checksum) {
        status = host_write_checksum(types.assets[0], stderr_logger(&log), o.checksum);
        goto fail;
    }
    if (run_crowd(&o, &types, 0, &lod) != 0) goto fail;
    if (o.compare && run_crowd(&o, &types, 1, &full) != 0) goto fail;
    host_print_report(&o, &lod, o.compare ? &full : NULL);
    status = HOST_EXIT_OK;
fail:
    destroy_types(&types);
    return status;
}
