/* The skeleton LoD layer through mlod.h (C99): reduced skeletons over a threshold sweep
 * are nested trees, t = 0 keeps all, t = 1 exactly the non-MINOR joints; the level-0
 * palette equals one computed here from the asset's own keys; bad arguments fail as documented. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_test_util.h"

/* The paper's mode: bind freeze, energy order (labels decide what may go). */
static int paper_mode = 0;

static mlod_skeleton_lod* make_lod(test_state* t, const mlod_asset* asset, counting_heap* heap, captured_log* log) {
    mlod_skeleton_lod_desc desc;
    mlod_skeleton_lod* lod = NULL;
    MLOD_INIT(&desc);
    if (heap) desc.allocator = counting_allocator(heap);
    if (log) desc.logger = capturing_logger(log);
    if (paper_mode) {
        desc.hold = MLOD_SKELETON_HOLD_BIND;
        desc.order = MLOD_SKELETON_ORDER_ENERGY;
    }
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod), MLOD_OK);
    return lod;
}

static uint32_t joint_count_of(const mlod_asset* asset) {
    mlod_asset_info info;
    MLOD_INIT(&info);
    if (mlod_asset_get_info(asset, &info) != MLOD_OK) return 0;
    return info.joint_count;
}

/* Tree, ancestry, remap and threshold-end properties of one extraction; fills kept_mask. */
static void check_reduced(test_state* t, const mlod_reduced_skeleton* reduced, const int32_t* parents,
                          const mlod_joint_label* labels, uint32_t n, float threshold, unsigned char* kept_mask) {
    uint16_t* kept = (uint16_t*)malloc(sizeof(uint16_t) * n);
    int32_t* new_parents = (int32_t*)malloc(sizeof(int32_t) * n);
    uint16_t* remap = (uint16_t*)malloc(sizeof(uint16_t) * n);
    uint32_t kept_count = 0, level = 0, k, j;
    int tree_ok = 1, remap_ok = 1, labels_ok = 1;
    CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(reduced, n, kept, new_parents, remap, &kept_count, &level), MLOD_OK);
    CHECK(t, kept_count >= 1 && kept_count <= n);
    memset(kept_mask, 0, n);
    for (k = 0; k < kept_count; ++k) {
        CHECK(t, kept[k] < n && (k == 0 || kept[k] > kept[k - 1]));
        if (kept[k] < n) kept_mask[kept[k]] = 1;
    }
    for (k = 0; k < kept_count; ++k) {
        /* The new parent is kept and is the nearest kept ancestor in the original tree. */
        int32_t a = parents[kept[k]];
        while (a >= 0 && !kept_mask[a]) a = parents[a];
        if (new_parents[k] != a || (a >= 0 && !kept_mask[a])) tree_ok = 0;
    }
    for (j = 0; j < n; ++j) {
        if (kept_mask[j] && remap[j] != j) remap_ok = 0;
        if (!kept_mask[j]) {
            int32_t a = parents[j];
            while (a >= 0 && !kept_mask[a]) a = parents[a];
            if (a < 0 || remap[j] != (uint16_t)a) remap_ok = 0;
        }
        if (labels[j] == MLOD_LABEL_ROOT && !kept_mask[j]) labels_ok = 0;
        if (paper_mode && labels[j] != MLOD_LABEL_MINOR && !kept_mask[j]) labels_ok = 0;
        if (paper_mode && threshold == 1.0f && labels[j] == MLOD_LABEL_MINOR && kept_mask[j]) labels_ok = 0;
    }
    CHECK(t, tree_ok);
    CHECK(t, remap_ok);
    CHECK(t, labels_ok);
    if (threshold == 0.0f) CHECK(t, kept_count == n && level == 0);
    free(kept);
    free(new_parents);
    free(remap);
}

