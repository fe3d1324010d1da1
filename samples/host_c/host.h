/* The sample host's pieces: command-line options, the crowd run, the report. C99. */
#ifndef MLOD_HOST_C_HOST_H
#define MLOD_HOST_C_HOST_H

#include <stdint.h>

#include "mlod/mlod.h"

#define HOST_MAX_TYPES 16

typedef struct host_options {
    const char* asset_path;  /* the first of asset_paths */
    const char* asset_paths[HOST_MAX_TYPES];  /* one character type each; characters take them in turn */
    uint32_t asset_count;
    uint32_t characters;  /* spread on a grid from about 1 to 200 m from the camera's start */
    uint32_t frames;
    uint32_t jobs;        /* update_range calls per frame, as an engine splits work over its workers */
    int skin;             /* CPU Power-Skinned output for every character every frame */
    int incremental;      /* per-character incremental mesh collapse/undo instead of shared levels */
    int compare;          /* also run the same frames at full detail and print the speed-up */
    int quiet;            /* no per-frame lines */
    const char* checksum; /* --checksum FILE: run the bindings' shared scenario, write its hash */
} host_options;

/* Exit codes, as the mlod CLI's (docs/getting_started.md). */
#define HOST_EXIT_OK 0
#define HOST_EXIT_USAGE 1 /* bad command line */
#define HOST_EXIT_INPUT 2 /* the asset could not be used, or a call failed */

/* HOST_PARSE_RUN to run; otherwise the exit code (usage printed: on stdout for --help with
 * HOST_EXIT_OK, on stderr with the problem for HOST_EXIT_USAGE). Unknown, repeated and
 * incomplete options are refused. */
#define HOST_PARSE_RUN (-1)
int host_parse_options(int argc, char** argv, host_options* out);

/* What one run measured, summed over its frames. */
typedef struct host_totals {
    double seconds;      /* CPU time of begin_frame + update_range + outputs */
    double joints, full_joints;
    double triangles, full_triangles;
    double vertices, full_vertices;
    uint32_t frames;
    uint32_t histogram[MLOD_LAYER_COUNT][16]; /* characters per level on the last frame */
    uint32_t level_count[MLOD_LAYER_COUNT];
    float max_error_px;     /* the largest mlod_frame_stats.max_error_px of any frame */
    uint32_t state_bytes;   /* per character, from mlod_context_info */
    uint32_t palette_bytes;
} host_totals;

/* The bindings' shared scenario on `asset`; writes its hash line to `path`. 0 on success. */
int host_write_checksum(const mlod_asset* asset, mlod_logger logger, const char* path);

void host_print_frame(uint32_t frame, double seconds, const mlod_frame_stats* stats);
void host_print_report(const host_options* options, const host_totals* lod, const host_totals* full);

#endif
