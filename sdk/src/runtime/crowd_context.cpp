// The crowd context's creation and character pool: every allocation the run-time makes
// happens in create(); spawn/despawn only move slots between the free stack and the crowd.
#include "mlod/runtime/crowd_context.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "mlod/offline/default_levels.hpp"

namespace mlod {

// A type with default level counts works with the default alpha hysteresis in every metric.
static_assert(CrowdContextOptions{}.hysteresis * kMaxAutoLevels < 0.5f, "default hysteresis vs default levels");

namespace {

constexpr uint32_t kSlotBits = 32;

CharacterId makeId(uint32_t slot, uint32_t generation) noexcept {
    return (static_cast<uint64_t>(generation) << kSlotBits) | slot;
}

size_t alignUp(size_t n, size_t a) noexcept { return (n + a - 1) / a * a; }

// The controller's settings from the options, one level per layer until the types are known.
LodControlSettings lodSettings(const CrowdContextOptions& options) noexcept {
    LodControlSettings settings;
    settings.metric = options.metric;
    settings.hysteresis = options.hysteresis;
    for (uint32_t l = 0; l < kLodLayerCount; ++l) {
        settings.range[l] = isUnsetLodRange(options.range[l]) ? defaultLodRange(options.metric, l) : options.range[l];
        settings.level_count[l] = 1;
    }
    return settings;
}

}  // namespace

CrowdContext::CrowdContext(MemoryResource* r)
    : resource_(r), types_(r), slots_(r), free_slots_(r), palette_storage_(r), mesh_states_(r), budget_live_(r),
      budget_significance_(r), budget_costs_(r), budget_requested_(r), budget_levels_(r), budget_order_(r),
      budget_errors_(r), budget_ppu_(r) {}

Result CrowdContext::checkOptions(const CrowdContextOptions& options, const Logger& log,
                                  SkinningKernels* out_kernels) noexcept {
    if (options.max_characters < 1 || options.max_characters > kMaxCrowdCharacters)
        return fail(log, Result::InvalidArgument, "crowd context: max_characters %u outside 1..%u",
                    options.max_characters, kMaxCrowdCharacters);
    if (options.mesh_mode != CrowdMeshMode::SharedLevels && options.mesh_mode != CrowdMeshMode::Incremental)
        return fail(log, Result::InvalidArgument, "crowd context: unknown mesh mode %u",
                    static_cast<uint32_t>(options.mesh_mode));
    if (options.lod_layers > kLodLayerMaskAll)
        return fail(log, Result::InvalidArgument, "crowd context: layer mask 0x%x has unknown bits", options.lod_layers);
    if (options.max_update_interval < 1 || options.max_update_interval > 255)
        return fail(log, Result::InvalidArgument, "crowd context: max_update_interval %u outside 1..255",
                    options.max_update_interval);
    if (options.pose_hold != PoseHold::Extrapolated && options.pose_hold != PoseHold::Frozen)
        return fail(log, Result::InvalidArgument, "crowd context: unknown pose hold %u",
                    static_cast<uint32_t>(options.pose_hold));
    if (options.rotation != RotationBlend::Slerp && options.rotation != RotationBlend::Nlerp)
        return fail(log, Result::InvalidArgument, "crowd context: unknown rotation blend %u",
                    static_cast<uint32_t>(options.rotation));
    SkinningKernels kernels;
    Result res = resolveKernels(options.isa, availableIsaMask(), out_kernels ? out_kernels : &kernels, log);
    if (!ok(res)) return res;
    res = validateLodSettings(lodSettings(options), log);  // one level per layer: what holds for any type
    if (!ok(res)) return res;
    // Checked whatever the metric: a context's metric is fixed, but a bad tolerance is still a bad desc.
    return validateScreenErrorSettings(options.screen_error, log);
}

Result CrowdContext::create(const CharacterType* const* types, uint32_t type_count, const CrowdContextOptions& options,
                            const Logger& log) {
    log_ = log;
    created_ = false;
    if (!types || type_count < 1 || type_count > kMaxCrowdTypes)
        return fail(log, Result::InvalidArgument, "crowd context: %u character types (1..%u)", types ? type_count : 0u,
                    kMaxCrowdTypes);
    Result res = checkOptions(options, log, &kernels_);
    if (!ok(res)) return res;
    LodControlSettings settings = lodSettings(options);
    uint32_t max_joints = 0, max_vertices = 0, max_levels[kLodLayerCount] = {1, 1, 1};
    for (uint32_t t = 0; t < type_count; ++t) {
        if (!types[t] || !types[t]->built())
            return fail(log, Result::InvalidArgument, "crowd context: character type %u is null or not built", t);
        // Each type's own level counts must suit the hysteresis and ranges.
        LodControlSettings own = settings;
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            own.level_count[l] = types[t]->levelCount(l);
            max_levels[l] = std::max(max_levels[l], own.level_count[l]);
        }
        res = validateLodSettings(own, log);
        if (!ok(res)) return res;
        max_joints = std::max(max_joints, types[t]->jointCount());
        max_vertices = std::max(max_vertices, types[t]->mesh().vertexCount());
    }
    for (uint32_t l = 0; l < kLodLayerCount; ++l) settings.level_count[l] = max_levels[l];