static void sweep_asset(test_state* t, const char* path) {
    mlod_asset* asset = load_plain(t, path);
    mlod_skeleton_lod* lod = asset ? make_lod(t, asset, NULL, NULL) : NULL;
    mlod_reduced_skeleton* reduced = NULL;
    const uint32_t n = joint_count_of(asset);
    int32_t* parents = (int32_t*)malloc(sizeof(int32_t) * n);
    mlod_joint_label* labels = (mlod_joint_label*)malloc(sizeof(mlod_joint_label) * n);
    float* energies = (float*)malloc(sizeof(float) * n);
    unsigned char* previous = (unsigned char*)malloc(n);
    unsigned char* current = (unsigned char*)malloc(n);
    uint32_t minor = 0, levels = 0, j;
    int clip, step;
    if (!lod) goto done;
    CHECK_RESULT(t, mlod_asset_get_joint_parents(asset, parents, n), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_get_labels(lod, labels, n), MLOD_OK);
    for (j = 0; j < n; ++j) {
        CHECK(t, labels[j] <= MLOD_LABEL_MINOR);
        if (parents[j] < 0) CHECK(t, labels[j] == MLOD_LABEL_ROOT);
        minor += labels[j] == MLOD_LABEL_MINOR;
    }
    CHECK(t, minor > 0); /* both rigs have removable joints */
    CHECK_RESULT(t, mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced), MLOD_OK);
    for (clip = MLOD_ALL_CLIPS; clip <= 0; ++clip) {
        int energies_ok = 1;
        CHECK_RESULT(t, mlod_skeleton_lod_get_energies(lod, clip, energies, n), MLOD_OK);
        for (j = 0; j < n; ++j) energies_ok &= energies[j] >= 0.0f && energies[j] - energies[j] == 0.0f;
        CHECK(t, energies_ok);
        CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(lod, clip, &levels), MLOD_OK);
        CHECK(t, levels >= 2);
        for (step = 0; step <= 40; ++step) {
            const float threshold = (float)step / 40.0f;
            int nested = 1;
            CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, clip, threshold), MLOD_OK);
            check_reduced(t, reduced, parents, labels, n, threshold, current);
            if (step > 0)
                for (j = 0; j < n; ++j) nested &= !current[j] || previous[j];
            CHECK(t, nested);
            memcpy(previous, current, n);
        }
    }
done:
    CHECK_RESULT(t, mlod_reduced_skeleton_destroy(reduced), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(parents);
    free(labels);
    free(energies);
    free(previous);
    free(current);
}

void test_skeleton_sweep(test_state* t) {
    for (paper_mode = 0; paper_mode <= 1; ++paper_mode) {
        sweep_asset(t, CESIUM_MAN);
        sweep_asset(t, CMU_BVH);
    }
    paper_mode = 0;
}

/* Level info: kept counts fall, measured errors rise with the level, 0 at level 0; the held
 * pose beats the paper's bind freeze at the coarsest common joint count; bad arguments. */
