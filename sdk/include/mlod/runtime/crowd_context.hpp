// The crowd run-time (ALGORITHMS.md 4, ARCHITECTURE.md): a pool of characters of any of the
// context's CharacterTypes (each character names its type), a camera, per-layer LoD ranges,
// and one frame across all three layers and every type (one controller, one budget):
//
//   beginFrame(camera, dt)          one thread: advances playback, computes every character's
//                                   alpha and level per layer (hysteresis, optional budget)
//   updateRange(first, count, ...)  any threads, disjoint slot ranges: samples the motion
//                                   level on the kept joints, evaluates the reduced skeleton,
//                                   writes the full-size palette, moves the mesh to its level
//   outputs                         palette(), writeIndices(), skin() (Power-Skinned CPU
//                                   positions/normals into host buffers), stats()
//
// create() reserves everything; no other call allocates. Ids carry a slot and a
// generation, so a stale or made-up id is refused (InvalidHandle), never undefined. (An id
// of another context is refused unless it happens to name a live character there.)
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "mlod/offline/character_type.hpp"
#include "mlod/core/assert.hpp"
#include "mlod/core/log.hpp"
#include "mlod/mesh/mesh_lod_state.hpp"
#include "mlod/motion/motion_sampler.hpp"
#include "mlod/runtime/job_split.hpp"
#include "mlod/runtime/lod_control.hpp"
#include "mlod/runtime/screen_error.hpp"
#include "mlod/simd/skinning_kernels.hpp"

