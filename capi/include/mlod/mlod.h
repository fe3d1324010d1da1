/*
 * mlod.h: the C ABI of mlod, multi-layer run-time level of detail for crowds of
 * animated, skinned characters. C99; the only stable interface of the SDK.
 *
 * Conventions (docs/c_api.md has the long form):
 *  - Every call that can fail returns mlod_result (MLOD_OK or a negative error);
 *    outputs come last as out_* and are left untouched on failure.
 *  - Descs and output structs start with uint32_t struct_size: set it with MLOD_INIT.
 *    The library reads (and writes) only the prefix it knows; fields are only appended.
 *  - Zero means "default" in every desc field unless documented otherwise.
 *  - Detail about a failure goes to the desc's logger; there is no global state and
 *    no per-thread error string.
 *  - Arrays are copied into caller memory with an explicit capacity in elements
 *    (joints, vertices, indices, ...); a capacity below the count is
 *    MLOD_ERROR_INVALID_ARGUMENT.
 *  - The major version is the ABI (docs/abi_policy.md).
 */
#ifndef MLOD_H
#define MLOD_H

#include <stddef.h>
#include <stdint.h>
#include <string.h> /* memset, for MLOD_INIT */

/* ---- Export and calling convention ------------------------------------------------ */

#if defined(MLOD_STATIC)
#define MLOD_API
#elif defined(_WIN32)
#if defined(MLOD_BUILDING_LIBRARY)
#define MLOD_API __declspec(dllexport)
#else
#define MLOD_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define MLOD_API __attribute__((visibility("default")))
#else
#define MLOD_API
#endif

#if defined(_WIN32) && (defined(_M_IX86) || defined(__i386__))
#define MLOD_CALL __cdecl
#else
#define MLOD_CALL
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Versions ---------------------------------------------------------------------- */

#define MLOD_VERSION_MAJOR 0
#define MLOD_VERSION_MINOR 1
#define MLOD_VERSION_PATCH 0

/* 10 bits major, 10 bits minor, 12 bits patch. */
#define MLOD_MAKE_VERSION(major, minor, patch) \
    ((((uint32_t)(major)) << 22) | (((uint32_t)(minor)) << 12) | ((uint32_t)(patch)))
#define MLOD_VERSION_GET_MAJOR(version) (((uint32_t)(version)) >> 22)
#define MLOD_VERSION_GET_MINOR(version) ((((uint32_t)(version)) >> 12) & 0x3FFu)
#define MLOD_VERSION_GET_PATCH(version) (((uint32_t)(version)) & 0xFFFu)

/* The version of this header: pass it to every creation call. */
#define MLOD_HEADER_VERSION MLOD_MAKE_VERSION(MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR, MLOD_VERSION_PATCH)

/* Zero a desc or output struct and set its struct_size. */
#define MLOD_INIT(ptr)                                  \
    do {                                                \
        memset((ptr), 0, sizeof(*(ptr)));               \
        (ptr)->struct_size = (uint32_t)sizeof(*(ptr));  \
    } while (0)

/* ---- Results ----------------------------------------------------------------------- */

typedef int32_t mlod_result;

enum {
    MLOD_OK = 0,
    MLOD_ERROR_INVALID_ARGUMENT = -1, /* a value outside the documented domain, a too-small buffer */
    MLOD_ERROR_INVALID_HANDLE = -2,   /* NULL, destroyed or foreign handle */
    MLOD_ERROR_OUT_OF_MEMORY = -3,    /* the allocator returned NULL */
    MLOD_ERROR_VERSION_MISMATCH = -4, /* header and library disagree (major, or header newer) */
    MLOD_ERROR_FILE_NOT_FOUND = -5,   /* missing path, or a directory where a file was expected */
    MLOD_ERROR_IO = -6,               /* the file exists but could not be read */
    MLOD_ERROR_INVALID_FORMAT = -7,   /* not a well-formed file of its kind */
    MLOD_ERROR_INVALID_DATA = -8,     /* well-formed, but breaks an invariant (indices, NaN, weights) */
    MLOD_ERROR_UNSUPPORTED = -9,      /* valid, but uses a feature mlod does not handle */
    MLOD_ERROR_NOT_FOUND = -10,       /* a named item (clip, joint, attribute) does not exist */
    MLOD_ERROR_LIMIT_EXCEEDED = -11,  /* a pool is full, or an input passes a limit (mlod_limits) */
    MLOD_ERROR_CALL_ORDER = -12,      /* a call out of the frame's order (docs/crowd.md) */
    MLOD_ERROR_INTERNAL = -100        /* a bug in mlod: please report it */
};

/* ---- Hooks --------------------------------------------------------------------------- */

/*
 * Memory hooks. All zero -> malloc/free (aligned). Both functions set or neither.
 * alloc returns memory aligned to `alignment` (a power of two) or NULL; free is told
 * the size that was requested. Must be reentrant: calls may come from several
 * threads at once when several objects are created at once.
 */
typedef struct mlod_allocator {
    void*(MLOD_CALL* alloc)(size_t size, size_t alignment, void* user_data);
    void(MLOD_CALL* free)(void* ptr, size_t size, void* user_data);
    void* user_data;
} mlod_allocator;

typedef int32_t mlod_log_level;
enum { MLOD_LOG_ERROR = 0, MLOD_LOG_WARNING = 1, MLOD_LOG_INFO = 2 };

/*
 * Log hook. All zero -> silent. `message` is one line without a trailing newline,
 * valid only during the call. Must be reentrant.
 */
typedef struct mlod_logger {
    void(MLOD_CALL* log)(mlod_log_level level, const char* message, void* user_data);
    void* user_data;
} mlod_logger;

/* ---- Library ------------------------------------------------------------------------- */

/**
 * The version of the linked library (compare with MLOD_HEADER_VERSION).
 * Returns:       MLOD_MAKE_VERSION(major, minor, patch) of the library.
 * Thread safety: safe from any thread.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API uint32_t MLOD_CALL mlod_get_version(void);

/**
 * A short, static, English description of a result code.
 * Returns:       a string that lives forever ("unknown result code" for unknown values).
 * Thread safety: safe from any thread.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API const char* MLOD_CALL mlod_result_string(mlod_result result);

/* ---- Asset: creation ----------------------------------------------------------------- */

/*
 * An immutable character asset: skeleton, skinned mesh (optional), clips.
 * Shareable by any number of threads once created.
 */
typedef struct mlod_asset mlod_asset;

/*
 * Caps on what one file may hold, checked before the memory it implies is allocated;
 * past one the load fails with MLOD_ERROR_LIMIT_EXCEEDED, logged with the value, the limit
 * and the field. Every field 0 -> its default (docs/reliability.md has the defaults and
 * what each stage costs as a function of these sizes).
 */
typedef struct mlod_limits {
    uint32_t struct_size;     /* MLOD_INIT; minimal prefix: struct_size */
    uint32_t max_joints;      /* 0 -> 65535 */
    uint32_t max_chain_depth; /* joints on the longest root-to-leaf path; 0 -> 65535 */
    uint32_t max_vertices;    /* 0 -> 2^24 */
    uint32_t max_triangles;   /* 0 -> 2^24 */
    uint32_t max_clip_keys;   /* keys of one clip; 0 -> 2^20 */
    float max_clip_seconds;   /* one clip's duration; 0 -> 3600 */
    float max_sample_rate;    /* keys per second of one clip; 0 -> 10000 */
    uint64_t max_file_bytes;  /* 0 -> 2^31 */
} mlod_limits;

typedef struct mlod_asset_load_desc {
    uint32_t struct_size;     /* MLOD_INIT; minimal prefix: through `path` */
    const char* path;         /* glTF 2.0 (JSON or binary: .gltf, .glb, .vrm...) or BVH, told by content (UTF-8); required */
    float resample_rate;      /* keys/s for clips with non-uniform keys; 0 -> densest sampler (or 30) */
    mlod_allocator allocator; /* all zero -> malloc/free */
    mlod_logger logger;       /* all zero -> silent; also used by later calls on the asset */
    float bvh_unit_metres;    /* metres per BVH length unit (BVH states none); 0 -> 0.056444 (CMU mocap);
                                 0.01 for centimetres. glTF is in metres */
    const mlod_limits* limits; /* NULL -> the defaults */
} mlod_asset_load_desc;

/**
 * Load an asset from a glTF 2.0 (JSON or GLB) or BVH file and validate it. The kind is told
 * by the content (GLB magic, a JSON object, BVH's HIERARCHY), whatever the file's name.
 * Every byte the asset holds, including the handle, comes from desc->allocator.
 * Returns:       MLOD_OK; MLOD_ERROR_VERSION_MISMATCH when header_version's major differs
 *                from the library's or the header is newer; MLOD_ERROR_INVALID_ARGUMENT
 *                for a NULL desc/out_asset, a struct_size below the minimal prefix, or a
 *                half-set allocator; MLOD_ERROR_FILE_NOT_FOUND, _IO, _INVALID_FORMAT,
 *                _INVALID_DATA, _UNSUPPORTED for bad files (the logger names the file and
 *                the problem); MLOD_ERROR_LIMIT_EXCEEDED past one of desc->limits;
 *                MLOD_ERROR_OUT_OF_MEMORY. On failure nothing is left allocated.
 * Thread safety: safe from any thread; concurrent loads do not share state.
 * Allocation:    the asset, from desc->allocator (the importer's temporary parse buffers
 *                may come from the C++ heap).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_load(const mlod_asset_load_desc* desc, uint32_t header_version,
                                               mlod_asset** out_asset);

/* A contiguous run of triangles sharing one material. */
typedef struct mlod_material_range {
    uint32_t first_triangle;
    uint32_t triangle_count;
    int32_t material; /* the source's material index, -1 for none */
} mlod_material_range;

/* One clip of host keys: joint-local TRS at a uniform rate. */
typedef struct mlod_clip_data {
    const char* name;     /* NULL -> "" */
    uint32_t key_count;   /* >= 1 */
    float sample_rate;    /* keys per second, > 0 */
    float first_key_time; /* seconds, >= 0: key k is at first_key_time + k / sample_rate */
    float duration;       /* seconds; 0 -> the time of the last key */
    const float* keys;    /* key-major: key_count * joint_count * 10 floats (t xyz, r xyzw, s xyz) */
} mlod_clip_data;

/*
 * An asset from the host engine's own arrays (no file involved). Arrays are read during
 * mlod_asset_create only. Transforms are 10 floats: translation xyz, rotation quaternion
 * xyzw (normalized on input; zero length is invalid), scale xyz; scale, then rotate, then
 * translate, local to the parent joint (roots: model space).
 */