void test_skeleton_level_info(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    mlod_skeleton_lod* lods[2];
    mlod_skeleton_level_info info, previous;
    mlod_skeleton_lod_desc desc;
    mlod_skeleton_lod* none = NULL;
    captured_log log;
    float rms_at_half[2] = {0.0f, 0.0f};
    const uint32_t n = joint_count_of(asset);
    uint32_t levels, level;
    int mode;
    if (!asset) return;
    for (mode = 0; mode <= 1; ++mode) {
        int clip;
        paper_mode = mode;
        lods[mode] = make_lod(t, asset, NULL, NULL);
        if (!lods[mode]) return;
        for (clip = MLOD_ALL_CLIPS; clip <= 0; ++clip) {
            int rising = 1;
            CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(lods[mode], clip, &levels), MLOD_OK);
            CHECK(t, levels >= 2);
            for (level = 0; level < levels; ++level) {
                MLOD_INIT(&info);
                CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[mode], clip, level, &info), MLOD_OK);
                if (level == 0) {
                    CHECK(t, info.kept_count == n && info.max_error_m == 0.0f && info.rms_error_m == 0.0f);
                    CHECK(t, info.threshold == 0.0f);
                } else {
                    rising &= info.kept_count < previous.kept_count && info.threshold >= previous.threshold;
                    rising &= info.max_error_m >= previous.max_error_m && info.rms_error_m >= previous.rms_error_m;
                    rising &= info.rms_error_m <= info.max_error_m;
                }
                if (clip == 0 && 2 * info.kept_count <= n && rms_at_half[mode] == 0.0f) rms_at_half[mode] = info.rms_error_m;
                previous = info;
            }
            CHECK(t, rising);
            CHECK(t, previous.max_error_m > 0.0f); /* CesiumMan's walk moves what the coarsest level removes */
            MLOD_INIT(&info);
            CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[mode], clip, levels, &info), MLOD_ERROR_NOT_FOUND);
        }
    }
    paper_mode = 0;
    /* Both reach half the joints on CesiumMan; the held pose and measured order do far better. */
    CHECK(t, rms_at_half[0] > 0.0f && rms_at_half[1] > 0.0f);
    CHECK(t, rms_at_half[0] * 4.0f <= rms_at_half[1]);
    /* A prefix through kept_count only: the errors are not written. */
    memset(&info, 0xAB, sizeof info);
    info.struct_size = 8;
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[0], 0, 1, &info), MLOD_OK);
    CHECK(t, info.kept_count < n);
    {
        uint32_t untouched;
        memset(&untouched, 0xAB, sizeof untouched);
        CHECK(t, memcmp(&info.max_error_m, &untouched, sizeof untouched) == 0);
    }
    info.struct_size = 4;
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[0], 0, 1, &info), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[0], 0, 1, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[0], 7, 0, &info), MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(NULL, 0, 0, &info), MLOD_ERROR_INVALID_HANDLE);
    /* Unknown hold or order: refused, named in the message. */
    captured_log_init(&log);
    MLOD_INIT(&desc);
    desc.logger = capturing_logger(&log);
    desc.hold = 7;
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL && captured_log_contains(&log, "hold"));
    desc.hold = MLOD_SKELETON_HOLD_CURVE + 1;
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL);
    /* The fitted hold builds and reports its levels' errors. */
    desc.hold = MLOD_SKELETON_HOLD_FIT;
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_OK);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(none, 0, 1, &info), MLOD_OK);
    CHECK(t, info.kept_count > 0 && info.rms_error_m >= 0.0f && info.max_error_m >= info.rms_error_m);
    {
        /* The curve hold: its coarsest level measures no more than the fitted hold's with as many
           joints. */
        mlod_skeleton_lod* curve = NULL;
        mlod_skeleton_level_info fit_last, curve_last;
        uint32_t fit_levels = 0, curve_levels = 0;
        desc.hold = MLOD_SKELETON_HOLD_CURVE;
        CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &curve), MLOD_OK);
        CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(none, 0, &fit_levels), MLOD_OK);
        CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(curve, 0, &curve_levels), MLOD_OK);
        MLOD_INIT(&fit_last);
        MLOD_INIT(&curve_last);
        CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(none, 0, fit_levels - 1, &fit_last), MLOD_OK);
        CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(curve, 0, curve_levels - 1, &curve_last), MLOD_OK);
        if (curve_last.kept_count == fit_last.kept_count)
            CHECK(t, curve_last.rms_error_m <= fit_last.rms_error_m * 1.001f + 1e-6f);
        {
            /* Evaluating follows the hold window of the time: a reduced skeleton walked through every
               quarter gives, in each, the palette of one freshly extracted (window 0) and evaluated
               there, bit for bit, at the same level (a stale cached window would differ). */
            mlod_clip_info clip;
            mlod_reduced_skeleton *walk = NULL, *fresh = NULL;
            static float pw[16 * 64], pf[16 * 64];
            const uint32_t n = joint_count_of(asset);
            uint32_t q, level_walk = 0, level_fresh = 0;
            CHECK(t, n <= 64);
            MLOD_INIT(&clip);
            CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
            CHECK(t, clip.key_count >= 16); /* the curve applies (4 keys a window at least) */
            CHECK_RESULT(t, mlod_reduced_skeleton_create(curve, MLOD_HEADER_VERSION, &walk), MLOD_OK);
            CHECK_RESULT(t, mlod_reduced_skeleton_create(curve, MLOD_HEADER_VERSION, &fresh), MLOD_OK);
            CHECK_RESULT(t, mlod_reduced_skeleton_extract(walk, 0, 1.0f), MLOD_OK);
            for (q = 0; q < 4 && n <= 64; ++q) {
                const float time = clip.first_key_time + clip.duration * ((float)q + 0.5f) / 4.0f;
                CHECK_RESULT(t, mlod_reduced_skeleton_extract(fresh, 0, 1.0f), MLOD_OK);
                CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(walk, 0, time, MLOD_SAMPLE_CLAMP, pw, n), MLOD_OK);
                CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(fresh, 0, time, MLOD_SAMPLE_CLAMP, pf, n), MLOD_OK);
                CHECK(t, memcmp(pw, pf, sizeof(float) * 16 * n) == 0);
                CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(walk, 0, NULL, NULL, NULL, NULL, &level_walk), MLOD_OK);
                CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(fresh, 0, NULL, NULL, NULL, NULL, &level_fresh), MLOD_OK);
                CHECK(t, level_walk == level_fresh && level_walk == curve_levels - 1);
            }
            CHECK_RESULT(t, mlod_reduced_skeleton_destroy(walk), MLOD_OK);
            CHECK_RESULT(t, mlod_reduced_skeleton_destroy(fresh), MLOD_OK);
        }
        CHECK_RESULT(t, mlod_skeleton_lod_destroy(curve), MLOD_OK);
    }
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(none), MLOD_OK);
    none = NULL;
    desc.hold = 0;
    desc.order = 2;
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL);
    /* A desc without the appended fields (an older caller) gets the defaults. */
    MLOD_INIT(&desc);
    desc.struct_size = (uint32_t)offsetof(mlod_skeleton_lod_desc, hold);
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_OK);
    MLOD_INIT(&info);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(none, 0, 1, &info), MLOD_OK);
    MLOD_INIT(&previous);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_info(lods[0], 0, 1, &previous), MLOD_OK);
    CHECK(t, info.kept_count == previous.kept_count && info.rms_error_m == previous.rms_error_m);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(none), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lods[0]), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lods[1]), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}

