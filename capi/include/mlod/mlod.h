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

typedef struct mlod_asset_load_desc {
    uint32_t struct_size;     /* MLOD_INIT; minimal prefix: through `path` */
    const char* path;         /* .gltf, .glb or .bvh (UTF-8); required */
    float resample_rate;      /* keys/s for clips with non-uniform keys; 0 -> densest sampler (or 30) */
    mlod_allocator allocator; /* all zero -> malloc/free */
    mlod_logger logger;       /* all zero -> silent; also used by later calls on the asset */
} mlod_asset_load_desc;

/**
 * Load an asset from a glTF 2.0 (.gltf/.glb) or BVH file and validate it.
 * Every byte the asset holds, including the handle, comes from desc->allocator.
 * Returns:       MLOD_OK; MLOD_ERROR_VERSION_MISMATCH when header_version's major differs
 *                from the library's or the header is newer; MLOD_ERROR_INVALID_ARGUMENT
 *                for a NULL desc/out_asset, a struct_size below the minimal prefix, or a
 *                half-set allocator; MLOD_ERROR_FILE_NOT_FOUND, _IO, _INVALID_FORMAT,
 *                _INVALID_DATA, _UNSUPPORTED for bad files (the logger names the file and
 *                the problem); MLOD_ERROR_OUT_OF_MEMORY. On failure nothing is left allocated.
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

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* MLOD_H */