typedef struct mlod_asset_create_desc {
    uint32_t struct_size;                 /* MLOD_INIT; minimal prefix: through `bind_pose` */
    uint32_t joint_count;                 /* 1..65535 */
    const char* const* joint_names;       /* joint_count names; NULL (or a NULL entry) -> "joint_<i>" */
    const int32_t* joint_parents;         /* required; -1 for a root, else a smaller index */
    const float* bind_pose;               /* required; joint_count * 10 floats */
    const float* inverse_bind_matrices;   /* joint_count * 16 floats, column-major; NULL -> from bind_pose */
    uint32_t vertex_count;                /* 0 -> no mesh */
    uint32_t influences_per_vertex;       /* 1..8 when vertex_count > 0 */
    const float* positions;               /* vertex_count * 3; required with a mesh */
    const float* normals;                 /* vertex_count * 3; optional */
    const float* uv0;                     /* vertex_count * 2; optional */
    const uint16_t* joints;               /* vertex_count * influences_per_vertex; required with a mesh */
    const float* weights;                 /* same layout; >= 0, renormalized to sum 1 */
    const uint32_t* indices;              /* index_count triangle-list indices */
    uint32_t index_count;                 /* a multiple of 3 */
    uint32_t material_range_count;        /* 0 -> no ranges */
    const mlod_material_range* material_ranges; /* must tile the triangle list in order */
    const mlod_clip_data* clips;          /* clip_count clips */
    uint32_t clip_count;
    mlod_allocator allocator;             /* all zero -> malloc/free */
    mlod_logger logger;                   /* all zero -> silent */
} mlod_asset_create_desc;

/**
 * Build an asset from host arrays; influences are sorted, merged and renormalized, then
 * the asset is validated exactly like a loaded file (messages say "host data").
 * Returns:       MLOD_OK; MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                desc/out_asset, a short struct_size, a missing required array or an
 *                influences_per_vertex outside 1..8; MLOD_ERROR_INVALID_DATA for data that
 *                breaks an invariant (parent after child, NaN, index or joint out of range,
 *                negative weight, ...); MLOD_ERROR_UNSUPPORTED for more than 65535 joints;
 *                MLOD_ERROR_OUT_OF_MEMORY. On failure nothing is left allocated.
 * Thread safety: safe from any thread.
 * Allocation:    the asset, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_create(const mlod_asset_create_desc* desc, uint32_t header_version,
                                                 mlod_asset** out_asset);

/**
 * Destroy an asset and give every byte back to its allocator. NULL does nothing.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a pointer that is not
 *                a live asset (best effort: a tag in the object is checked and cleared).
 * Thread safety: no other call may use the asset during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_destroy(mlod_asset* asset);

/* ---- Asset: queries ----------------------------------------------------------------------
 * Common to every query below:
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged through the asset's logger).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.
 */

#define MLOD_ASSET_HAS_MESH 0x1u
#define MLOD_ASSET_HAS_NORMALS 0x2u
#define MLOD_ASSET_HAS_UV0 0x4u

typedef struct mlod_asset_info {
    uint32_t struct_size;            /* MLOD_INIT; minimal prefix: through joint_count */
    uint32_t joint_count;
    uint32_t vertex_count;           /* vertices of the mesh mlod uses */
    uint32_t triangle_count;
    uint32_t clip_count;
    uint32_t max_influences;         /* largest number of non-zero weights on one vertex (0..8) */
    uint32_t material_range_count;
    uint32_t source_vertex_count;    /* as the file stored them */
    uint32_t source_triangle_count;
    uint32_t rigid_attachment_count; /* mesh nodes bound with weight 1 to one joint */
    uint32_t flags;                  /* MLOD_ASSET_HAS_* */
    float unit_metres;               /* one length unit in metres: 1 for glTF and host data, the
                                        load's bvh_unit_metres for BVH */
} mlod_asset_info;

/**
 * Counts and flags of the asset; writes the fields that fit in out_info->struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_info(const mlod_asset* asset, mlod_asset_info* out_info);

/**
 * The name of joint `joint_index`; the pointer stays valid until the asset is destroyed.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_joint_name(const mlod_asset* asset, uint32_t joint_index,
                                                         const char** out_name);

/**
 * The index of the first joint named `name` (exact, case-sensitive).
 * Returns:       as every query (MLOD_OK, _INVALID_HANDLE, _INVALID_ARGUMENT); MLOD_ERROR_NOT_FOUND when no joint has that name (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_find_joint(const mlod_asset* asset, const char* name,
                                                     uint32_t* out_joint_index);

/**
 * Parent of every joint (-1 for roots; parents always precede children).
 * out_parents holds joint_capacity entries; joint_count are written.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_joint_parents(const mlod_asset* asset, int32_t* out_parents,
                                                            uint32_t joint_capacity);

/**
 * Bind-pose local transforms, 10 floats per joint (t xyz, r xyzw, s xyz).
 * out_trs holds joint_capacity * 10 floats; joint_count * 10 are written.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_bind_pose(const mlod_asset* asset, float* out_trs,
                                                        uint32_t joint_capacity);

/**
 * Inverse bind matrices (model space -> joint space), 16 floats per joint, column-major.
 * out_matrices holds joint_capacity * 16 floats.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_inverse_bind_matrices(const mlod_asset* asset, float* out_matrices,
                                                                    uint32_t joint_capacity);

/**
 * Bind-shape positions in model space, 3 floats per vertex (out holds vertex_capacity * 3).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_positions(const mlod_asset* asset, float* out_positions,
                                                             uint32_t vertex_capacity);

/**
 * Normals, 3 floats per vertex (out holds vertex_capacity * 3).
 * Returns:       as every query (MLOD_OK, _INVALID_HANDLE, _INVALID_ARGUMENT); MLOD_ERROR_NOT_FOUND when the mesh has no normals.
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_normals(const mlod_asset* asset, float* out_normals,
                                                           uint32_t vertex_capacity);

/**
 * First texture coordinates, 2 floats per vertex (out holds vertex_capacity * 2).
 * Returns:       as every query (MLOD_OK, _INVALID_HANDLE, _INVALID_ARGUMENT); MLOD_ERROR_NOT_FOUND when the mesh has none.
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_uv0(const mlod_asset* asset, float* out_uv0,
                                                       uint32_t vertex_capacity);

/**
 * Skin joint indices, `influences` (4 or 8) per vertex, largest weight first; unused
 * slots are joint 0 with weight 0. out holds vertex_capacity * influences entries.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_joints(const mlod_asset* asset, uint32_t influences,
                                                          uint16_t* out_joints, uint32_t vertex_capacity);

/**
 * Skin weights, `influences` (4 or 8) per vertex, matching mlod_asset_get_mesh_joints.
 * With 4 and a vertex that has more (max_influences > 4), the four largest are kept and
 * renormalized, so every vertex's weights sum to 1.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_weights(const mlod_asset* asset, uint32_t influences,
                                                           float* out_weights, uint32_t vertex_capacity);

/**
 * Triangle-list indices (out holds index_capacity entries; triangle_count * 3 are written).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_indices(const mlod_asset* asset, uint32_t* out_indices,
                                                           uint32_t index_capacity);

/**
 * Material ranges, in triangle order (out holds range_capacity entries).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_mesh_material_ranges(const mlod_asset* asset,
                                                                   mlod_material_range* out_ranges,
                                                                   uint32_t range_capacity);

typedef struct mlod_clip_info {
    uint32_t struct_size;  /* MLOD_INIT; minimal prefix: through key_count */
    uint32_t key_count;
    const char* name;      /* "" when unnamed; valid until the asset is destroyed */
    float duration;        /* seconds: the clip plays over [0, duration] */
    float sample_rate;     /* keys per second */
    float first_key_time;  /* seconds; sampling before it holds the first key */
} mlod_clip_info;

/**
 * Description of clip `clip_index`; writes the fields that fit in out_info->struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_clip_info(const mlod_asset* asset, uint32_t clip_index,
                                                        mlod_clip_info* out_info);

/**
 * The index of the first clip named `name` (exact, case-sensitive).
 * Returns:       as every query (MLOD_OK, _INVALID_HANDLE, _INVALID_ARGUMENT); MLOD_ERROR_NOT_FOUND when no clip has that name (logged,
 *                naming the clip).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_find_clip(const mlod_asset* asset, const char* name,
                                                    uint32_t* out_clip_index);

/**
 * The keys of clip `clip_index`, key-major, 10 floats per joint per key (the layout of
 * mlod_clip_data.keys). out holds key_capacity * joint_count * 10 floats.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output, an index out of range or a
 *                capacity below the count (logged).
 * Thread safety: safe from any thread, concurrently (the asset is immutable).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_asset_get_clip_keys(const mlod_asset* asset, uint32_t clip_index,
                                                        float* out_keys, uint32_t key_capacity);

/* ==== Skeleton LoD layer (docs/skeleton_lod.md) ========================================
 * Per asset, once: mlod_skeleton_lod (joint labels, energies, skeletal graph, one drop
 * order per clip plus one for the max over all clips). Per character: an
 * mlod_reduced_skeleton (sized once), refilled by mlod_reduced_skeleton_extract for a
 * (clip, threshold) without allocating, read back with mlod_reduced_skeleton_get_joints
 * and turned into a full-size skinning palette by mlod_reduced_skeleton_evaluate_palette.
 * A threshold t in [0, 1] removes the joints whose normalized cost is <= t (t = 0 keeps
 * every joint, t = 1 keeps exactly the ones that always stay; kept sets are nested in t).
 * By default a removed joint holds the clip's mean local and joints drop by measured cost;
 * the paper's bind freeze and energy order are desc options. Every level has a measured
 * error (mlod_skeleton_lod_get_level_info).
 */

typedef struct mlod_skeleton_lod mlod_skeleton_lod;
typedef struct mlod_reduced_skeleton mlod_reduced_skeleton;

/* Clip index meaning "the max energy over every clip" (extraction and energies). */
#define MLOD_ALL_CLIPS (-1)

/* Joint labels (ALGORITHMS.md 1.1). Only MINOR joints are ever removed. */
typedef uint32_t mlod_joint_label;
#define MLOD_LABEL_ROOT 0u
#define MLOD_LABEL_END_EFFECTOR 1u
#define MLOD_LABEL_MAJOR 2u
#define MLOD_LABEL_EXTREME 3u
#define MLOD_LABEL_MINOR 4u

/* Sampling flags (palette evaluation and motion sampling). 0 -> MLOD_SAMPLE_LOOP, slerp. */
#define MLOD_SAMPLE_LOOP 0x1u  /* times outside [0, duration] wrap */
#define MLOD_SAMPLE_CLAMP 0x2u /* times outside [0, duration] clamp to the ends (not with LOOP) */
#define MLOD_SAMPLE_NLERP 0x4u /* motion sampling only: normalized lerp instead of slerp */