    // Per-character arrays in elements: keep every size_t product exact on 32-bit targets too.
    const uint64_t palette_entries = static_cast<uint64_t>(options.max_characters) * max_joints;
    if (palette_entries > SIZE_MAX / sizeof(Mat4))
        return fail(log, Result::InvalidArgument, "crowd context: %u characters x %u joints exceed the address space",
                    options.max_characters, max_joints);
    types_.assign(types, types + type_count);
    options_ = options;
    settings_ = settings;
    joint_count_ = max_joints;
    vertex_buffer_size_ = max_vertices;
    const uint32_t n = options.max_characters;
    slots_.assign(n, Slot{});
    free_slots_.resize(n);
    for (uint32_t i = 0; i < n; ++i) free_slots_[i] = n - 1 - i;  // slot 0 on top
    live_count_ = 0;
    palette_storage_.assign(static_cast<size_t>(n) * joint_count_ * sizeof(Mat4) + kPaletteAlignment - 1, 0);
    const uintptr_t storage = reinterpret_cast<uintptr_t>(palette_storage_.data());
    palettes_ = reinterpret_cast<Mat4*>((storage + kPaletteAlignment - 1) & ~uintptr_t{kPaletteAlignment - 1});
    std::fill_n(palettes_, static_cast<size_t>(n) * joint_count_, Mat4(1.0f));
    hold_storage_.clear();
    hold_palettes_ = nullptr;
    if (options.metric == LodMetric::ScreenError && options.pose_hold == PoseHold::Extrapolated) {
        // The last posed palette and its velocity per slot, reserved here: a held frame allocates nothing.
        hold_storage_.assign(static_cast<size_t>(n) * 2 * joint_count_ * sizeof(Mat4) + kPaletteAlignment - 1, 0);
        const uintptr_t hold = reinterpret_cast<uintptr_t>(hold_storage_.data());
        hold_palettes_ = reinterpret_cast<Mat4*>((hold + kPaletteAlignment - 1) & ~uintptr_t{kPaletteAlignment - 1});
    }
    mesh_states_.clear();
    if (options.mesh_mode == CrowdMeshMode::Incremental) {
        mesh_states_.reserve(n);
        for (uint32_t i = 0; i < n; ++i) {
            mesh_states_.emplace_back(resource_);
            // Sized for every type in turn, so spawning a character of any type re-inits
            // the slot's state within its capacity (no allocation); the first type last.
            for (uint32_t t = type_count; t-- > 0;) mesh_states_.back().init(types[t]->mesh());
        }
    }
    const uint32_t budget_levels = std::max({max_levels[0], max_levels[1], max_levels[2]});
    budget_live_.resize(n);
    budget_significance_.resize(n);
    budget_costs_.resize(static_cast<size_t>(n) * budget_levels);
    budget_requested_.resize(n);
    budget_levels_.resize(n);
    budget_order_.resize(n);
    budget_errors_.resize(static_cast<size_t>(n) * budget_levels);
    budget_ppu_.resize(n);

