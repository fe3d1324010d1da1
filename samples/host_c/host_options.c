#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host.h"

static void usage(void) {
    fprintf(stderr,
            "usage: mlod_host_c ASSET.glb [--characters N] [--frames N] [--jobs N] [--no-skin]\n"
            "                   [--incremental] [--compare] [--quiet] [--checksum FILE]\n"
            "  Runs a crowd of N characters (default 1000) on a grid from 1 to 200 m for the given\n"
            "  frames (default 300) while the camera walks through it, and prints the LoD table.\n"
            "  --checksum FILE runs the bindings' shared scenario instead and writes its hash.\n");
}

static int read_count(const char* text, uint32_t min, uint32_t max, uint32_t* out) {
    char* end = NULL;
    unsigned long v = strtoul(text, &end, 10);
    if (!end || *end != '\0' || text[0] == '-' || v < min || v > max) return 0;
    *out = (uint32_t)v;
    return 1;
}

int host_parse_options(int argc, char** argv, host_options* out) {
    int i;
    memset(out, 0, sizeof(*out));
    out->characters = 1000;
    out->frames = 300;
    out->jobs = 4;
    out->skin = 1;
    for (i = 1; i < argc; ++i) {
        const char* a = argv[i];
        const int has_value = i + 1 < argc;
        if (strcmp(a, "--characters") == 0 && has_value) {
            if (!read_count(argv[++i], 1, 1u << 24, &out->characters)) {
                fprintf(stderr, "mlod_host_c: --characters %s: expected 1..16777216\n", argv[i]);
                return 1;
            }
        } else if (strcmp(a, "--frames") == 0 && has_value) {
            if (!read_count(argv[++i], 1, 1000000, &out->frames)) {
                fprintf(stderr, "mlod_host_c: --frames %s: expected 1..1000000\n", argv[i]);
                return 1;
            }
        } else if (strcmp(a, "--jobs") == 0 && has_value) {
            if (!read_count(argv[++i], 1, 1024, &out->jobs)) {
                fprintf(stderr, "mlod_host_c: --jobs %s: expected 1..1024\n", argv[i]);
                return 1;
            }
        } else if (strcmp(a, "--no-skin") == 0) {
            out->skin = 0;
        } else if (strcmp(a, "--incremental") == 0) {
            out->incremental = 1;
        } else if (strcmp(a, "--compare") == 0) {
            out->compare = 1;
        } else if (strcmp(a, "--checksum") == 0 && has_value) {
            out->checksum = argv[++i];
        } else if (strcmp(a, "--quiet") == 0) {
            out->quiet = 1;
        } else if (a[0] != '-' && !out->asset_path) {
            out->asset_path = a;
        } else {
            fprintf(stderr, "mlod_host_c: unknown or incomplete option %s\n", a);
            usage();
            return 1;
        }
    }
    if (!out->asset_path) {
        usage();
        return 1;
    }
    return 0;
}