/* Column-major 4x4 from 10-float TRS (scale, then rotate, then translate). */
static void trs_to_matrix(const float* trs, float* m) {
    const float x = trs[3], y = trs[4], z = trs[5], w = trs[6];
    const float sx = trs[7], sy = trs[8], sz = trs[9];
    m[0] = (1 - 2 * (y * y + z * z)) * sx;
    m[1] = (2 * (x * y + z * w)) * sx;
    m[2] = (2 * (x * z - y * w)) * sx;
    m[3] = 0;
    m[4] = (2 * (x * y - z * w)) * sy;
    m[5] = (1 - 2 * (x * x + z * z)) * sy;
    m[6] = (2 * (y * z + x * w)) * sy;
    m[7] = 0;
    m[8] = (2 * (x * z + y * w)) * sz;
    m[9] = (2 * (y * z - x * w)) * sz;
    m[10] = (1 - 2 * (x * x + y * y)) * sz;
    m[11] = 0;
    m[12] = trs[0];
    m[13] = trs[1];
    m[14] = trs[2];
    m[15] = 1;
}

static void multiply(const float* a, const float* b, float* out) {
    int r, c, k;
    for (c = 0; c < 4; ++c)
        for (r = 0; r < 4; ++r) {
            float s = 0;
            for (k = 0; k < 4; ++k) s += a[k * 4 + r] * b[c * 4 + k];
            out[c * 4 + r] = s;
        }
}

/* palette[j] = model[j] * inverse_bind[j] from one key of the clip, computed here. */
static void reference_palette(const float* key, const int32_t* parents, const float* inverse_bind, uint32_t n,
                              float* model, float* palette) {
    uint32_t j;
    float local[16];
    for (j = 0; j < n; ++j) {
        trs_to_matrix(key + j * 10, local);
        if (parents[j] < 0) memcpy(model + j * 16, local, sizeof(local));
        else multiply(model + parents[j] * 16, local, model + j * 16);
        multiply(model + j * 16, inverse_bind + j * 16, palette + j * 16);
    }
}