/* What a removed joint holds (mlod_skeleton_lod_desc.hold). */
#define MLOD_SKELETON_HOLD_CLIP_MEAN 0u /* the mean of its local over the clip's keys (default) */
#define MLOD_SKELETON_HOLD_BIND 1u      /* its bind pose (the paper's freeze) */
#define MLOD_SKELETON_HOLD_FIT 2u       /* from the clip mean, rotation and translation fitted by weighted
                                           least squares to the skinned vertices it moves (character types' hold) */
#define MLOD_SKELETON_HOLD_CURVE 3u     /* the fitted hold per quarter of the clip's keys (a step curve), per joint
                                           where it measures better; mlod_reduced_skeleton_evaluate_palette
                                           takes the quarter of its time */
/* The order joints drop in (mlod_skeleton_lod_desc.order). */
#define MLOD_SKELETON_ORDER_MEASURED 0u /* least skinned displacement first, greedy (default) */
#define MLOD_SKELETON_ORDER_ENERGY 1u   /* MINOR joints by normalized energy (the paper) */

typedef struct mlod_skeleton_lod_desc {
    uint32_t struct_size;     /* MLOD_INIT; minimal prefix: struct_size */
    mlod_allocator allocator; /* all zero -> malloc/free; also serves the reduced skeletons */
    mlod_logger logger;       /* all zero -> the asset's logger */
    /* Appended (0 = the default): */
    uint32_t hold;            /* MLOD_SKELETON_HOLD_* */
    uint32_t order;           /* MLOD_SKELETON_ORDER_* */
} mlod_skeleton_lod_desc;

/* One level of a clip's drop order (mlod_skeleton_lod_get_level_info). */
typedef struct mlod_skeleton_level_info {
    uint32_t struct_size;  /* MLOD_INIT; minimal prefix: through kept_count */
    uint32_t kept_count;   /* joints the level keeps */
    float threshold;       /* the smallest threshold that reaches it (0 at level 0) */
    /* Measured against full detail at build over the clip's sampled keys (every clip's for
     * MLOD_ALL_CLIPS): the skinned displacement of the mesh vertices (the joints without a
     * mesh), model-space units (metres for glTF). Non-decreasing with the level, 0 at level 0. */
    float max_error_m;     /* largest displacement of any vertex at any sampled key */
    float rms_error_m;     /* root mean square over vertices and sampled keys */
} mlod_skeleton_level_info;

/**
 * Build the skeleton layer of an asset: labels, energies of every clip, the skeletal
 * graph and the drop orders. The asset must outlive the result (it is read, not copied).
 * An asset without clips gets zero energies (warning logged) and still reduces.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                desc/out_lod, a zero struct_size, a half-set allocator or an unknown
 *                hold or order (logged);
 *                MLOD_ERROR_OUT_OF_MEMORY. On failure nothing is left allocated.
 * Thread safety: safe from any thread; the result is immutable and shareable.
 * Allocation:    the object, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_create(const mlod_asset* asset, const mlod_skeleton_lod_desc* desc,
                                                        uint32_t header_version, mlod_skeleton_lod** out_lod);

/**
 * Destroy a skeleton LoD. NULL does nothing. Its reduced skeletons must be destroyed first.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a pointer that is
 *                not a live skeleton LoD (best effort: a tag is checked and cleared).
 * Thread safety: no other call may use the object during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_destroy(mlod_skeleton_lod* lod);

/**
 * The label of every joint (MLOD_LABEL_*); out_labels holds joint_capacity entries.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign lod;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL output or a capacity below the
 *                joint count (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_labels(const mlod_skeleton_lod* lod, mlod_joint_label* out_labels,
                                                            uint32_t joint_capacity);

/**
 * The energy of every joint for clip `clip` (MLOD_ALL_CLIPS: the max over every clip),
 * before normalization; out_energies holds joint_capacity entries.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for a clip index
 *                the asset does not have; MLOD_ERROR_INVALID_ARGUMENT for a NULL output or a
 *                capacity below the joint count (each logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_energies(const mlod_skeleton_lod* lod, int32_t clip,
                                                              float* out_energies, uint32_t joint_capacity);

/**
 * The number of distinct levels (kept sets) of clip `clip`'s drop order, level 0
 * keeping every joint.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for an unknown
 *                clip; MLOD_ERROR_INVALID_ARGUMENT for a NULL output (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_level_count(const mlod_skeleton_lod* lod, int32_t clip,
                                                                 uint32_t* out_level_count);

/**
 * Level `level` of clip `clip`'s drop order (MLOD_ALL_CLIPS: every clip together): its
 * kept joint count, threshold and measured error. Fields past out_info->struct_size are
 * not written.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for an unknown
 *                clip or a level >= the level count; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                out_info or a struct_size short of kept_count (each logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_level_info(const mlod_skeleton_lod* lod, int32_t clip,
                                                                uint32_t level, mlod_skeleton_level_info* out_info);

/**
 * Per-character storage for one reduced skeleton of `lod` (plus the scratch that palette
 * evaluation needs), sized once for the joint count. Starts as level 0 (every joint kept).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign lod;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                out_reduced; MLOD_ERROR_OUT_OF_MEMORY.
 * Thread safety: safe from any thread (the lod is only read).
 * Allocation:    from the lod's allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_create(const mlod_skeleton_lod* lod, uint32_t header_version,
                                                            mlod_reduced_skeleton** out_reduced);

/**
 * Destroy a reduced skeleton. NULL does nothing.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the object during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_destroy(mlod_reduced_skeleton* reduced);

/**
 * Extract the reduced skeleton of (clip, threshold) into `reduced`: clip is a clip index
 * or MLOD_ALL_CLIPS, threshold in [0, 1]. On failure `reduced` keeps its previous content.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for an unknown
 *                clip; MLOD_ERROR_INVALID_ARGUMENT for a threshold outside [0, 1] or NaN
 *                (each logged).
 * Thread safety: one thread at a time per reduced skeleton; the lod is only read.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_extract(mlod_reduced_skeleton* reduced, int32_t clip,
                                                             float threshold);

/**
 * Copy the current reduced skeleton into caller memory. Each array holds joint_capacity
 * entries (>= the asset's joint count) and may be NULL to skip it:
 *   out_kept_joints[k], k < kept_count: original index of kept joint k, ascending;
 *   out_kept_parents[k]: original index of its new parent (its nearest kept ancestor), -1 for roots;
 *   out_remap[j], every joint j: the original index of the kept joint that carries it (itself when kept).
 * out_kept_count and out_level (the drop-order level) may be NULL too.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a
 *                capacity below the joint count with a non-NULL array (logged).
 * Thread safety: one thread at a time per reduced skeleton.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_get_joints(const mlod_reduced_skeleton* reduced,
                                                                uint32_t joint_capacity, uint16_t* out_kept_joints,
                                                                int32_t* out_kept_parents, uint16_t* out_remap,
                                                                uint32_t* out_kept_count, uint32_t* out_level);

/**
 * The full-size skinning palette (joint_count column-major 4x4 matrices, model[j] *
 * inverse_bind[j]) of clip `clip_index` sampled at `time` seconds on the kept joints of
 * `reduced`; a removed joint gets its kept ancestor's matrix, so the original weights skin
 * unchanged. At level 0 it equals the full-skeleton palette. flags: 0, MLOD_SAMPLE_LOOP
 * or MLOD_SAMPLE_CLAMP. out_palette holds joint_capacity * 16 floats.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for an unknown
 *                clip; MLOD_ERROR_INVALID_ARGUMENT for a NaN or infinite time, unknown or
 *                conflicting flags, a NULL output or a capacity below the joint count (logged).
 * Thread safety: one thread at a time per reduced skeleton (it holds the scratch).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_evaluate_palette(mlod_reduced_skeleton* reduced,
                                                                      uint32_t clip_index, float time, uint32_t flags,
                                                                      float* out_palette, uint32_t joint_capacity);

/* ==== Motion LoD layer (docs/motion_lod.md) ============================================
 * Per clip, once: mlod_motion_lod (the multiresolution motion tree and a few levels
 * materialized as compact key arrays, finest first; level 0 is the full clip). Per
 * character per frame: pick a level with mlod_motion_lod_level_for_alpha and sample it
 * with mlod_motion_lod_sample, keeping one uint32_t cursor per character.
 */

typedef struct mlod_motion_lod mlod_motion_lod;

/* What orders the key removals (MergeCost). 0 is the default. */
typedef uint32_t mlod_motion_cost;
#define MLOD_MOTION_COST_MODEL_SPACE 0u /* virtual-vertex deviation in model space (default) */
#define MLOD_MOTION_COST_PAIR_ENERGY 1u /* the paper's greedy merge of the lowest-energy pair */
#define MLOD_MOTION_COST_DEVIATION 2u   /* deviation in joint-energy space */

typedef struct mlod_motion_lod_desc {
    uint32_t struct_size;          /* MLOD_INIT; minimal prefix: through clip_index */
    uint32_t clip_index;           /* the asset's clip */
    mlod_motion_cost cost;         /* MLOD_MOTION_COST_*; 0 -> model space */
    float point_distance;          /* model-space cost: virtual-vertex distance in the asset's units; 0 -> 1/50 of the joints' bind extent */
    uint32_t materialized_levels;  /* levels kept as key arrays; 0 -> 6 */
    mlod_allocator allocator;      /* all zero -> malloc/free */
    mlod_logger logger;            /* all zero -> the asset's logger */
} mlod_motion_lod_desc;

typedef struct mlod_motion_level_info {
    uint32_t struct_size; /* MLOD_INIT; minimal prefix: through key_count */
    uint32_t key_count;   /* keys of this level (level 0: the clip's) */
    uint32_t tree_level;  /* keys removed from the clip to get here */
    /* Measured against level 0 on the full skeleton at the clip's keys and midpoints: skinned
       vertex displacement (joint positions for an asset without a mesh), model-space units
       (metres for glTF), max and RMS. Level 0: 0. */
    float max_error_m;
    float rms_error_m;
} mlod_motion_level_info;

/**
 * Build the motion LoD of one clip of an asset. The asset must outlive the result.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_NOT_FOUND for a clip index the asset
 *                does not have; MLOD_ERROR_INVALID_ARGUMENT for a NULL desc/out_lod, a short
 *                struct_size, an unknown cost, a negative or non-finite point_distance or a
 *                half-set allocator; MLOD_ERROR_OUT_OF_MEMORY (each logged). On failure
 *                nothing is left allocated.
 * Thread safety: safe from any thread; the result is immutable and shareable.
 * Allocation:    the object, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_create(const mlod_asset* asset, const mlod_motion_lod_desc* desc,
                                                      uint32_t header_version, mlod_motion_lod** out_lod);

/**
 * Destroy a motion LoD. NULL does nothing.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the object during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_destroy(mlod_motion_lod* lod);

/**
 * The number of materialized levels (>= 1; level 0 is the full clip, later ones coarser).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL output.
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_get_level_count(const mlod_motion_lod* lod, uint32_t* out_level_count);

/**
 * Description of materialized level `level`; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, a short struct_size or a level out of range (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_get_level_info(const mlod_motion_lod* lod, uint32_t level,
                                                              mlod_motion_level_info* out_info);

/**
 * The materialized level for detail alpha (0: full detail, 1: coarsest; outside [0, 1]
 * clamps): the one with the fewest keys that still has at least keys(alpha) keys.
 * Monotone in alpha.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NaN
 *                alpha or a NULL output (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_level_for_alpha(const mlod_motion_lod* lod, float alpha,
                                                               uint32_t* out_level);

/**
 * Sample every joint of materialized level `level` at `time` seconds into out_trs
 * (joint_capacity * 10 floats, t xyz, r xyzw, s xyz; joint_count transforms written).
 * flags: 0 or MLOD_SAMPLE_LOOP (wrap), MLOD_SAMPLE_CLAMP, optionally | MLOD_SAMPLE_NLERP.
 * inout_cursor: one uint32_t per character (start at 0), or NULL for random access; any
 * value is safe and the result does not depend on it. At a source key time the result is
 * that key, bit for bit.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NaN or
 *                infinite time, a level out of range, unknown or conflicting flags, a NULL
 *                output or a capacity below the joint count (logged; outputs untouched).
 * Thread safety: safe from any thread, concurrently (each caller owns its cursor).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_motion_lod_sample(const mlod_motion_lod* lod, uint32_t level, float time,
                                                      uint32_t flags, uint32_t* inout_cursor, float* out_trs,
                                                      uint32_t joint_capacity);

/* ==== Mesh LoD layer (docs/mesh_lod.md) ==============================================
 * Per asset, once: mlod_mesh_lod (a sequence of triangle collapses with Power-Skinned new
 * vertices over ONE vertex buffer: the source vertices as stored, ids 0 ..
 * source_vertex_count - 1, then the vertices the collapses create). Upload that buffer
 * once (mlod_mesh_lod_get_positions, _normals, _uv0, _joints, _weights). Per character:
 * an mlod_mesh_state (sized once) moved to a triangle ratio or count by applying or
 * undoing only the collapses in between, without allocating; read its index buffer with
 * mlod_mesh_state_write_indices. Going back to ratio 1 restores the source indices exactly
 * (after selective calls, below, that undo out of order: the same triangles, maybe reordered).
 */

typedef struct mlod_mesh_lod mlod_mesh_lod;
typedef struct mlod_mesh_state mlod_mesh_state;

/* What orders the collapses. 0 is the default. */
typedef uint32_t mlod_mesh_cost;
#define MLOD_MESH_COST_POSE_QUADRIC 0u /* edge collapses by quadric error summed over poses sampled from the clips (default) */
#define MLOD_MESH_COST_COMPACTNESS 1u  /* the paper's triangle collapses by compactness in the bind pose */

/* Which vertices a collapse may merge (docs/mesh_lod.md, eligibility). 0 is the default. */
typedef uint32_t mlod_mesh_eligibility;
#define MLOD_MESH_ELIGIBILITY_BLEND_ZONE_LOCK 0u /* lock the blend zones around joints (default) */
#define MLOD_MESH_ELIGIBILITY_PAPER_LITERAL 1u   /* the paper's rule read literally */
#define MLOD_MESH_ELIGIBILITY_ALL 2u             /* every vertex (ignores the skeleton) */

/* mlod_mesh_lod_desc.flags */
#define MLOD_MESH_LOCK_SEAMS 0x1u /* never merge a UV/normal seam vertex */

typedef struct mlod_mesh_lod_desc {
    uint32_t struct_size;              /* MLOD_INIT; minimal prefix: struct_size */
    mlod_mesh_cost cost;               /* MLOD_MESH_COST_*; 0 -> pose quadric */
    mlod_mesh_eligibility eligibility; /* MLOD_MESH_ELIGIBILITY_*; 0 -> blend-zone lock */
    float tau;                         /* eligibility threshold factor, > 0; 0 -> 0.5 */
    uint32_t max_influences;           /* K, influences of a new vertex, 1..8; 0 -> 4 */
    float max_normal_change_degrees;   /* refuse collapses turning a normal more, (0, 180]; 0 -> 60 */
    uint32_t max_valence;              /* refuse collapses giving the new vertex more neighbours; 0 -> 12 */
    uint32_t flags;                    /* MLOD_MESH_LOCK_SEAMS; 0 -> none */
    uint32_t pose_samples;             /* pose quadric: poses sampled over all clips, 1..4096; 0 -> 8 */
    uint32_t max_records;              /* stop after this many collapses; 0 -> until none is possible */
    mlod_allocator allocator;          /* all zero -> malloc/free; also serves the mesh states */
    mlod_logger logger;                /* all zero -> the asset's logger */
    uint32_t shared_level_count;       /* shared levels (mlod_mesh_lod_get_shared_level), 0..256; 0 -> none */
} mlod_mesh_lod_desc;

typedef struct mlod_mesh_lod_info {
    uint32_t struct_size;           /* MLOD_INIT; minimal prefix: through vertex_count */
    uint32_t vertex_count;          /* the build's vertex buffer: source vertices, then new ones */
    uint32_t source_vertex_count;   /* the asset's vertices (ids 0 .. source_vertex_count - 1) */
    uint32_t source_triangle_count; /* triangles at ratio 1 */
    uint32_t record_count;          /* collapses */
    uint32_t min_triangle_count;    /* triangles with every collapse applied (the coarsest reachable) */
} mlod_mesh_lod_info;

/**
 * Build the mesh LoD of an asset's skinned mesh (allocates; seconds on large meshes).
 * The asset must outlive the result.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_NOT_FOUND when the asset has no
 *                mesh; MLOD_ERROR_INVALID_ARGUMENT for a NULL desc/out_lod, a zero
 *                struct_size, an unknown cost, eligibility or flag, a field outside its
 *                documented range or a half-set allocator; MLOD_ERROR_OUT_OF_MEMORY (each
 *                logged). On failure nothing is left allocated.
 * Thread safety: safe from any thread; the result is immutable and shareable.
 * Allocation:    the object, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_create(const mlod_asset* asset, const mlod_mesh_lod_desc* desc,
                                                    uint32_t header_version, mlod_mesh_lod** out_lod);

/**
 * Destroy a mesh LoD. NULL does nothing. Its mesh states must be destroyed first.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the object during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_destroy(mlod_mesh_lod* lod);

/**
 * Counts of the build; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output or a short struct_size (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_info(const mlod_mesh_lod* lod, mlod_mesh_lod_info* out_info);

/**
 * The build's vertex buffer (info.vertex_count vertices; the first source_vertex_count are
 * the asset's, bit for bit), into caller memory of vertex_capacity vertices:
 * positions and normals 3 floats per vertex, uv0 2, joints and weights `influences` (4 or
 * 8) per vertex, largest weight first, unused slots joint 0 weight 0; with 4 and a vertex
 * that has more, the four largest are kept and renormalized (weights sum to 1).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_NOT_FOUND for normals / uv0
 *                the mesh does not have; MLOD_ERROR_INVALID_ARGUMENT for a NULL output, a
 *                capacity below the vertex count or influences other than 4 or 8 (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_positions(const mlod_mesh_lod* lod, float* out_positions,
                                                           uint32_t vertex_capacity);
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_normals(const mlod_mesh_lod* lod, float* out_normals,
                                                         uint32_t vertex_capacity);
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_uv0(const mlod_mesh_lod* lod, float* out_uv0,
                                                     uint32_t vertex_capacity);
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_joints(const mlod_mesh_lod* lod, uint32_t influences,
                                                        uint16_t* out_joints, uint32_t vertex_capacity);
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_weights(const mlod_mesh_lod* lod, uint32_t influences,
                                                         float* out_weights, uint32_t vertex_capacity);

/**
 * Per-character mesh state of `lod`, sized once; starts at ratio 1 (the source mesh).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign lod;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                out_state; MLOD_ERROR_OUT_OF_MEMORY.
 * Thread safety: safe from any thread (the lod is only read).
 * Allocation:    from the lod's allocator (O(triangles + vertices)).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_create(const mlod_mesh_lod* lod, uint32_t header_version,
                                                      mlod_mesh_state** out_state);

/**
 * Destroy a mesh state. NULL does nothing.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the object during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_destroy(mlod_mesh_state* state);

/**
 * Move to the finest level with at most round(ratio * source triangles) triangles
 * (the coarsest reachable when none is that small), 0 < ratio <= 1, by applying or
 * undoing only the collapses in between. On failure the state is unchanged.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a
 *                ratio <= 0, > 1 or NaN (logged).
 * Thread safety: one thread at a time per state; the lod is only read.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_triangle_ratio(mlod_mesh_state* state, float ratio);

/**
 * Same with a triangle count: the finest level with at most `triangle_count` triangles
 * (the coarsest reachable when none is that small; any count is valid).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE.
 * Thread safety: one thread at a time per state.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_triangle_count(mlod_mesh_state* state, uint32_t triangle_count);

/**
 * Triangles of the current level.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL output.
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_triangle_count(const mlod_mesh_state* state,
                                                                  uint32_t* out_triangle_count);

/**
 * The current index buffer over the build's vertex buffer (triangle list, 3 * triangle
 * count entries) into `out_indices` of index_capacity entries of index_size bytes:
 * 4 (uint32_t) or 2 (uint16_t, only when the build's vertex count is at most 65536).
 * At ratio 1 it is the asset's index buffer exactly (the same triangles, maybe reordered,
 * once selective calls undid records out of order). out_index_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, a capacity below the count, an index_size other than 2 or 4, or 2
 *                when the vertex buffer does not fit 16 bits (logged; outputs untouched).
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_write_indices(const mlod_mesh_state* state, void* out_indices,
                                                             uint32_t index_size, uint32_t index_capacity,
                                                             uint32_t* out_index_count);

/**
 * The same index buffer grouped by material range, for a multi-material host drawing one
 * character's own cut: the current triangles of the asset's first material range first
 * (in the state's order), then the second, ...; out_ranges gets one mlod_material_range per
 * material range of the asset's mesh (mlod_asset_get_info().material_range_count entries,
 * in the asset's order) naming its run in this buffer (first_triangle, triangle_count; the
 * runs follow each other and cover it; material as the asset's). A mesh without material
 * ranges gets exactly mlod_mesh_state_write_indices' buffer and no range (out_ranges may
 * then be NULL). out_index_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT as
 *                mlod_mesh_state_write_indices, or for a NULL out_ranges / range_capacity
 *                below the range count (logged; outputs untouched).
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none (O(triangle count)).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_write_indices_by_material(const mlod_mesh_state* state,
                                                                         void* out_indices, uint32_t index_size,
                                                                         uint32_t index_capacity,
                                                                         mlod_material_range* out_ranges,
                                                                         uint32_t range_capacity,
                                                                         uint32_t* out_index_count);

/**
 * The vertices the current level uses (ids into the build's vertex buffer, each once, in
 * no particular but deterministic order) into out_vertices of vertex_capacity entries.
 * out_vertices may be NULL to read only the count; out_vertex_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a
 *                capacity below the count with a non-NULL output (logged).
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_active_vertices(const mlod_mesh_state* state,
                                                                   uint32_t* out_vertices, uint32_t vertex_capacity,
                                                                   uint32_t* out_vertex_count);

/* ---- Mesh LoD: selective and view-dependent LoD ------------------------------------
 * Records (collapses) are numbered 0 .. record_count - 1 in build order. Besides the
 * progressive levels (the first L records applied), any set of applied records closed
 * under the dependencies (a record's parents applied before it, its children undone
 * before it) is a crack-free mesh: apply and undo single records, or let
 * mlod_mesh_state_set_view_dependent pick them for an eye. Records depend only on
 * smaller ids (parents < record < children).
 */

typedef struct mlod_mesh_record_info {
    uint32_t struct_size;            /* MLOD_INIT; minimal prefix: through added_triangle_count */
    uint32_t removed_triangle_count; /* triangles the collapse removes */
    uint32_t added_triangle_count;   /* triangles it adds (removed - 4 for an interior collapse) */
    uint32_t vertex_first;           /* its new vertex's wedges: ids [vertex_first, vertex_first + vertex_count) */
    uint32_t vertex_count;
    uint32_t parent_count;           /* records that must be applied before this one */
    uint32_t child_count;            /* records that must be undone before this one */
} mlod_mesh_record_info;

/**
 * Description of record `record`; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, a short struct_size or a record out of range (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_record(const mlod_mesh_lod* lod, uint32_t record,
                                                        mlod_mesh_record_info* out_info);

/**
 * The parents and children of record `record` (record ids, each once, parents smaller and
 * children larger than `record`) into caller arrays of parent_capacity / child_capacity
 * entries (the counts are in mlod_mesh_record_info). Either array may be NULL to skip it.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a record
 *                out of range or a capacity below the count with a non-NULL array (logged;
 *                outputs untouched).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_record_dependencies(const mlod_mesh_lod* lod, uint32_t record,
                                                                     uint32_t* out_parents, uint32_t parent_capacity,
                                                                     uint32_t* out_children, uint32_t child_capacity);

/* mlod_mesh_state_get_record_status bits */
#define MLOD_MESH_RECORD_APPLIED 0x1u   /* the record is applied */
#define MLOD_MESH_RECORD_CAN_APPLY 0x2u /* not applied and every parent applied */
#define MLOD_MESH_RECORD_CAN_UNDO 0x4u  /* applied and no child applied */

/**
 * Apply one record (collapse its patch). On failure the state is unchanged.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a record
 *                out of range, already applied, or with a parent not applied (logged,
 *                naming the record and the parent).
 * Thread safety: one thread at a time per state; the lod is only read.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_apply_record(mlod_mesh_state* state, uint32_t record);

/**
 * Undo one record (refine its patch). Undoing records in the reverse order of applying them
 * restores the index buffer exactly. On failure the state is unchanged.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a record
 *                out of range, not applied, or with a child still applied (logged).
 * Thread safety: one thread at a time per state; the lod is only read.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_undo_record(mlod_mesh_state* state, uint32_t record);

/**
 * MLOD_MESH_RECORD_* bits of record `record` in this state.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output or a record out of range (logged).
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_record_status(const mlod_mesh_state* state, uint32_t record,
                                                                 uint32_t* out_status);

/**
 * Move to progressive level `level` (the first `level` records applied), 0..record_count,
 * from any state (a selective one included), applying or undoing only what differs.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a level
 *                above record_count (logged; state unchanged).
 * Thread safety: one thread at a time per state.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_level(mlod_mesh_state* state, uint32_t level);

typedef struct mlod_mesh_state_level {
    uint32_t struct_size;    /* MLOD_INIT; minimal prefix: through level */
    uint32_t level;          /* progressive level: the length of the applied prefix of the build order */
    uint32_t applied_count;  /* records applied (== level when progressive) */
    uint32_t progressive;    /* 1 when the applied records are exactly the first `level`, else 0 */
    uint32_t triangle_count; /* active triangles */
    uint32_t vertex_count;   /* active vertices */
} mlod_mesh_state_level;

