/* --checksum FILE: the bindings' shared scenario (docs/bindings.md, "The shared scenario"),
 * whose hash every binding's test compares with this one. The distance metric, with every
 * other desc field at its default; 100 characters at x = 1 + 2 i m,
 * playback time i / 64 s; 60 frames of dt 1/64 s seen from (0, 1.5, 0); then character 30's (61 m)
 * index buffer (uint32) and CPU-skinned positions (the whole vertex buffer, zeroed first,
 * stride 12) hashed with FNV-1a 64 over their little-endian bytes, indices first.
 * FILE gets one line: the hash as 16 lowercase hex digits, the index count, the vertex count. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host.h"

#define SCENARIO_CHARACTERS 100u
#define SCENARIO_FRAMES 60u
#define SCENARIO_CHARACTER 30u

static uint64_t fnv1a_u32(uint64_t hash, uint32_t value) {
    int byte;
    for (byte = 0; byte < 4; ++byte) {
        hash ^= (value >> (8 * byte)) & 0xFFu;
        hash *= 1099511628211ull; /* 0x100000001b3 */
    }
    return hash;
}

int host_write_checksum(const mlod_asset* asset, mlod_logger logger, const char* path) {
    mlod_context_desc desc;
    mlod_context_info info;
    mlod_context* ctx = NULL;
    mlod_character_id ids[SCENARIO_CHARACTERS];
    uint32_t* indices = NULL;
    float* positions = NULL;
    void* scratch = NULL;
    uint32_t i, index_count = 0;
    uint64_t hash = 14695981039346656037ull; /* 0xcbf29ce484222325 */
    int status = 1;
    FILE* out;
    MLOD_INIT(&desc);
    desc.max_characters = SCENARIO_CHARACTERS;
    desc.metric = MLOD_LOD_DISTANCE; /* explicit: the default metric may change between versions */
    desc.logger = logger;
    if (mlod_context_create(asset, &desc, MLOD_HEADER_VERSION, &ctx) != MLOD_OK) goto fail;
    MLOD_INIT(&info);
    if (mlod_context_get_info(ctx, &info) != MLOD_OK) goto fail;
    scratch = malloc(info.scratch_size);
    indices = (uint32_t*)malloc(sizeof(uint32_t) * info.max_index_count);
    positions = (float*)calloc((size_t)info.vertex_buffer_size * 3u, sizeof(float));
    if (!scratch || !indices || !positions) goto fail;
    for (i = 0; i < SCENARIO_CHARACTERS; ++i) {
        mlod_character_desc c;
        MLOD_INIT(&c);
        c.position[0] = 1.0f + 2.0f * (float)i;
        c.time = (float)i / 64.0f;
        if (mlod_character_create(ctx, &c, &ids[i]) != MLOD_OK) goto fail;
    }
    for (i = 0; i < SCENARIO_FRAMES; ++i) {
        mlod_frame_desc f;
        MLOD_INIT(&f);
        f.eye[1] = 1.5f;
        f.dt = 1.0f / 64.0f;
        if (mlod_context_begin_frame(ctx, &f) != MLOD_OK ||
            mlod_context_update_range(ctx, 0, info.max_characters, scratch, info.scratch_size) != MLOD_OK)
            goto fail;
    }
    if (mlod_character_write_indices(ctx, ids[SCENARIO_CHARACTER], 4, indices, info.max_index_count, &index_count) !=
            MLOD_OK ||
        mlod_character_skin(ctx, ids[SCENARIO_CHARACTER], scratch, info.scratch_size, positions, 12, NULL, 12,
                            info.vertex_buffer_size) != MLOD_OK)
        goto fail;
    for (i = 0; i < index_count; ++i) hash = fnv1a_u32(hash, indices[i]);
    for (i = 0; i < 3u * info.vertex_buffer_size; ++i) {
        uint32_t bits;
        memcpy(&bits, &positions[i], sizeof(bits));
        hash = fnv1a_u32(hash, bits);
    }
    out = fopen(path, "w");
    if (!out) {
        fprintf(stderr, "mlod_host_c: --checksum %s: cannot write the file\n", path);
        goto fail;
    }
    fprintf(out, "%08lx%08lx %u %u\n", (unsigned long)(hash >> 32), (unsigned long)(hash & 0xFFFFFFFFu), index_count,
            info.vertex_buffer_size);
    status = fclose(out) == 0 ? 0 : 1;
fail:
    if (status != 0) fprintf(stderr, "mlod_host_c: the checksum scenario failed\n");
    free(scratch);
    free(indices);
    free(positions);
    mlod_context_destroy(ctx);
    return status;
}