namespace mlod {

// (generation << 32) | slot; generations start at 1, so 0 is never an id.
using CharacterId = uint64_t;
constexpr CharacterId kNoCharacter = 0;
constexpr uint32_t kMaxCrowdCharacters = 1u << 24;
constexpr float kMaxPlaybackSpeed = 1000.0f;
constexpr uint32_t kMaxCrowdTypes = 65536;  // character types one context may hold

enum class CrowdMeshMode : uint32_t {
    SharedLevels = 0,  // a character picks one of the asset's shared level index buffers: O(1) state
    Incremental = 1,   // a MeshLodState per character: continuous, per-record collapse/undo, view-dependent
};

enum class CrowdBudget : uint32_t {
    None = 0,
    Joints = 1,           // kept joints across the crowd (demotes skeleton levels)
    Triangles = 2,        // triangles (demotes mesh levels)
    SkinnedVertices = 3,  // vertices of the current mesh levels (demotes mesh levels)
};

// What a held pose (update-rate LoD, screen-error metric) shows between re-posings
// (docs/lod_control.md, "Held poses").
enum class PoseHold : uint32_t {
    // The paper's and earlier releases' hold: the palette and outputs stay as posed. The default
    // (measured faster: docs/benchmarks.md, "Extrapolated hold").
    Frozen = 0,
    // Once the frozen bound no longer fits, the palette moves on at the velocity of the last two
    // posings (a linear extrapolation of every skinned vertex, second-order error) while that
    // bound fits: fewer re-posings. A character whose outputs were CPU-skinned since its last
    // posing (skin, skinCompact) stays frozen, since the host keeps that output.
    Extrapolated = 1,
};

constexpr uint32_t kLodLayerMaskAll = 7u;  // bit (1 << LodLayer): the controller drives that layer

// jobRanges(): which work of a frame a job's cost counts (a mask).
constexpr uint32_t kCrowdJobUpdate = 1u;  // updateRange: motion, reduced skeleton, palette, mesh level
constexpr uint32_t kCrowdJobSkin = 2u;    // skin() of every character re-posed this frame
constexpr uint32_t kMaxCrowdJobs = 65536;

// A contiguous run of slots: one updateRange call (and one job's outputs).
struct CrowdJobRange {
    uint32_t first = 0;
    uint32_t count = 0;
};

struct CrowdContextOptions {
    uint32_t max_characters = 1024;
    CrowdMeshMode mesh_mode = CrowdMeshMode::SharedLevels;
    // ScreenError (the default): each character's levels keep the sum of the layers' measured
    // errors and of update-rate staleness, projected at its distance, within
    // screen_error.pixel_tolerance (docs/lod_control.md). Distance and ScreenSize use the ranges.
    LodMetric metric = LodMetric::ScreenError;
    ScreenErrorSettings screen_error;
    // [near, far] per layer (skeleton, mesh, motion), in scene units or pixels (ScreenSize);
    // near == far == 0 takes the metric's default (defaultLodRange).
    LodRange range[kLodLayerCount] = {{0.0f, 0.0f}, {0.0f, 0.0f}, {0.0f, 0.0f}};
    float hysteresis = 0.02f;            // alpha margin; margin * levels < 0.5
    uint32_t lod_layers = kLodLayerMaskAll;  // layers outside the mask stay at full detail
    RotationBlend rotation = RotationBlend::Slerp;
    IsaPreference isa = IsaPreference::Best;  // a forced ISA this CPU does not run: create fails (Unsupported)
    // CPU skinning normals: false (default) blended, for hosts that normalize in the shader;
    // true unit length (SkinningOutput::unit_normals).
    bool unit_normals = false;
    // Update-rate LoD (beyond the paper, as engines' animation budgets do): a character at
    // motion level l is re-posed every 1 + l * (max - 1) / (levels - 1) frames (rounded),
    // staggered by slot; in between it keeps its palette and mesh, and its time still
    // advances. 1 re-poses every character every frame. ScreenError: a character is re-posed
    // once its held pose could drift (clip vertex speed x clip time held) past what its
    // tolerance leaves, and at least every max_update_interval frames.
    uint32_t max_update_interval = 4;
    // What a held pose shows (screen-error metric only; the range metrics hold frozen).
    PoseHold pose_hold = PoseHold::Frozen;
    // Screen-error metric: a character whose type baked its clip may re-pose from the baked
    // palettes where their measured error fits the motion layer's part and it costs less
    // (docs/lod_control.md "Baked palettes"); with PoseHold::Frozen only (the extrapolated hold's
    // bound is the pose path's). false: always the pose path.
    bool baked_palettes = true;
};

struct CharacterDesc {
    uint32_t type = 0;   // index into the context's types; fixed at spawn
    uint32_t clip = 0;   // clip of that type
    float time = 0.0f;   // playback time, seconds
    float speed = 1.0f;  // playback rate, |speed| <= 1000
    bool loop = true;
    Vec3 position{0.0f};  // world position of the character's model-space origin (where distance is measured)
    float yaw = 0.0f;     // radians about +Y from model space to world, for view-dependent mesh selection
    float radius = 1.0f;  // bounding sphere, >= 0: 0 is the type's boundingRadius() (its own units)
    float bias = 0.0f;    // LoD bias, |bias| <= 16: distance * 2^bias
    bool view_dependent = false;  // Incremental mode: patches facing away collapse first
};

struct CrowdFrame {
    LodCamera camera;
    float dt = 0.0f;  // seconds since the previous frame, >= 0 and finite
    CrowdBudget budget = CrowdBudget::None;
    uint64_t budget_limit = 0;
};

// What one character costs this frame.
struct CharacterLod {
    uint8_t level[kLodLayerCount] = {};  // per LodLayer, after hysteresis and budget
    float alpha[kLodLayerCount] = {};
    uint32_t kept_joints = 0;
    uint32_t triangles = 0;
    uint32_t vertices = 0;     // of the current mesh level (what CPU skinning writes)
    uint32_t motion_keys = 0;  // keys of the motion level sampled
    uint32_t mesh_records = 0; // collapses applied
    uint32_t update_interval = 1;  // frames between re-posings (update-rate LoD)
    // Re-posed by the last updateRange, or its held palette extrapolated (extrapolated below) or
    // put back to the posed one: fetch the palette or skin it again (else its last output holds).
    bool updated = false;
    bool extrapolated = false; // held, its palette extrapolated by the last updateRange (PoseHold::Extrapolated)
    bool baked = false;        // its palette is the baked level's (full skeleton, the clip's baked samples)
    float error_px = 0.0f;     // projected error of what it shows (levels' errors + staleness), pixels
};

// Work of the last frame against full detail (every character re-posed with every joint and
// skinned with every vertex, every frame). joints and vertices count only the characters
// re-posed this frame (update-rate LoD skips the others); triangles count what is drawn.
struct CrowdStats {
    uint32_t characters = 0;
    uint32_t updated = 0;  // characters re-posed this frame
    uint64_t joints = 0, full_joints = 0;
    uint64_t triangles = 0, full_triangles = 0;
    uint64_t vertices = 0, full_vertices = 0;
    bool budget_feasible = true;  // false: even the coarsest levels exceed the budget
    uint32_t budget_demoted = 0;  // characters the budget made coarser than their distance asks
    // Projected error of what each character shows (the sum of its posed levels' measured
    // errors plus the drift bound of a held pose, at the nearest point of its bounding sphere
    // with the frame's camera), over the live characters; every metric reports it.
    float max_error_px = 0.0f;
    float mean_error_px = 0.0f;
};

class CrowdContext {
public:
    explicit CrowdContext(MemoryResource* r = std::pmr::get_default_resource());
    CrowdContext(const CrowdContext&) = delete;
    CrowdContext& operator=(const CrowdContext&) = delete;