/**
 * Where the state is; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output or a short struct_size (logged).
 * Thread safety: one thread at a time per state (reads may share it).
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_get_level(const mlod_mesh_state* state,
                                                         mlod_mesh_state_level* out_level);

/* mlod_mesh_view.flags */
#define MLOD_MESH_VIEW_FRUSTUM 0x1u /* cull by the six planes too */

/*
 * A view in the mesh's bind (model) space: transform the camera by the inverse of the
 * character's model matrix first.
 */
typedef struct mlod_mesh_view {
    uint32_t struct_size; /* MLOD_INIT; minimal prefix: through eye (through planes with the frustum flag) */
    uint32_t flags;       /* MLOD_MESH_VIEW_FRUSTUM; 0 -> eye only */
    float eye[3];         /* camera position */
    float planes[24];     /* with MLOD_MESH_VIEW_FRUSTUM: 6 planes (a, b, c, d), inside: a*x + b*y + c*z + d >= 0 */
} mlod_mesh_view;

/**
 * View-dependent selection: reach at most `triangle_count` triangles (as close as the
 * records allow; the coarsest reachable when it is below that), collapsing first the
 * patches outside the frustum or back-facing, then those turned away from the eye, then
 * the rest; patches facing the eye are refined first. Starts from the current state (no
 * need to reset between frames). On failure the state is unchanged.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                view, a short struct_size, unknown flag bits, a NaN or infinite eye or
 *                plane (logged).
 * Thread safety: one thread at a time per state; the lod is only read.
 * Allocation:    none (O(record_count) per call).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_state_set_view_dependent(mlod_mesh_state* state, uint32_t triangle_count,
                                                                  const mlod_mesh_view* view);

/* ---- Mesh LoD: shared levels for crowds ------------------------------------------------
 * With desc.shared_level_count = N > 0 the build also precomputes N progressive levels,
 * triangle ratios spaced evenly from 1 (level 0, the source mesh) down to the coarsest
 * reachable (level N - 1). Each is an index buffer over the build's vertex buffer, grouped
 * by material range; every character of the asset draws them, so a character's mesh
 * state is one level number and needs no mlod_mesh_state.
 */