    // updateRange: locals + model matrices, aligned inside (skinning reads the palette in place).
    const size_t update = alignUp(sizeof(Transform) * joint_count_, 64) + sizeof(Mat4) * joint_count_;
    scratch_bytes_ = update + 64;
    created_ = true;
    return Result::Ok;
}

size_t CrowdContext::stateBytesPerCharacter() const noexcept {
    size_t bytes = sizeof(Slot) + sizeof(uint32_t);  // the slot and its free-stack entry
    if (!mesh_states_.empty()) bytes += sizeof(MeshLodState) + mesh_states_[0].arrayBytes();
    if (hold_palettes_) bytes += 2 * paletteBytesPerCharacter();  // the extrapolated hold's posed palette and velocity
    return bytes;
}

Result CrowdContext::slotOf(CharacterId id, uint32_t* out_slot) const noexcept {
    const uint32_t slot = static_cast<uint32_t>(id & 0xFFFFFFFFu);
    const uint32_t generation = static_cast<uint32_t>(id >> kSlotBits);
    if (!created_) return fail(log_, Result::InvalidHandle, "crowd context: not created");
    if (id == kNoCharacter || slot >= slots_.size() || !slots_[slot].alive || slots_[slot].generation != generation)
        return fail(log_, Result::InvalidHandle, "crowd context: character id 0x%llx is stale or not from this context",
                    static_cast<unsigned long long>(id));
    *out_slot = slot;
    return Result::Ok;
}

Result CrowdContext::checkDesc(const CharacterDesc& d) const noexcept {
    if (d.type >= typeCount())
        return fail(log_, Result::InvalidArgument, "crowd context: character type %u of %u", d.type, typeCount());
    if (d.clip >= types_[d.type]->clipCount())
        return fail(log_, Result::InvalidArgument, "crowd context: clip %u of %u (type %u)", d.clip,
                    types_[d.type]->clipCount(), d.type);
    const float values[] = {d.time, d.speed, d.position.x, d.position.y, d.position.z, d.yaw, d.radius, d.bias};
    const char* names[] = {"time", "speed", "position.x", "position.y", "position.z", "yaw", "radius", "bias"};
    for (size_t i = 0; i < sizeof(values) / sizeof(values[0]); ++i)
        if (!std::isfinite(values[i]))
            return fail(log_, Result::InvalidArgument, "crowd context: character %s is not finite", names[i]);
    if (std::fabs(d.speed) > kMaxPlaybackSpeed)
        return fail(log_, Result::InvalidArgument, "crowd context: character speed %g outside [-%g, %g]",
                    static_cast<double>(d.speed), static_cast<double>(kMaxPlaybackSpeed),
                    static_cast<double>(kMaxPlaybackSpeed));
    if (!(d.radius >= 0.0f))
        return fail(log_, Result::InvalidArgument, "crowd context: character radius %g must be positive (0: the type's)",
                    static_cast<double>(d.radius));
    if (std::fabs(d.bias) > kMaxLodBias)
        return fail(log_, Result::InvalidArgument, "crowd context: character bias %g outside [-%g, %g]",
                    static_cast<double>(d.bias), static_cast<double>(kMaxLodBias), static_cast<double>(kMaxLodBias));
    return Result::Ok;
}