    // Reserves the pool for options.max_characters characters of any of the `type_count`
    // built types (which must outlive the context; they are only read, so any number of
    // contexts on any threads may share them). Allocates; the only call that does.
    Result create(const CharacterType* const* types, uint32_t type_count, const CrowdContextOptions& options,
                  const Logger& log);
    // The checks of create that need no type (counts, modes, masks, ISA, metric, ranges,
    // tolerance): a caller that builds a type only to create a context runs them first, so a
    // bad desc is refused before the build.
    // `out_kernels` (may be null) receives the kernels the ISA preference resolves to.
    static Result checkOptions(const CrowdContextOptions& options, const Logger& log,
                               SkinningKernels* out_kernels = nullptr) noexcept;
    // A one-type context.
    Result create(const CharacterType& type, const CrowdContextOptions& options, const Logger& log) {
        const CharacterType* types[1] = {&type};
        return create(types, 1, options, log);
    }

    // Pool (one thread, not during updateRange). InvalidArgument: bad desc; LimitExceeded: pool full.
    Result spawn(const CharacterDesc& desc, CharacterId* out_id) noexcept;
    Result despawn(CharacterId id) noexcept;
    Result setCharacter(CharacterId id, const CharacterDesc& desc) noexcept;
    Result character(CharacterId id, CharacterDesc* out_desc) const noexcept;

    Result beginFrame(const CrowdFrame& frame) noexcept;
    // Per-thread scratch updateRange and skin need (any alignment).
    size_t scratchBytes() const noexcept { return scratch_bytes_; }
    // Slots [first, first + count) of [0, slotCount()); free slots are skipped. Disjoint
    // ranges may run on different threads at once; the result does not depend on the split.
    Result updateRange(uint32_t first, uint32_t count, void* scratch, size_t scratch_bytes) noexcept;
    // crowd_jobs.cpp: splits [0, slotCount()) into job_count contiguous ranges (in slot
    // order, covering every slot once; some may be empty) of about equal estimated cost of
    // this frame's `phases` (kCrowdJob* mask; 0 -> both), from the levels beginFrame chose and
    // who is re-posed this frame. Deterministic (integer costs), O(slots + jobs), no allocation.
    // Call after beginFrame, not during updateRange; the split changes no result.
    // Range: CrowdJobRange or any struct of uint32_t first, count (the C ABI's mlod_job_range).
    template <class Range>
    Result jobRanges(uint32_t phases, uint32_t job_count, Range* out_ranges) const noexcept {
        const Result res = checkJobRanges(phases, job_count, out_ranges != nullptr);
        if (ok(res)) splitByCost(slotCount(), job_count, [&](uint32_t slot) { return slotCost(slot, phases); }, out_ranges);
        return res;
    }
    // The estimated cost of one slot this frame (0 for a free slot): what jobRanges balances.
    uint64_t slotCost(uint32_t slot, uint32_t phases) const noexcept;

