#include <stdio.h>

#include "host.h"

static const char* const kLayerNames[MLOD_LAYER_COUNT] = {"skeleton", "mesh", "motion"};

void host_print_frame(uint32_t frame, double seconds, const mlod_frame_stats* s) {
    printf("frame %4u  %7.3f ms  joints %5.1f%%  triangles %5.1f%%  skinned vertices %5.1f%%  error max %.2f px"
           " mean %.2f px\n",
           frame, seconds * 1e3, 100.0 * (double)s->joints / (double)s->full_joints,
           100.0 * (double)s->triangles / (double)s->full_triangles,
           100.0 * (double)s->vertices / (double)s->full_vertices, (double)s->max_error_px, (double)s->mean_error_px);
}

static double percent(double part, double whole) { return whole > 0.0 ? 100.0 * part / whole : 0.0; }

void host_print_report(const host_options* o, const host_totals* lod, const host_totals* full) {
    uint32_t layer, level;
    if (o->asset_count > 1) {
        printf("\n%u characters of %u character types (", o->characters, o->asset_count);
        for (level = 0; level < o->asset_count; ++level) printf("%s%s", level ? ", " : "", o->asset_paths[level]);
        printf("), %u frames, %s mesh levels, %s\n", lod->frames, o->incremental ? "incremental" : "shared",
               o->skin ? "CPU skinning of every re-posed character" : "no CPU skinning");
    } else {
        printf("\n%u characters of %s, %u frames, %s mesh levels, %s\n", o->characters, o->asset_path, lod->frames,
               o->incremental ? "incremental" : "shared",
               o->skin ? "CPU skinning of every re-posed character" : "no CPU skinning");
    }
    printf("metric: screen error (the default), %.2f px tolerance at 1080 px, 60 deg; largest projected error of"
           " any frame %.3f px\n", 1.0, lod->max_error_px);
    printf("per character: %u bytes of LoD state, %u bytes of palette output\n", lod->state_bytes,
           lod->palette_bytes);
    printf("characters per level (last frame; level 0 = full detail):\n");
    for (layer = 0; layer < MLOD_LAYER_COUNT; ++layer) {
        printf("  %-9s", kLayerNames[layer]);
        for (level = 0; level < lod->level_count[layer] && level < 16; ++level)
            printf("  L%u %6u", level, lod->histogram[layer][level]);
        printf("\n");
    }
    printf("LoD against full detail, summed over the frames:\n");
    printf("  %-17s %14s %14s %8s\n", "", "processed", "full detail", "share");
    printf("  %-17s %14.0f %14.0f %7.1f%%\n", "joints", lod->joints, lod->full_joints,
           percent(lod->joints, lod->full_joints));
    printf("  %-17s %14.0f %14.0f %7.1f%%\n", "triangles", lod->triangles, lod->full_triangles,
           percent(lod->triangles, lod->full_triangles));
    printf("  %-17s %14.0f %14.0f %7.1f%%\n", "skinned vertices", lod->vertices, lod->full_vertices,
           percent(lod->vertices, lod->full_vertices));
    printf("  %-17s %11.3f ms", "frame time (CPU)", 1e3 * lod->seconds / lod->frames);
    if (full && full->frames > 0)
        printf("  full detail %.3f ms: %.2fx faster\n", 1e3 * full->seconds / full->frames,
               lod->seconds > 0.0 ? full->seconds / lod->seconds : 0.0);
    else
        printf("\n");
}