static void palette_asset(test_state* t, const char* path) {
    mlod_asset* asset = load_plain(t, path);
    mlod_skeleton_lod* lod = asset ? make_lod(t, asset, NULL, NULL) : NULL;
    mlod_reduced_skeleton* reduced = NULL;
    const uint32_t n = joint_count_of(asset);
    mlod_clip_info clip;
    int32_t* parents = (int32_t*)malloc(sizeof(int32_t) * n);
    float* inverse_bind = (float*)malloc(sizeof(float) * 16 * n);
    float* model = (float*)malloc(sizeof(float) * 16 * n);
    float* expected = (float*)malloc(sizeof(float) * 16 * n);
    float* palette = (float*)malloc(sizeof(float) * 16 * n);
    float* keys = NULL;
    uint16_t* remap = (uint16_t*)malloc(sizeof(uint16_t) * n);
    uint32_t probe[3], p, j;
    if (!lod) goto done;
    MLOD_INIT(&clip);
    CHECK_RESULT(t, mlod_asset_get_clip_info(asset, 0, &clip), MLOD_OK);
    keys = (float*)malloc(sizeof(float) * 10 * n * clip.key_count);
    CHECK_RESULT(t, mlod_asset_get_clip_keys(asset, 0, keys, clip.key_count), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_joint_parents(asset, parents, n), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_get_inverse_bind_matrices(asset, inverse_bind, n), MLOD_OK);
    CHECK_RESULT(t, mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced), MLOD_OK);
    probe[0] = 0;
    probe[1] = clip.key_count / 2;
    probe[2] = clip.key_count - 1;
    for (p = 0; p < 3; ++p) {
        const float time = clip.first_key_time + (float)probe[p] / clip.sample_rate;
        float worst = 0.0f, scale = 1e-6f;
        int removed_share = 1;
        /* Threshold 0: the full skeleton, so the palette is the reference one. */
        CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, 0, 0.0f), MLOD_OK);
        CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, time, MLOD_SAMPLE_CLAMP, palette, n), MLOD_OK);
        reference_palette(keys + (size_t)probe[p] * n * 10, parents, inverse_bind, n, model, expected);
        for (j = 0; j < 16 * n; ++j) {
            const float d = fabsf(palette[j] - expected[j]);
            if (d > worst) worst = d;
            if (fabsf(expected[j]) > scale) scale = fabsf(expected[j]);
        }
        CHECK(t, worst <= 1e-4f * scale);
        if (worst > 1e-4f * scale) fprintf(stderr, "%s key %u: palette differs by %g (scale %g)\n", path, probe[p], worst, scale);
        /* Threshold 1: a removed joint's matrix is its kept ancestor's, bit for bit. */
        CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, 0, 1.0f), MLOD_OK);
        CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, time, 0u, palette, n), MLOD_OK);
        CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(reduced, n, NULL, NULL, remap, NULL, NULL), MLOD_OK);
        for (j = 0; j < n; ++j)
            if (remap[j] != j) removed_share &= memcmp(palette + j * 16, palette + remap[j] * 16, 16 * sizeof(float)) == 0;
        CHECK(t, removed_share);
    }
done:
    CHECK_RESULT(t, mlod_reduced_skeleton_destroy(reduced), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lod), MLOD_OK);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(parents);
    free(inverse_bind);
    free(model);
    free(expected);
    free(palette);
    free(keys);
    free(remap);
}

void test_skeleton_palette(test_state* t) {
    paper_mode = 1; /* bit-for-bit shared matrices are the bind freeze's property */
    palette_asset(t, CESIUM_MAN);
    palette_asset(t, CMU_BVH);
    paper_mode = 0;
}