    // Outputs of the last updateRange that covered the character.
    Result characterLod(CharacterId id, CharacterLod* out) const noexcept;
    // The character's type (an index into the context's types).
    Result characterType(CharacterId id, uint32_t* out_type) const noexcept;
    // type(characterType).jointCount() model-space skinning matrices (removed joints carry
    // their kept ancestor's).
    Result palette(CharacterId id, const Mat4** out_palette) const noexcept;
    // Index buffer of the current mesh level over its type's mesh().vertices.
    Result writeIndices(CharacterId id, uint32_t* out, size_t capacity, size_t* out_written) const noexcept;
    Result writeIndices(CharacterId id, uint16_t* out, size_t capacity, size_t* out_written) const noexcept;
    // SharedLevels mode: the current level's index buffer without a copy (its type's shared
    // buffer: immutable, valid while the type lives). Incremental: Unsupported (per character).
    Result sharedIndices(CharacterId id, const uint32_t** out_indices, size_t* out_count) const noexcept;
    // Power-Skinned positions (and normals) of the current level's vertices, written at
    // their ids in its type's vertex buffer (capacity >= that type's vertex count); others untouched.
    Result skin(CharacterId id, void* scratch, size_t scratch_bytes, const SkinningOutput& output,
                uint32_t vertex_capacity) const noexcept;
    // SharedLevels mode, compact output: the current level's vertices written densely at
    // 0..n-1 (n = its type's levelVertexCount, ascending vertex id: levelVertexIds), for
    // compactIndices. A coarse level then writes a few contiguous lines instead of vertices
    // scattered over the whole vertex buffer. vertex_capacity >= n; Incremental: Unsupported.
    Result skinCompact(CharacterId id, void* scratch, size_t scratch_bytes, const SkinningOutput& output,
                       uint32_t vertex_capacity, uint32_t* out_vertex_count) const noexcept;
    // SharedLevels mode: the current level's index buffer over those compact vertices (its
    // type's: immutable, valid while the type lives). Incremental: Unsupported.
    Result compactIndices(CharacterId id, const uint32_t** out_indices, size_t* out_count) const noexcept;

    CrowdStats stats() const noexcept;
    // Characters per level of `layer` over every type: out has levelCount(layer) entries.
    void levelHistogram(LodLayer layer, uint32_t* out_counts) const noexcept;

    uint32_t slotCount() const noexcept { return static_cast<uint32_t>(slots_.size()); }
    uint32_t liveCount() const noexcept { return live_count_; }
    // The largest over the types (what a palette or a vertex output of any character fits in).
    uint32_t jointCount() const noexcept { return joint_count_; }
    uint32_t vertexBufferSize() const noexcept { return vertex_buffer_size_; }
    // The most levels of `layer` any type has (a type with fewer levels uses the first ones).
    uint32_t levelCount(LodLayer layer) const noexcept { return settings_.level_count[static_cast<uint32_t>(layer)]; }
    Isa isa() const noexcept { return kernels_.isa; }
    uint32_t typeCount() const noexcept { return static_cast<uint32_t>(types_.size()); }
    const CharacterType& type(uint32_t index) const noexcept { return *types_[index]; }
    const CharacterType* asset() const noexcept { return types_.empty() ? nullptr : types_[0]; }  // the first type
    // Bytes of per-character state, and of the per-character outputs the context holds.
    size_t stateBytesPerCharacter() const noexcept;
    size_t paletteBytesPerCharacter() const noexcept { return static_cast<size_t>(joint_count_) * sizeof(Mat4); }

    // Set by skin() / skinCompact() (const, any thread): the host keeps that CPU output while
    // the pose is held, so the hold stays frozen. Copyable for the slot array.
    struct SkinnedMark {
        mutable std::atomic<uint8_t> value{0};
        SkinnedMark() = default;
        SkinnedMark(const SkinnedMark& o) noexcept : value(o.value.load(std::memory_order_relaxed)) {}
        SkinnedMark& operator=(const SkinnedMark& o) noexcept {
            value.store(o.value.load(std::memory_order_relaxed), std::memory_order_relaxed);
            return *this;
        }
        bool get() const noexcept { return value.load(std::memory_order_relaxed) != 0; }
        void set(bool on) const noexcept { value.store(on ? 1 : 0, std::memory_order_relaxed); }
    };

