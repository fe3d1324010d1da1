#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host.h"

static void usage(FILE* to) {
    fprintf(to,
            "usage: mlod_host_c ASSET.glb [ASSET...] [--characters N] [--frames N] [--jobs N] [--no-skin]\n"
            "                   [--incremental] [--compare] [--quiet] [--checksum FILE]\n"
            "  Runs a crowd of N characters (default 1000) on a grid from 1 to 200 m for the given\n"
            "  frames (default 300) while the camera walks through it, and prints the LoD table.\n"
            "  Each ASSET (up to 16; glTF, or an .mlod cache file from mlod cook) is one character\n"
            "  type; the characters take them in turn,\n"
            "  in one context under one controller.\n"
            "  --checksum FILE runs the bindings' shared scenario instead (first ASSET) and writes its hash.\n");
}

static int read_count(const char* text, uint32_t min, uint32_t max, uint32_t* out) {
    char* end = NULL;
    unsigned long v = strtoul(text, &end, 10);
    if (!end || *end != '\0' || text[0] == '-' || v < min || v > max) return 0;
    *out = (uint32_t)v;
    return 1;
}

/* The options that take a value, and the flags; each may be given once. */
static const char* const kOptions[] = {"--characters", "--frames", "--jobs", "--no-skin",
                                       "--incremental", "--compare", "--quiet", "--checksum"};
#define HOST_OPTION_COUNT (sizeof(kOptions) / sizeof(kOptions[0]))

static int option_index(const char* a) {
    size_t k;
    for (k = 0; k < HOST_OPTION_COUNT; ++k)
        if (strcmp(a, kOptions[k]) == 0) return (int)k;
    return -1;
}

static int usage_error(const char* what, const char* a) {
    fprintf(stderr, "mlod_host_c: %s %s\n", what, a);
    usage(stderr);
    return HOST_EXIT_USAGE;
}

int host_parse_options(int argc, char** argv, host_options* out) {
    int i;
    int seen[HOST_OPTION_COUNT] = {0};
    memset(out, 0, sizeof(*out));
    out->characters = 1000;
    out->frames = 300;
    out->jobs = 4;
    out->skin = 1;
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const int k = option_index(a);
        uint32_t* count = NULL;
        uint32_t min = 1, max = 0;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout);
            return HOST_EXIT_OK;
        }
        if (k < 0) {
            if (a[0] != '-' && out->asset_count < HOST_MAX_TYPES) {
                out->asset_paths[out->asset_count++] = a;
                if (!out->asset_path) out->asset_path = a;
                continue;
            }
            return usage_error(a[0] == '-' ? "unknown option" : "more than 16 asset paths", a);
        }
        if (seen[k]++) return usage_error("option given twice:", a);
        if (strcmp(a, "--characters") == 0) count = &out->characters, max = 1u << 24;
        else if (strcmp(a, "--frames") == 0) count = &out->frames, max = 1000000;
        else if (strcmp(a, "--jobs") == 0) count = &out->jobs, max = 1024;
        else if (strcmp(a, "--no-skin") == 0) out->skin = 0;
        else if (strcmp(a, "--incremental") == 0) out->incremental = 1;
        else if (strcmp(a, "--compare") == 0) out->compare = 1;
        else if (strcmp(a, "--quiet") == 0) out->quiet = 1;
        else { /* --checksum FILE */
            if (i + 1 >= argc) return usage_error("option needs a value:", a);
            out->checksum = argv[++i];
        }
        if (!count) continue;
        if (i + 1 >= argc) return usage_error("option needs a value:", a);
        if (!read_count(argv[++i], min, max, count)) {
            fprintf(stderr, "mlod_host_c: %s %s: expected %u..%u\n", a, argv[i], min, max);
            usage(stderr);
            return HOST_EXIT_USAGE;
        }
    }
    if (!out->asset_path) {
        fprintf(stderr, "mlod_host_c: an asset path is required\n");
        usage(stderr);
        return HOST_EXIT_USAGE;
    }
    return HOST_PARSE_RUN;
}