typedef struct mlod_mesh_shared_level {
    uint32_t struct_size;    /* MLOD_INIT; minimal prefix: through triangle_count */
    uint32_t triangle_count; /* triangles of this level */
    uint32_t record_level;   /* the progressive level it equals (mlod_mesh_state_set_level) */
    /* Appended: measured against full detail over the poses the build sampled (the
     * bind pose and desc pose samples over every clip): the skinned displacement of each
     * source vertex to the vertex standing for it at this level, in model-space units
     * (metres for glTF). 0 at level 0. */
    float max_error_m;       /* largest displacement of any vertex in any sampled pose */
    float rms_error_m;       /* root mean square over vertices and sampled poses */
} mlod_mesh_shared_level;

/**
 * The number of shared levels (desc.shared_level_count; 0 when none were built).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL output.
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level_count(const mlod_mesh_lod* lod,
                                                                    uint32_t* out_level_count);

/**
 * Description of shared level `level`; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, a short struct_size or a level out of range (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level(const mlod_mesh_lod* lod, uint32_t level,
                                                              mlod_mesh_shared_level* out_level);

/**
 * The material ranges of shared level `level`: one per material range of the asset's mesh
 * (mlod_asset_get_info().material_range_count entries, in the asset's order), each naming
 * the level's triangles of that material within its index buffer (first_triangle,
 * triangle_count; ranges follow each other and cover the level). Nothing is written for a
 * mesh without material ranges; out_range_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a level out
 *                of range, or a NULL output / capacity below the count when there are ranges.
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_get_shared_level_ranges(const mlod_mesh_lod* lod, uint32_t level,
                                                                     mlod_material_range* out_ranges,
                                                                     uint32_t range_capacity,
                                                                     uint32_t* out_range_count);

/**
 * The index buffer of shared level `level` (3 * triangle_count entries, triangles grouped
 * by material range; level 0 is the asset's index buffer exactly), with the rules of
 * mlod_mesh_state_write_indices: index_size 4, or 2 when the build's vertex count is at
 * most 65536; out_index_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a level
 *                out of range, a NULL output, a capacity below the count or a bad index_size
 *                (logged; outputs untouched).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_write_shared_level_indices(const mlod_mesh_lod* lod, uint32_t level,
                                                                        void* out_indices, uint32_t index_size,
                                                                        uint32_t index_capacity,
                                                                        uint32_t* out_index_count);

/**
 * The finest shared level with at most round(ratio * source triangles) triangles (the
 * coarsest when none is that small), 0 < ratio <= 1. O(shared levels).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a ratio
 *                <= 0, > 1 or NaN, a NULL output, or a lod built without shared levels (logged).
 * Thread safety: safe from any thread, concurrently.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_mesh_lod_shared_level_for_ratio(const mlod_mesh_lod* lod, float ratio,
                                                                    uint32_t* out_level);

/* ===== Character type (mlod_character_type): every layer of an asset, built once ===== */

/*
 * A character type is everything the crowd run-time reads about one asset, built once:
 * skeleton levels per clip, motion trees and their materialized levels, the mesh LoD with
 * shared level index buffers and CPU skinning streams. It is immutable: any number of
 * contexts, on any threads, share it (mlod_context_create_for_types). Build it at load time
 * (a fraction of a second for a game character); contexts over it are then cheap.
 */

typedef struct mlod_character_type mlod_character_type;

/* LoD layers, as indices into the per-layer arrays below. */
#define MLOD_LAYER_SKELETON 0u
#define MLOD_LAYER_MESH 1u
#define MLOD_LAYER_MOTION 2u
#define MLOD_LAYER_COUNT 3u

/* mlod_character_type_desc.flags */
#define MLOD_TYPE_COMPACT_SKINNING 0x1u /* the type's CPU skinning streams in the compact form: 10 + 3C
                                           bytes a vertex for C influences instead of 24 + 6C (16-bit
                                           positions in the bind box, octahedral normals, 8-bit weights;
                                           error and speed in docs/skinning.md "Compact stream"); it is
                                           kept in the type's cache file. CPU skinning calls take up to
                                           11 KB of stack (kernel frame measured 7.9 KB at 4 influences,
                                           11.1 KB at 8; float streams too: docs/skinning.md "Stack") */
#define MLOD_TYPE_NO_BAKED_PALETTES 0x2u /* bake no palettes (docs/lod_control.md "Baked palettes"); default:
                                            each clip's full-detail palette at its key rate (at most 60 Hz),
                                            up to 16 MiB a type, clips in order (one past it is not baked),
                                            used by screen-error contexts where its error fits */

typedef struct mlod_character_type_desc {
    uint32_t struct_size;                   /* MLOD_INIT; minimal prefix: struct_size */
    uint32_t level_count[MLOD_LAYER_COUNT]; /* discrete levels per layer, 1..255; 0 -> the defaults (every
                                               skeleton error step, geometric mesh and motion levels, at most
                                               24: docs/lod_control.md) */
    const mlod_mesh_lod_desc* mesh;         /* mesh build options; NULL -> defaults. Its allocator, logger and
                                               shared_level_count are unused (level_count[MLOD_LAYER_MESH]) */
    mlod_allocator allocator;               /* all zero -> malloc/free */
    mlod_logger logger;                     /* all zero -> the asset's logger */
    uint32_t flags;                         /* appended: MLOD_TYPE_COMPACT_SKINNING, MLOD_TYPE_NO_BAKED_PALETTES;
                                               0 -> float streams, baked palettes */
} mlod_character_type_desc;

typedef struct mlod_character_type_info {
    uint32_t struct_size;                   /* MLOD_INIT; minimal prefix: through level_count */
    uint32_t joint_count;                   /* palette matrices per character of this type */
    uint32_t clip_count;                    /* clips a character of this type may play */
    uint32_t vertex_buffer_size;            /* the type's vertex buffer (source vertices, then new ones) */
    uint32_t max_index_count;               /* an index buffer of any level fits this many indices */
    uint32_t level_count[MLOD_LAYER_COUNT];
    uint32_t flags;                         /* MLOD_ASSET_HAS_* of the type's mesh (a loaded type has no asset to ask) */
    uint32_t baked_palette_bytes;           /* appended: bytes of the type's baked palettes over its clips
                                               (saturates at 2^32 - 1) */
} mlod_character_type_info;