    // The per-slot record (public for the state-size test; well under the 512-byte bound).
    struct Slot {
        uint32_t generation = 1;
        uint32_t type = 0;                       // index into types_
        uint8_t alive = 0;
        uint8_t loop = 1;
        uint8_t view_dependent = 0;
        uint8_t updated = 0;                     // re-posed by the last updateRange
        uint32_t clip = 0;
        uint32_t posed_clip = 0;                 // the clip the palette and outputs were made with
        float time = 0.0f;
        float speed = 1.0f;
        Vec3 position{0.0f};
        float yaw = 0.0f;
        float radius = 1.0f;
        float bias = 0.0f;
        LodState hysteresis;                     // previous raw levels per layer
        uint8_t level[kLodLayerCount] = {};      // after the budget
        uint8_t posed_level[kLodLayerCount] = {};  // the levels the palette and mesh were made at
        uint8_t interval = 1;                    // frames between re-posings
        uint8_t needs_update = 1;                // spawned, or clip/time/loop/view changed since the last posing
        float alpha[kLodLayerCount] = {};
        MotionCursor cursor;
        uint32_t mesh_records = 0;               // Incremental: target progressive level
        uint32_t triangles = 0;
        uint32_t vertices = 0;
        float pixels_per_unit = 0.0f;            // this frame's projection at the character (screen_error.hpp)
        float stale_time = 0.0f;                 // clip time played since the last posing, seconds
        float posed_time = 0.0f;                 // the clip time the palette and outputs were made at
        float stale_allowance = 0.0f;            // ScreenError: drift the tolerance leaves, scene units
        uint8_t stale_frames = 0;                // frames since the last posing (saturates)
        uint8_t wrapped = 0;                     // the looping time wrapped since the last posing
        // ScreenError: the allowance (scene units) the controller's levels were chosen for (< 0:
        // none yet, or the clip changed) and the staleness it left; kept while the allowance
        // stays within [choice_allowed, choice_allowed / (1 - margin)] (still within the bound,
        // and no layer would turn coarser), so a still character costs no search.
        float choice_allowed = -1.0f;
        float choice_staleness = 0.0f;
        uint32_t visited_frame = 0;              // the frame whose updateRange last covered it (jobRanges)
        // PoseHold::Extrapolated: the clip time of the posing before the last one (t0), whether the
        // last two posings make a velocity (same clip and skeleton/motion levels, no wrap, jump or
        // desc change between), whether the palette shown is extrapolated, and the CPU-skinned mark.
        float base_time = 0.0f;
        float shown_time = 0.0f;                 // the clip time the extrapolated palette shows
        uint8_t has_velocity = 0;
        uint8_t velocity_ready = 0;              // the velocity is in the hold storage (P1 kept beside it)
        uint8_t extrapolated = 0;
        uint8_t restored = 0;                    // the last updateRange put the posed palette back (an extrapolated hold ended)
        SkinnedMark skinned;
        float choice_step = 0.0f;                // the drift per frame the kept choice was planned with
        uint8_t baked = 0;                       // ScreenError: pose from the type's baked palettes
        uint8_t choice_baked = 0;                // the kept choice's (a budget frame clears baked alone)
        uint8_t posed_baked = 0;                 // the palette shown was made from them
    };

private:
    // The bounds of the two holds at the slot's time (scene units; extrapolated: infinite when it
    // cannot be shown), and the rule that picks what a held frame shows.
    struct HoldBounds {
        float frozen = 0.0f;
        float extrapolated = 0.0f;
    };
    Result slotOf(CharacterId id, uint32_t* out_slot) const noexcept;
    Result checkJobRanges(uint32_t phases, uint32_t job_count, bool has_output) const noexcept;
    Result checkDesc(const CharacterDesc& desc) const noexcept;
    void storeDesc(Slot& slot, const CharacterDesc& desc) noexcept;
    void applyBudget(const CrowdFrame& frame) noexcept;
    // The frame's order (docs/crowd.md, "Frame order"), checked in this one place.
    enum class FrameCall : uint8_t { Begin, Update };
    Result checkFrameOrder(FrameCall call) const noexcept;
    // crowd_screen_error.cpp: the ScreenError levels of one character, the error budget, the
    // projection every metric reports, and the re-posing rule of held poses.
    // units_per_pixel: the frame's pixel footprint per unit of distance, 2 tan(fov / 2) / H.
    // projection: the frame's ErrorProjection (screen_error.hpp), the distance errors are projected at.
    void chooseScreenErrorLevels(Slot& s, const CrowdFrame& frame, const ErrorProjection& projection,
                                 float units_per_pixel) noexcept;
    void applyErrorBudget(const CrowdFrame& frame, uint32_t layer, uint32_t live) noexcept;
    void projectErrors(const CrowdFrame& frame) noexcept;
    // out_bounds (may be null): the hold bounds it computed (left 0 when it decided without them).
    bool heldPoseExpired(const Slot& s, HoldBounds* out_bounds = nullptr) const noexcept;
    float heldDrift(const Slot& s) const noexcept;  // bound on the shown held pose's drift (scene units)
    // frozen_enough: a frozen bound at most this skips the extrapolated one (infinite then).
    HoldBounds holdBounds(const Slot& s, float frozen_enough = -1.0f) const noexcept;
    bool canExtrapolate(const Slot& s) const noexcept;
    // updateRange of a held slot: writes the extrapolated palette or restores the posed one.
    void showHeldPose(uint32_t slot, const HoldBounds& bounds) noexcept;
    // updateCharacter, before the new posing: keeps the last posed palette (P0 of the next hold).
    void keepPreviousPose(uint32_t slot, bool consistent) noexcept;
    float projectedErrorPx(const Slot& s) const noexcept;
    void updateCharacter(uint32_t slot, Transform* locals, Mat4* model) noexcept;
    // The SIMD skinning of a shared-level character's level stream (skin, skinCompact).
    Result skinLevelStream(uint32_t slot, void* scratch, size_t scratch_bytes, const SkinningOutput& output) const noexcept;
    Result sharedLevelSlot(CharacterId id, const char* what, uint32_t* out_slot) const noexcept;
    // updateRange's rule: the character is re-posed this frame (levels or desc changed, or its turn).
    bool dueForPosing(uint32_t slot, HoldBounds* out_bounds = nullptr) const noexcept;
    // Re-posed in this frame: updateRange's decision once it covered the slot, else dueForPosing.
    bool posedThisFrame(uint32_t slot) const noexcept;
    template <typename Index>
    Result writeIndicesOf(CharacterId id, Index* out, size_t capacity, size_t* out_written) const noexcept;