void test_skeleton_bad_arguments(test_state* t) {
    mlod_asset* asset = load_plain(t, CESIUM_MAN);
    captured_log log;
    counting_heap heap;
    mlod_skeleton_lod_desc desc;
    mlod_skeleton_lod* lod;
    mlod_skeleton_lod* none = NULL;
    mlod_reduced_skeleton* reduced = NULL;
    const uint32_t n = joint_count_of(asset);
    const float nan = (float)strtod("nan", NULL);
    float* palette = (float*)malloc(sizeof(float) * 16 * n);
    float* energies = (float*)malloc(sizeof(float) * n);
    mlod_joint_label* labels = (mlod_joint_label*)malloc(sizeof(mlod_joint_label) * n);
    uint32_t kept_before = 0, kept_after = 0, levels = 0;
    captured_log_init(&log);
    counting_heap_init(&heap);
    lod = make_lod(t, asset, &heap, &log);
    CHECK_RESULT(t, mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced), MLOD_OK);

    /* Thresholds outside [0, 1] or NaN: logged, and the reduced skeleton keeps its content. */
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, MLOD_ALL_CLIPS, 0.5f), MLOD_OK);
    CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(reduced, 0, NULL, NULL, NULL, &kept_before, NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, MLOD_ALL_CLIPS, -0.01f), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, MLOD_ALL_CLIPS, 1.01f), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, MLOD_ALL_CLIPS, nan), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, log.errors >= 3);
    CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(reduced, 0, NULL, NULL, NULL, &kept_after, NULL), MLOD_OK);
    CHECK(t, kept_after == kept_before && kept_after < n);

    /* Unknown clips. */
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, 99, 0.5f), MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(reduced, -2, 0.5f), MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_skeleton_lod_get_energies(lod, 99, energies, n), MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(lod, 99, &levels), MLOD_ERROR_NOT_FOUND);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 99, 0.0f, 0u, palette, n), MLOD_ERROR_NOT_FOUND);
    CHECK(t, captured_log_contains(&log, "clip 99"));

    /* Too-small or NULL buffers, bad times and flags. */
    CHECK_RESULT(t, mlod_skeleton_lod_get_labels(lod, labels, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_get_labels(lod, NULL, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_get_energies(lod, 0, energies, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_get_level_count(lod, 0, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_get_joints(reduced, n - 1, NULL, NULL, (uint16_t*)labels, NULL, NULL),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, 0.0f, 0u, palette, n - 1), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, 0.0f, 0u, NULL, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, nan, 0u, palette, n), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, (float)HUGE_VAL, 0u, palette, n),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, 0.0f, MLOD_SAMPLE_LOOP | MLOD_SAMPLE_CLAMP, palette, n),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, 0.0f, MLOD_SAMPLE_NLERP, palette, n),
                 MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_reduced_skeleton_evaluate_palette(reduced, 0, 0.0f, 0x80u, palette, n), MLOD_ERROR_INVALID_ARGUMENT);

    /* Handles and descs. */
    CHECK_RESULT(t, mlod_skeleton_lod_get_labels(NULL, labels, n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_skeleton_lod_get_labels((const mlod_skeleton_lod*)asset, labels, n), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract(NULL, 0, 0.0f), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_reduced_skeleton_extract((mlod_reduced_skeleton*)lod, 0, 0.0f), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_reduced_skeleton_create(NULL, MLOD_HEADER_VERSION, &reduced), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_reduced_skeleton_destroy(NULL), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy((mlod_skeleton_lod*)asset), MLOD_ERROR_INVALID_HANDLE);
    MLOD_INIT(&desc);
    CHECK_RESULT(t, mlod_skeleton_lod_create(NULL, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_HANDLE);
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, NULL, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, NULL), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR + 1, 0, 0), &none),
                 MLOD_ERROR_VERSION_MISMATCH);
    desc.struct_size = 0;
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    MLOD_INIT(&desc);
    desc.allocator.alloc = counting_allocator(&heap).alloc; /* half an allocator */
    CHECK_RESULT(t, mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &none), MLOD_ERROR_INVALID_ARGUMENT);
    CHECK(t, none == NULL);

    CHECK_RESULT(t, mlod_reduced_skeleton_destroy(reduced), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lod), MLOD_OK);
    CHECK(t, heap.live_blocks == 0 && heap.size_mismatches == 0 && heap.misaligned == 0);
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
    free(palette);
    free(energies);
    free(labels);
}

/* Every allocation of create (lod, then a reduced skeleton) failing in turn: OUT_OF_MEMORY, nothing leaked. */
/* RiggedFigure: CesiumMan's 19-joint rig and every skeleton level kind, on a mesh small enough
 * that one build per allocation stays cheap (the sweep rebuilds the layer once per allocation). */
void test_skeleton_out_of_memory(test_state* t) {
    mlod_asset* asset = load_plain(t, RIGGED_FIGURE);
    counting_heap heap;
    long total, i;
    mlod_skeleton_lod* lod;
    mlod_reduced_skeleton* reduced = NULL;
    counting_heap_init(&heap);
    lod = make_lod(t, asset, &heap, NULL);
    CHECK_RESULT(t, mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced), MLOD_OK);
    total = heap.total_allocs;
    CHECK_RESULT(t, mlod_reduced_skeleton_destroy(reduced), MLOD_OK);
    CHECK_RESULT(t, mlod_skeleton_lod_destroy(lod), MLOD_OK);
    CHECK(t, total > 1 && heap.live_blocks == 0);
    for (i = 0; i < total; ++i) {
        mlod_skeleton_lod_desc desc;
        mlod_result r;
        lod = NULL;
        reduced = NULL;
        counting_heap_init(&heap);
        heap.fail_after = i;
        MLOD_INIT(&desc);
        desc.allocator = counting_allocator(&heap);
        r = mlod_skeleton_lod_create(asset, &desc, MLOD_HEADER_VERSION, &lod);
        if (r == MLOD_OK) r = mlod_reduced_skeleton_create(lod, MLOD_HEADER_VERSION, &reduced);
        CHECK(t, r == MLOD_ERROR_OUT_OF_MEMORY);
        CHECK(t, reduced == NULL);
        CHECK_RESULT(t, mlod_skeleton_lod_destroy(lod), MLOD_OK);
        CHECK(t, heap.live_blocks == 0);
    }
    CHECK_RESULT(t, mlod_asset_destroy(asset), MLOD_OK);
}