/**
 * Build a character type from `asset` (allocates; the expensive step). The type copies what
 * it needs: the asset may be destroyed after this call. The type must outlive every context
 * made over it. A built type can be cooked to a cache file (mlod_character_type_save).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_NOT_FOUND when the asset has no mesh;
 *                MLOD_ERROR_INVALID_ARGUMENT for a NULL desc/out_type, a zero struct_size, a
 *                level count out of range or bad mesh options; MLOD_ERROR_OUT_OF_MEMORY (logged).
 * Thread safety: safe from any thread; the asset is only read.
 * Allocation:    the whole build, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_create(const mlod_asset* asset,
                                                          const mlod_character_type_desc* desc,
                                                          uint32_t header_version, mlod_character_type** out_type);

/**
 * Destroy a type. NULL does nothing. Every context made over it must be destroyed first.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the type during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_destroy(mlod_character_type* type);

/**
 * Counts of the type; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT (NULL, short struct_size).
 * Thread safety: safe from any thread, concurrently.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_get_info(const mlod_character_type* type,
                                                            mlod_character_type_info* out_info);

/**
 * The type's vertex buffer every index buffer of its characters refers to, for GPU skinning
 * (upload once per type): positions 3 floats, normals 3 (zero when the mesh has none), uv0 2
 * (zero when none), joints 4 uint16 and weights 4 floats per vertex (largest first,
 * renormalized). Any output may be NULL to skip it.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a
 *                vertex_capacity below info.vertex_buffer_size (logged).
 * Thread safety: safe from any thread, concurrently.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_get_vertex_buffer(const mlod_character_type* type,
                                                                     float* out_positions, float* out_normals,
                                                                     float* out_uv0, uint16_t* out_joints,
                                                                     float* out_weights, uint32_t vertex_capacity);

/* The measured error of one level (docs/lod_control.md): skinned vertex displacement against
   full detail over the clip, model-space units (metres for glTF). */
typedef struct mlod_level_error {
    uint32_t struct_size; /* MLOD_INIT; minimal prefix: through rms_error_m */
    float max_error_m;    /* what the screen-error controller projects (made non-decreasing with the level) */
    float rms_error_m;
    /* Appended, MLOD_LAYER_MOTION only (0 for the other layers, and when the clip is not baked):
       the clip's baked level (docs/lod_control.md "Baked palettes"), the same for every level:
       the lerp's skinned displacement against the exact pose at the midpoints between samples,
       max and RMS, model-space units, and the bytes its samples take (saturates at 2^32 - 1). */
    float baked_max_error_m;
    float baked_rms_error_m;
    uint32_t baked_bytes;
} mlod_level_error;

/**
 * The measured error of level `level` of `layer` (MLOD_LAYER_*) for clip `clip`, as a
 * screen-error controller reads it (max_error_m made non-decreasing with the level; the mesh
 * layer's is the same for every clip). Level 0 is 0.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for an
 *                unknown layer, a clip or level out of range, a NULL output or a short
 *                struct_size (logged).
 * Thread safety: safe from any thread, concurrently.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_get_level_error(const mlod_character_type* type, uint32_t layer,
                                                                   uint32_t clip, uint32_t level,
                                                                   mlod_level_error* out_error);

/* ===== LoD cache file: a built type written once (mlod cook), loaded without building ===== */

/*
 * A character type can be written to a versioned, little-endian, checksummed file (or
 * memory) and loaded back: the loaded type is the built one bit for bit, with no asset
 * behind it, at a small fraction of the build's cost (docs/cache_format.md). The loader
 * treats the bytes as untrusted: every count, offset and index is checked, and a file of
 * another format version or of a library with another data layout is refused (cook again).
 */

typedef struct mlod_character_type_load_desc {
    uint32_t struct_size;       /* MLOD_INIT; minimal prefix: through size */
    const char* path;           /* a cache file (UTF-8); NULL -> read `data` */
    const void* data;           /* the bytes of a cache file when path is NULL; only read during the call */
    size_t size;                /* bytes at data */
    mlod_allocator allocator;   /* all zero -> malloc/free */
    mlod_logger logger;         /* all zero -> silent; also used by later calls on the type */
    const mlod_limits* limits;  /* NULL -> the defaults (max_file_bytes bounds a file; the others its content) */
} mlod_character_type_load_desc;

/**
 * Load a character type from a cache file or from its bytes in memory. The type is
 * self-contained (no asset); it serves contexts and queries as a built one does.
 * Returns:       MLOD_OK; MLOD_ERROR_VERSION_MISMATCH for a header_version of another major,
 *                or a file of another format version or data layout; MLOD_ERROR_INVALID_ARGUMENT
 *                for a NULL desc/out_type, a short struct_size, neither or both of path and
 *                data, a half-set allocator; MLOD_ERROR_FILE_NOT_FOUND, _IO for the file;
 *                MLOD_ERROR_INVALID_FORMAT (not a cache file, truncated, checksum mismatch,
 *                malformed); MLOD_ERROR_INVALID_DATA (an index, count or invariant broken);
 *                MLOD_ERROR_LIMIT_EXCEEDED past desc->limits; MLOD_ERROR_OUT_OF_MEMORY. Each
 *                logged, naming the file (or "memory") and the problem. Nothing is left
 *                allocated on failure.
 * Thread safety: safe from any thread.
 * Allocation:    the type, from desc->allocator (a file is read into a temporary buffer of
 *                the C++ heap).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_load(const mlod_character_type_load_desc* desc,
                                                        uint32_t header_version, mlod_character_type** out_type);

/**
 * Write the type's cache file at `path` (replaced whole; a temporary beside it is renamed).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                path; MLOD_ERROR_IO when the file cannot be written; MLOD_ERROR_OUT_OF_MEMORY
 *                (each logged to the type's logger).
 * Thread safety: safe from any thread, concurrently (the type is only read).
 * Allocation:    the file's bytes, from the type's allocator, freed before returning.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_save(const mlod_character_type* type, const char* path);

/**
 * Write the type's cache file into memory. With out_data NULL, only *out_size is set (the
 * bytes needed); otherwise capacity must hold them. The same type gives the same bytes.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                out_size or a capacity below the size (logged; nothing written).
 * Thread safety: safe from any thread, concurrently.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_save_to_memory(const mlod_character_type* type, void* out_data,
                                                                  size_t capacity, size_t* out_size);
/**
 * The vertex ids (into the type's vertex buffer, ascending) of shared mesh level `mesh_level`:
 * compact vertex i of that level (mlod_character_skin_compact, _get_compact_indices) is
 * vertex out_vertex_ids[i], so a host gathers its static attributes (uv0...) once per level.
 * out_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a level out
 *                of range, a NULL output or a capacity below the level's vertex count (logged).
 * Thread safety: safe from any thread, concurrently.   Allocation: none.   Since: 0.2
 */
MLOD_API mlod_result MLOD_CALL mlod_character_type_get_level_vertices(const mlod_character_type* type,
                                                                     uint32_t mesh_level, uint32_t* out_vertex_ids,
                                                                     uint32_t capacity, uint32_t* out_count);

/* ===== Crowd context (mlod_context): characters, camera, one frame across all layers ===== */

/*
 * A context holds a crowd of characters of one or more character types (each character
 * names its type): it reserves a pool of max_characters and runs frames; the controller,
 * the budget, the stats and the histograms span every type:
 *
 *   mlod_context_begin_frame   one thread: camera, dt -> playback times, LoD per layer
 *   mlod_context_update_range  any threads, disjoint slot ranges: motion at its level on
 *                              the kept joints, reduced skeleton, palette, mesh level
 *   outputs                    mlod_character_get_palette / _write_indices / _skin,
 *                              mlod_context_get_stats / _get_level_histogram
 *
 * Threads: begin_frame on one thread; then mlod_context_get_job_ranges cuts the slots into N
 * ranges of about equal cost this frame (near characters cost more than far ones, so equal
 * slot counts are not equal work); each job calls update_range on its range; after a barrier
 * (every update_range returned) the outputs of any character may be read from any thread.
 *
 * Nothing after mlod_context_create allocates. Characters are ids (slot + generation):
 * a destroyed or made-up id is refused with MLOD_ERROR_INVALID_HANDLE (an id of another
 * context is refused too, unless it happens to name a live character of this one).
 * docs/crowd.md has the data flow, the memory per character and the threading rules.
 */

typedef struct mlod_context mlod_context;
typedef uint64_t mlod_character_id;
#define MLOD_CHARACTER_NONE 0u /* never a valid id */

typedef uint32_t mlod_crowd_mesh_mode;
#define MLOD_CROWD_MESH_SHARED_LEVELS 0u /* one of the asset's shared index buffers: O(1) per character (default) */
#define MLOD_CROWD_MESH_INCREMENTAL 1u   /* per-character collapse/undo, continuous and view-dependent */

typedef uint32_t mlod_lod_metric;
#define MLOD_LOD_DEFAULT 0u      /* MLOD_LOD_SCREEN_ERROR (a desc shorter than pixel_tolerance, from a 0.1.0
                                    header, reads 0 as distance, as it did then) */
#define MLOD_LOD_SCREEN_SIZE 1u  /* ranges in pixels of projected height, near > far */
#define MLOD_LOD_SCREEN_ERROR 2u /* each character's levels keep the sum of the layers' measured errors (and
                                    update-rate staleness) within pixel_tolerance at its distance */
#define MLOD_LOD_DISTANCE 3u     /* ranges in scene units, near < far (was 0 in 0.1.0 headers) */

typedef uint32_t mlod_budget_kind;
#define MLOD_BUDGET_NONE 0u
#define MLOD_BUDGET_JOINTS 1u           /* kept joints across the crowd (demotes skeleton levels) */
#define MLOD_BUDGET_TRIANGLES 2u        /* triangles (demotes mesh levels) */
#define MLOD_BUDGET_SKINNED_VERTICES 3u /* vertices of the current mesh levels (demotes mesh levels) */

/* mlod_context_desc.isa */
#define MLOD_ISA_BEST 0u
#define MLOD_ISA_SCALAR 1u
#define MLOD_ISA_SSE41 2u
#define MLOD_ISA_AVX2 3u
#define MLOD_ISA_AVX512 4u
/* A forced MLOD_ISA_* this CPU (or build) does not run makes mlod_context_create fail with
 * MLOD_ERROR_UNSUPPORTED (logged with the best available); mlod_context_info.isa says what runs.
 * ISAs agree within the bound docs/skinning.md states (bit-identical only within one ISA).
 * The ISA governs the skinning kernels; the pose path's palette products always take the best
 * the CPU has, with the same bits on every ISA (docs/skinning.md, src/simd/pose). */

/* mlod_context_desc.flags (besides MLOD_SAMPLE_NLERP) */
#define MLOD_SKIN_UNIT_NORMALS 0x8u /* mlod_character_skin writes unit normals; default: the blended
                                       normal, for hosts that normalize in the shader */
#define MLOD_UNBAKED_POSES 0x20u /* MLOD_LOD_SCREEN_ERROR: never pose from the types' baked palettes (default:
                                    a character whose clip is baked is posed from them where their measured
                                    error fits its motion share and it costs less; frozen holds only) */
#define MLOD_HOLD_EXTRAPOLATED 0x10u /* MLOD_LOD_SCREEN_ERROR: once a held pose's frozen bound no longer fits,
                                       its palette moves on at the velocity of the last two posings while
                                       that (second-order) bound fits: fewer re-posings, and
                                       mlod_character_lod.updated is 1 on those frames (fetch the palette
                                       again); a character CPU-skinned since its last posing stays frozen.
                                       Default: the pose stays as posed (the paper's hold; measured faster,
                                       docs/lod_control.md "Held poses") */