    const CharacterType& typeOf(const Slot& s) const noexcept {
        MLOD_ASSERT(s.type < types_.size());  // checked at spawn, fixed after
        return *types_[s.type];
    }

    MemoryResource* resource_;
    bool created_ = false;
    Array<const CharacterType*> types_;
    CrowdContextOptions options_;
    LodControlSettings settings_;
    Logger log_;
    SkinningKernels kernels_;
    uint32_t joint_count_ = 0;          // palette stride: the most joints of any type
    uint32_t vertex_buffer_size_ = 0;   // the most vertices of any type
    uint32_t live_count_ = 0;
    uint32_t frame_index_ = 0;  // beginFrame count: the update-rate stagger
    // 0: no frame begun yet; 1: begun, no update yet; 2: updated. Atomic: updateRange marks it
    // from several threads at once.
    std::atomic<uint8_t> frame_phase_{0};
    size_t scratch_bytes_ = 0;
    Vec3 frame_eye_{0.0f};
    Array<Slot> slots_;
    Array<uint32_t> free_slots_;  // a stack; the lowest slot on top first
    // Slot-major, joint_count_ each, from a 64-byte boundary inside palette_storage_: the
    // skinning kernels load palette matrices 32 or 64 bytes at a time (docs/skinning.md).
    Array<unsigned char> palette_storage_;
    Mat4* palettes_ = nullptr;
    // PoseHold::Extrapolated in screen-error mode: per slot, 2 * joint_count_ matrices from a
    // 64-byte boundary: the last posed palette, then its velocity (per second of clip time).
    Array<unsigned char> hold_storage_;
    Mat4* hold_palettes_ = nullptr;
    Array<MeshLodState> mesh_states_;  // Incremental mode only, one per slot
    // beginFrame's budget scratch, sized at create.
    Array<uint32_t> budget_live_;
    Array<float> budget_significance_;
    Array<uint32_t> budget_costs_;
    Array<uint8_t> budget_requested_;
    Array<uint8_t> budget_levels_;
    Array<uint32_t> budget_order_;
    Array<float> budget_errors_;  // ScreenError budget: per character, its levels' max errors
    Array<float> budget_ppu_;
    bool budget_feasible_ = true;
    bool mesh_budget_ = false;  // this frame's budget charges triangles or skinned vertices
    uint32_t budget_demoted_ = 0;
};

}  // namespace mlod