void CrowdContext::storeDesc(Slot& s, const CharacterDesc& d) noexcept {
    // What changes the pose re-poses at once; a move alone waits for the character's turn (or
    // for the level change it causes), so hosts may set positions every frame.
    if (s.clip != d.clip || s.time != d.time || s.loop != (d.loop ? 1 : 0) ||
        s.view_dependent != (d.view_dependent ? 1 : 0))
        s.needs_update = 1;
    if (s.clip != d.clip) {
        s.cursor = MotionCursor{};
        s.choice_allowed = -1.0f;  // another clip's levels and errors
        s.baked = s.choice_baked = 0;  // and its baked palettes
    }
    s.clip = d.clip;
    s.time = d.time;
    s.speed = d.speed;
    s.loop = d.loop ? 1 : 0;
    s.position = d.position;
    s.yaw = d.yaw;
    s.radius = d.radius > 0.0f ? d.radius : types_[d.type]->boundingRadius();  // 0: the type's, in its units
    s.bias = d.bias;
    s.view_dependent = d.view_dependent ? 1 : 0;
}

Result CrowdContext::spawn(const CharacterDesc& desc, CharacterId* out_id) noexcept {
    if (!created_) return fail(log_, Result::InvalidHandle, "crowd context: not created");
    if (!out_id) return fail(log_, Result::InvalidArgument, "crowd context: spawn: out_id is null");
    Result res = checkDesc(desc);
    if (!ok(res)) return res;
    if (free_slots_.empty())
        return fail(log_, Result::LimitExceeded, "crowd context: the pool is full (%u characters; raise max_characters)",
                    slotCount());
    const uint32_t slot = free_slots_.back();
    free_slots_.pop_back();  // never reallocates: capacity was reserved at create
    Slot& s = slots_[slot];
    const uint32_t generation = s.generation;
    s = Slot{};  // needs_update = 1, posed levels 0
    s.generation = generation;
    s.alive = 1;
    s.type = desc.type;
    s.clip = desc.clip;
    s.posed_clip = desc.clip;
    storeDesc(s, desc);
    // Until its first update the character shows its bind pose (not the slot's last occupant).
    std::fill_n(&palettes_[static_cast<size_t>(slot) * joint_count_], joint_count_, Mat4(1.0f));
    if (!mesh_states_.empty()) {
        if (types_.size() > 1) mesh_states_[slot].init(types_[desc.type]->mesh());  // within the reserved capacity
        else mesh_states_[slot].setLevel(0);
    }
    ++live_count_;
    *out_id = makeId(slot, generation);
    return Result::Ok;
}

Result CrowdContext::despawn(CharacterId id) noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    Slot& s = slots_[slot];
    s.alive = 0;
    s.generation = s.generation == 0xFFFFFFFFu ? 1u : s.generation + 1u;  // 0 stays reserved for "no id"
    free_slots_.push_back(slot);
    --live_count_;
    return Result::Ok;
}

Result CrowdContext::setCharacter(CharacterId id, const CharacterDesc& desc) noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    res = checkDesc(desc);
    if (!ok(res)) return res;
    if (desc.type != slots_[slot].type)
        return fail(log_, Result::InvalidArgument, "crowd context: a character's type is fixed at creation (%u, not %u)",
                    slots_[slot].type, desc.type);
    storeDesc(slots_[slot], desc);
    return Result::Ok;
}

Result CrowdContext::character(CharacterId id, CharacterDesc* out) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    if (!out) return fail(log_, Result::InvalidArgument, "crowd context: character: output is null");
    const Slot& s = slots_[slot];
    out->type = s.type;
    out->clip = s.clip;
    out->time = s.time;
    out->speed = s.speed;
    out->loop = s.loop != 0;
    out->position = s.position;
    out->yaw = s.yaw;
    out->radius = s.radius;
    out->bias = s.bias;
    out->view_dependent = s.view_dependent != 0;
    return Result::Ok;
}

Result CrowdContext::characterType(CharacterId id, uint32_t* out_type) const noexcept {
    uint32_t slot = 0;
    Result res = slotOf(id, &slot);
    if (!ok(res)) return res;
    if (!out_type) return fail(log_, Result::InvalidArgument, "crowd context: character type: output is null");
    *out_type = slots_[slot].type;
    return Result::Ok;
}

}  // namespace mlod