typedef struct mlod_context_desc {
    uint32_t struct_size;                     /* MLOD_INIT; minimal prefix: struct_size */
    uint32_t max_characters;                  /* pool size, 1..2^24; 0 -> 1024 */
    mlod_crowd_mesh_mode mesh_mode;           /* MLOD_CROWD_MESH_*; 0 -> shared levels */
    mlod_lod_metric metric;                   /* MLOD_LOD_*; 0 -> screen error (docs/lod_control.md) */
    float range_near[MLOD_LAYER_COUNT];       /* per layer, alpha 0 at near and 1 at far; near == far == 0 -> */
    float range_far[MLOD_LAYER_COUNT];        /*   5-60, 5-80, 10-100 m (distance), 400-50, 400-40, 300-30 px */
    uint32_t level_count[MLOD_LAYER_COUNT];   /* mlod_context_create only (else 0: the types hold it):
                                                 discrete levels per layer, 1..255; 0 -> the type defaults */
    float hysteresis;                         /* alpha margin (margin * levels < 0.5); 0 -> 0.02, < 0 -> none */
    uint32_t full_detail_layers;              /* bit (1 << MLOD_LAYER_*): held at full detail; 0 -> none */
    uint32_t flags;                           /* MLOD_SAMPLE_NLERP for cheaper rotations (0 -> slerp),
                                                 MLOD_SKIN_UNIT_NORMALS, MLOD_HOLD_EXTRAPOLATED, MLOD_UNBAKED_POSES */
    uint32_t isa;                             /* MLOD_ISA_*; 0 -> the fastest this CPU runs */
    uint32_t max_update_interval;             /* update-rate LoD: frames between re-posings at the coarsest
                                                 motion level, 1..255 (1 = every frame); 0 -> 4 */
    const mlod_mesh_lod_desc* mesh;           /* mlod_context_create only (else NULL): mesh build options; NULL ->
                                                 defaults. Its allocator, logger and shared_level_count are
                                                 unused (level_count[MLOD_LAYER_MESH] sets the shared levels) */
    mlod_allocator allocator;                 /* all zero -> malloc/free */
    mlod_logger logger;                       /* all zero -> the asset's (the first type's) logger */
    float pixel_tolerance;                    /* MLOD_LOD_SCREEN_ERROR: bound of each character's projected
                                                 error, pixels, (0, 10000]; 0 -> 1.0 */
} mlod_context_desc;

typedef struct mlod_context_info {
    uint32_t struct_size;                   /* MLOD_INIT; minimal prefix: through scratch_size */
    uint32_t max_characters;
    uint32_t live_characters;
    uint32_t joint_count;                   /* palette matrices per character (the most of any type) */
    uint32_t vertex_buffer_size;            /* the most vertices of any type's vertex buffer */
    uint32_t max_index_count;               /* an index buffer of any level of any type fits this many */
    uint32_t scratch_size;                  /* bytes of scratch per calling thread (update_range, skin) */
    uint32_t level_count[MLOD_LAYER_COUNT]; /* the most levels of any type (histogram sizes) */
    uint32_t state_bytes_per_character;     /* pool memory per character (the mesh mode decides) */
    uint32_t palette_bytes_per_character;   /* the palette output kept per character */
    uint32_t isa;                           /* the skinning kernel chosen: MLOD_ISA_SCALAR.. */
    uint32_t type_count;                    /* character types (1 for mlod_context_create) */
} mlod_context_info;

/* mlod_character_desc.flags */
#define MLOD_CHARACTER_CLAMP 0x1u          /* play once and hold the last pose (default: loop) */
#define MLOD_CHARACTER_PAUSED 0x2u         /* playback time does not advance */
#define MLOD_CHARACTER_VIEW_DEPENDENT 0x4u /* incremental mesh mode: patches facing away collapse first */

typedef struct mlod_character_desc {
    uint32_t struct_size; /* MLOD_INIT; minimal prefix: struct_size */
    uint32_t clip;        /* clip index of the character's type */
    float time;           /* playback time, seconds */
    float speed;          /* playback rate, |speed| <= 1000; 0 -> 1 (MLOD_CHARACTER_PAUSED holds the pose) */
    float position[3];    /* world position of the character's model-space origin (LoD distance from here) */
    float yaw;            /* radians about +Y from model space to world (view-dependent selection) */
    float radius;         /* bounding sphere (screen-error and screen-size metrics), > 0; 0 -> the type's bounding radius, in its units */
    float lod_bias;       /* distance * 2^bias; |bias| <= 16 */
    uint32_t flags;       /* MLOD_CHARACTER_* */
    uint32_t type;        /* index into the context's types (fixed at creation: set may not change it) */
} mlod_character_desc;

typedef struct mlod_frame_desc {
    uint32_t struct_size;    /* MLOD_INIT; minimal prefix: through dt */
    float eye[3];            /* camera position */
    float dt;                /* seconds since the last frame, finite, >= 0 */
    float vertical_fov;      /* radians in (0, pi), screen-size and screen-error metrics (and
                                every metric's error_px); 0 -> 1.0 */
    float viewport_height;   /* pixels, as vertical_fov; 0 -> 1080 */
    mlod_budget_kind budget; /* MLOD_BUDGET_*; 0 -> none */
    uint32_t reserved[2];    /* 0 (keeps budget_limit 8-aligned on every ABI) */
    uint64_t budget_limit;   /* the budget's total across the crowd */
    /* Appended (off-axis error projection, docs/lod_control.md): the camera's view
       direction, unit length (|length - 1| <= 1e-3), and the viewport's width in pixels, given
       together. With them the screen-error metric bounds a character's pixel scale over its
       bounding sphere off the view axis too (up to 1 / cos^2 of the angle to the axis larger,
       as toward the screen's corners), and every metric's error_px uses that scale, so they are
       checked whatever the metric. All 0 -> the on-axis scale at the Euclidean distance. */
    float forward[3];
    float viewport_width;
} mlod_frame_desc;

typedef struct mlod_character_lod {
    uint32_t struct_size;              /* MLOD_INIT; minimal prefix: through level */
    uint32_t level[MLOD_LAYER_COUNT];  /* after hysteresis and budget, 0 = full detail */
    float alpha[MLOD_LAYER_COUNT];     /* the controller's continuous value per layer, 0..1 */
    uint32_t kept_joints;
    uint32_t triangles;
    uint32_t vertices;                 /* used by the current mesh level (what skinning writes) */
    uint32_t motion_keys;              /* keys of the motion level sampled */
    uint32_t mesh_records;             /* collapses applied */
    uint32_t update_interval;          /* frames between re-posings (update-rate LoD) */
    uint32_t updated;                  /* 1: re-posed by the last update, or its held palette extrapolated
                                          or put back to the posed one (fetch the palette again); 0: its
                                          palette and mesh are last time's, so the host may keep its
                                          skinned output */
    float error_px;                    /* projected error of what it shows: its levels' measured errors
                                          plus a held pose's drift bound, pixels at the frame's camera */
    uint32_t baked;                    /* appended: 1 when its palette is from its type's baked palettes
                                          (full skeleton: level[MLOD_LAYER_SKELETON] 0) */
} mlod_character_lod;

typedef struct mlod_frame_stats {
    uint32_t struct_size;     /* MLOD_INIT; minimal prefix: through characters */
    uint32_t characters;      /* live characters */
    uint32_t updated;         /* characters re-posed this frame (update-rate LoD skips the others) */
    uint32_t reserved;        /* keeps the counters 8-aligned on every ABI */
    uint64_t joints, full_joints;          /* joints evaluated (re-posed characters only) / every joint of every character */
    /* triangles: drawn at the current levels; vertices: skinned (re-posed characters only) */
    uint64_t triangles, full_triangles;
    uint64_t vertices, full_vertices;
    uint32_t budget_feasible; /* 0: even the coarsest levels exceed the budget */
    uint32_t budget_demoted;  /* characters the budget made coarser than their distance asks */
    float max_error_px;       /* over the live characters: mlod_character_lod.error_px (every metric) */
    float mean_error_px;
} mlod_frame_stats;

/**
 * Create a crowd context over `type_count` character types (1..65536; characters name their
 * type by index into `types`): reserves the pool only (max_characters slots, a palette of the
 * most joints of any type each, the budget's scratch; in incremental mesh mode a mesh state
 * per slot sized for every type), so it is cheap. The types must outlive the context; they
 * are only read. desc->level_count and desc->mesh must be zero (the types hold them).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign type;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                types/desc/out_context, a type count out of range, a zero struct_size, build
 *                fields set, an unknown mode/metric/flag/isa, ranges out of order, a hysteresis
 *                too wide for a type's levels; MLOD_ERROR_OUT_OF_MEMORY (each logged).
 * Thread safety: safe from any thread; the types are only read (other contexts may be made
 *                over them at the same time).
 * Allocation:    the pool, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_create_for_types(const mlod_character_type* const* types,
                                                             uint32_t type_count, const mlod_context_desc* desc,
                                                             uint32_t header_version, mlod_context** out_context);

/**
 * Deprecated: build a type (mlod_character_type_create) and create contexts over it
 * (mlod_context_create_for_types), so the build is not repeated per context.
 * Create a one-type crowd context for `asset`: builds every layer (allocates; a fraction of a
 * second for a game character) and reserves the pool. The asset must outlive the context.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a NULL or foreign asset;
 *                MLOD_ERROR_VERSION_MISMATCH; MLOD_ERROR_NOT_FOUND when the asset has no mesh
 *                or no clip; MLOD_ERROR_INVALID_ARGUMENT for a NULL desc/out_context, a zero
 *                struct_size, an unknown mode/metric/flag/isa, ranges out of order, a level
 *                count or hysteresis out of range; MLOD_ERROR_UNSUPPORTED for a forced isa
 *                this CPU does not run; MLOD_ERROR_OUT_OF_MEMORY (each logged).
 * Thread safety: safe from any thread; the asset is only read.
 * Allocation:    everything the context will ever use, from desc->allocator.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_create(const mlod_asset* asset, const mlod_context_desc* desc,
                                                   uint32_t header_version, mlod_context** out_context);

/**
 * Destroy a context and every character in it. NULL does nothing.
 * Returns:       MLOD_OK (also for NULL); MLOD_ERROR_INVALID_HANDLE for a foreign pointer.
 * Thread safety: no other call may use the context during or after this call.
 * Allocation:    frees.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_destroy(mlod_context* context);

/**
 * Sizes and counts of the context; writes the fields that fit in struct_size.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT (NULL, short struct_size).
 * Thread safety: safe concurrently with other reads, not with create/destroy of characters.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_get_info(const mlod_context* context, mlod_context_info* out_info);

/**
 * Add a character to the crowd (full detail until the next frame).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                desc/out_id, a clip out of range, a non-finite field, a radius <= 0, a bias
 *                beyond 16 or unknown flags; MLOD_ERROR_LIMIT_EXCEEDED when the pool is full
 *                (max_characters live; each logged, nothing changes).
 * Thread safety: one thread, not during begin_frame or update_range.
 * Allocation:    none (a slot of the pool).   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_create(mlod_context* context, const mlod_character_desc* desc,
                                                     mlod_character_id* out_id);

/**
 * Remove a character; its id (and every copy of it) becomes stale.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE for a bad context or a stale/forged id.
 * Thread safety: as mlod_character_create.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_destroy(mlod_context* context, mlod_character_id id);

/**
 * A character's current desc (its playback time as advanced by the frames), so a host can
 * change one field and set it back.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE (context or id); MLOD_ERROR_INVALID_ARGUMENT
 *                for a NULL output or a zero struct_size (fields past struct_size are not written).
 * Thread safety: reads; not during begin_frame or update_range.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_get(const mlod_context* context, mlod_character_id id,
                                                  mlod_character_desc* out_desc);

/**
 * Replace a character's desc (move it, change its clip, time, speed, bias, flags). A change
 * of clip, time, clamp or view-dependence re-poses it at the next update; a move alone
 * waits for its update-rate turn (or the level change it causes), so setting positions every
 * frame costs nothing extra. A clip change restarts the motion cursor; LoD history is kept.
 * Returns:       as mlod_character_create, plus MLOD_ERROR_INVALID_HANDLE for a stale id.
 * Thread safety: as mlod_character_create.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_set(mlod_context* context, mlod_character_id id,
                                                  const mlod_character_desc* desc);

/**
 * Start a frame: advance every character's playback by dt * speed, compute its alpha and
 * level per layer (with hysteresis), and hand out the budget if one is set.
 * Returns:       MLOD_OK (also when the budget cannot be met: see mlod_frame_stats);
 *                MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL desc, a
 *                short struct_size, a non-finite eye, a negative or non-finite dt, a bad
 *                fov/viewport (screen size) or an unknown budget kind (logged; nothing changes);
 *                MLOD_ERROR_CALL_ORDER for a second begin_frame with no successful
 *                update_range since the last one (its dt would advance playback unseen; pass
 *                the sum of the dts to one call). Frame order: docs/crowd.md.
 * Thread safety: one thread; no other call on the context meanwhile.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_begin_frame(mlod_context* context, const mlod_frame_desc* desc);

/**
 * Update the characters in slots [first, first + count) of [0, max_characters) (free
 * slots are skipped): sample each one's motion level on its reduced skeleton, write its
 * palette, move its mesh to its level. `scratch` is the calling thread's, at least
 * info.scratch_size bytes, any alignment. Results do not depend on how slots are split.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a range
 *                beyond the pool or a NULL/short scratch (logged; nothing updated);
 *                MLOD_ERROR_CALL_ORDER before the context's first begin_frame. Several calls
 *                per frame are the norm (one per job); outputs read any time after.
 * Thread safety: calls on disjoint ranges may run on different threads at the same time
 *                (after begin_frame returned); nothing else on the context meanwhile.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_update_range(mlod_context* context, uint32_t first, uint32_t count,
                                                         void* scratch, uint32_t scratch_size);

/* mlod_context_get_job_ranges: the work a job's cost counts (a mask; 0 -> both) */
#define MLOD_JOB_UPDATE 0x1u /* mlod_context_update_range of the range */
#define MLOD_JOB_SKIN 0x2u   /* mlod_character_skin of its characters re-posed this frame */
#define MLOD_MAX_JOBS 65536u

/* A character's slot: the low 32 bits of its id (what update_range and job ranges count). */
#define MLOD_CHARACTER_SLOT(id) ((uint32_t)((id) & 0xffffffffu))

/* One job's slots [first, first + count): the arguments of one mlod_context_update_range. */
typedef struct mlod_job_range {
    uint32_t first;
    uint32_t count;
} mlod_job_range;

/**
 * Split this frame's slots [0, max_characters) into job_count contiguous ranges of about equal
 * estimated cost (in slot order, covering every slot exactly once; a range may be empty), so
 * N jobs finish together whatever the spawn order: the cost of a slot follows the levels
 * begin_frame chose and whether the character is re-posed this frame (kept joints, palette,
 * skinned vertices and influences; docs/crowd.md, "Threading"). Deterministic; O(slots).
 * Outputs never depend on the split. Use the same ranges for update_range and, after a
 * barrier, for the outputs of their characters (MLOD_CHARACTER_SLOT maps ids to slots).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, job_count 0 or above MLOD_MAX_JOBS, or unknown phase bits (logged).
 * Thread safety: reads; after begin_frame, not during begin_frame or update_range.
 * Allocation:    none.   Since: 0.2
 */
MLOD_API mlod_result MLOD_CALL mlod_context_get_job_ranges(const mlod_context* context, uint32_t phases,
                                                           uint32_t job_count, mlod_job_range* out_ranges);

/**
 * A character's levels and costs after the last update.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE (context or id); MLOD_ERROR_INVALID_ARGUMENT
 *                for a NULL output or a short struct_size.
 * Thread safety: reads; safe concurrently with other reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_get_lod(const mlod_context* context, mlod_character_id id,
                                                      mlod_character_lod* out_lod);

/**
 * The character's skinning palette: its type's joint_count column-major 4x4 matrices (model-space
 * joint matrix times inverse bind; a joint the skeleton layer removed carries its kept
 * ancestor's matrix, so the original weights skin unchanged on the GPU).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output or joint_capacity below its type's joint count.
 * Thread safety: reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_get_palette(const mlod_context* context, mlod_character_id id,
                                                          float* out_matrices, uint32_t joint_capacity);

/**
 * The index buffer of the character's current mesh level over its type's vertex buffer
 * (mlod_character_type_get_vertex_buffer), index_size 2 or 4 bytes. out_index_count may be NULL.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output, a short capacity, a bad index size or 16 bits too small (logged).
 * Thread safety: reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_write_indices(const mlod_context* context, mlod_character_id id,
                                                            uint32_t index_size, void* out_indices,
                                                            uint32_t index_capacity, uint32_t* out_index_count);

/**
 * Shared-level mesh mode: the index buffer of the character's current mesh level without a
 * copy: a pointer to its type's shared level buffer (32-bit indices over its type's vertex
 * buffer; the same pointer for every character at that level: an engine that uploaded the
 * levels once binds by pointer or level). Valid, immutable, while the type lives.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output; MLOD_ERROR_UNSUPPORTED in incremental mode (a buffer per character:
 *                mlod_character_write_indices).
 * Thread safety: reads.   Allocation: none.   Since: 0.2
 */
MLOD_API mlod_result MLOD_CALL mlod_character_get_shared_indices(const mlod_context* context, mlod_character_id id,
                                                                 const uint32_t** out_indices,
                                                                 uint32_t* out_index_count);

/**
 * Shared-level mesh mode, compact output: the index buffer of the character's current mesh
 * level over that level's own vertices numbered 0..n-1 (ascending vertex id: see
 * mlod_character_type_get_level_vertices), what mlod_character_skin_compact writes. A pointer
 * to its type's buffer (no copy; the same for every character at that level), valid while
 * the type lives.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                output; MLOD_ERROR_UNSUPPORTED in incremental mode.
 * Thread safety: reads.   Allocation: none.   Since: 0.2
 */
MLOD_API mlod_result MLOD_CALL mlod_character_get_compact_indices(const mlod_context* context, mlod_character_id id,
                                                                  const uint32_t** out_indices,
                                                                  uint32_t* out_index_count);

/**
 * Shared-level mesh mode, compact output: as mlod_character_skin, but the n vertices of the
 * character's current mesh level are written densely at 0..n-1 (ascending vertex id), for
 * mlod_character_get_compact_indices: a coarse level then writes a few contiguous cache lines
 * instead of a few vertices spread over the whole vertex buffer (faster for a host that keeps
 * a buffer per character, and a smaller upload). vertex_capacity >= n (at most the type's
 * vertex buffer size); out_vertex_count (may be NULL) receives n.
 * Returns:       as mlod_character_skin (vertex_capacity below the level's vertex count);
 *                MLOD_ERROR_UNSUPPORTED in incremental mode.
 * Thread safety: as mlod_character_skin.   Allocation: none.   Since: 0.2
 */
MLOD_API mlod_result MLOD_CALL mlod_character_skin_compact(const mlod_context* context, mlod_character_id id,
                                                           void* scratch, uint32_t scratch_size, float* out_positions,
                                                           uint32_t position_stride, float* out_normals,
                                                           uint32_t normal_stride, uint32_t vertex_capacity,
                                                           uint32_t* out_vertex_count);

/**
 * Power-Skinned positions (and normals, if out_normals is not NULL) of the vertices the
 * character's mesh level uses, written at their ids in the build's vertex buffer (so the
 * level's index buffer applies: its type's vertex buffer); other entries are left untouched. Strides are in bytes
 * (>= 12; e.g. an interleaved vertex). Shared-level mode uses the SIMD kernel chosen at
 * creation over the level's stream (K influences, removed joints merged); incremental mode
 * runs the same kernel over the character's active vertices, from its type's stream of every
 * vertex (scratch unused, may be NULL). Before a character's first update its palette is the
 * identity (bind pose).
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a NULL
 *                or short scratch, NULL positions, a stride below 12 or not a multiple of 4,
 *                vertex_capacity below its type's vertex_buffer_size, normals the mesh does not have.
 * Thread safety: reads the context; calls for different characters (or the same) may run on
 *                several threads with their own scratch and outputs.
 * Allocation:    none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_character_skin(const mlod_context* context, mlod_character_id id,
                                                   void* scratch, uint32_t scratch_size, float* out_positions,
                                                   uint32_t position_stride, float* out_normals,
                                                   uint32_t normal_stride, uint32_t vertex_capacity);

/**
 * The first type's vertex buffer (see mlod_character_type_get_vertex_buffer; for a context of
 * several types, ask each type):
 * positions 3 floats, normals 3 (zero when the mesh has none), uv0 2 (zero when none),
 * joints 4 uint16 and weights 4 floats per vertex (largest first, renormalized). Any
 * output may be NULL to skip it.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for a
 *                vertex_capacity below info.vertex_buffer_size (logged).
 * Thread safety: reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_get_vertex_buffer(const mlod_context* context, float* out_positions,
                                                              float* out_normals, float* out_uv0,
                                                              uint16_t* out_joints, float* out_weights,
                                                              uint32_t vertex_capacity);

/**
 * Totals over the live characters after the last update against full detail (every
 * character re-posed with every joint and every vertex, every frame): joints evaluated,
 * triangles drawn, vertices to skin, and how the budget went.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT (NULL, short struct_size).
 * Thread safety: reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_get_stats(const mlod_context* context, mlod_frame_stats* out_stats);

/**
 * Characters per level of `layer` (MLOD_LAYER_*): out_counts[level] for level 0 ..
 * info.level_count[layer] - 1.
 * Returns:       MLOD_OK; MLOD_ERROR_INVALID_HANDLE; MLOD_ERROR_INVALID_ARGUMENT for an
 *                unknown layer, a NULL output or a capacity below the level count.
 * Thread safety: reads.   Allocation: none.   Since: 0.1.0
 */
MLOD_API mlod_result MLOD_CALL mlod_context_get_level_histogram(const mlod_context* context, uint32_t layer,
                                                                uint32_t* out_counts, uint32_t capacity);


#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* MLOD_H */
