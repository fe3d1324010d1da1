// One crowd frame: beginFrame (controller, playback, budget: one thread) and updateRange
// (motion, reduced skeleton, palette, mesh level: any thread, disjoint slots). No allocation.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>

#include "mlod/runtime/crowd_context.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"

namespace mlod {

namespace {

constexpr uint32_t kSkeleton = static_cast<uint32_t>(LodLayer::Skeleton);
constexpr uint32_t kMesh = static_cast<uint32_t>(LodLayer::Mesh);
constexpr uint32_t kMotion = static_cast<uint32_t>(LodLayer::Motion);

void* alignPointer(void* p, size_t a) noexcept {
    const uintptr_t u = reinterpret_cast<uintptr_t>(p);
    return reinterpret_cast<void*>((u + a - 1) / a * a);
}

float advanceTime(float time, float step, float duration, bool loop) noexcept {
    if (!std::isfinite(time + step)) return time;  // dt * speed overflowed: hold rather than go NaN
    time += step;
    // Looping keeps the time inside one cycle so float precision does not erode over hours.
    if (loop && duration > 0.0f) {
        time = std::fmod(time, duration);
        if (time < 0.0f) time += duration;
    }
    return time;
}

}  // namespace

namespace {
constexpr uint8_t kNoFrame = 0, kFrameBegun = 1, kFrameUpdated = 2;
}  // namespace

// begin_frame -> update_range (any number, any threads) -> outputs -> the next begin_frame.
// Outputs are defined at any time (the last update's, the bind pose before the first).
Result CrowdContext::checkFrameOrder(FrameCall call) const noexcept {
    const uint8_t phase = frame_phase_.load(std::memory_order_relaxed);
    if (call == FrameCall::Update && phase == kNoFrame)
        return fail(log_, Result::CallOrder,
                    "crowd frame: update_range before any begin_frame (no camera, levels or playback time yet)");
    if (call == FrameCall::Begin && phase == kFrameBegun)
        return fail(log_, Result::CallOrder,
                    "crowd frame: begin_frame twice with no update_range between: the first frame's dt would "
                    "advance playback unseen (pass the sum of both dts to one begin_frame)");
    return Result::Ok;
}

Result CrowdContext::beginFrame(const CrowdFrame& frame) noexcept {
    if (!created_) return fail(log_, Result::InvalidHandle, "crowd context: not created");
    Result res = checkFrameOrder(FrameCall::Begin);
    if (!ok(res)) return res;
    res = validateLodCamera(frame.camera, settings_.metric, log_);
    if (!ok(res)) return res;
    if (!(frame.dt >= 0.0f) || !std::isfinite(frame.dt))
        return fail(log_, Result::InvalidArgument, "crowd frame: dt %g must be finite and >= 0",
                    static_cast<double>(frame.dt));
    if (static_cast<uint32_t>(frame.budget) > static_cast<uint32_t>(CrowdBudget::SkinnedVertices))
        return fail(log_, Result::InvalidArgument, "crowd frame: unknown budget kind %u",
                    static_cast<uint32_t>(frame.budget));
    frame_eye_ = frame.camera.eye;
    ++frame_index_;
    const uint32_t max_interval = std::max(1u, std::min(options_.max_update_interval, 255u));
    const float units_per_pixel = unitsForPixels(1.0f, 1.0f, frame.camera);  // once a frame: one tan
    const ErrorProjection projection(frame.camera);
    for (Slot& s : slots_) {
        if (!s.alive) continue;
        const CharacterType& type = typeOf(s);
        const uint32_t motion_levels = type.levelCount(kMotion);
        const float before = s.time;
        s.time = advanceTime(s.time, frame.dt * s.speed, type.clip(s.clip).duration, s.loop != 0);
        // A wrap jumps from the clip's last pose to its first: a held pose's drift bound does not cover it.
        if ((frame.dt * s.speed > 0.0f && s.time < before) || (frame.dt * s.speed < 0.0f && s.time > before)) s.wrapped = 1;
        s.stale_time += std::fabs(frame.dt * s.speed);
        if (s.stale_frames < 255) ++s.stale_frames;
        if (settings_.metric == LodMetric::ScreenError) {
            chooseScreenErrorLevels(s, frame, projection, units_per_pixel);
            continue;
        }
        const LodAlphas alphas = computeLodAlphas(settings_, frame.camera, LodCharacter{s.position, s.radius, s.bias});
        for (uint32_t l = 0; l < kLodLayerCount; ++l) {
            const bool driven = (options_.lod_layers >> l) & 1u;
            const float alpha = driven ? alphas.alpha[l] : 0.0f;
            const uint32_t level =
                driven ? lodLevelWithHysteresis(alpha, type.levelCount(l), settings_.hysteresis, s.hysteresis.level[l])
                       : 0u;
            s.hysteresis.level[l] = static_cast<uint8_t>(level);
            s.level[l] = static_cast<uint8_t>(level);
            s.alpha[l] = alpha;
        }
        s.interval = static_cast<uint8_t>(
            motion_levels > 1 ? 1u + (s.level[kMotion] * (max_interval - 1) + (motion_levels - 1) / 2) / (motion_levels - 1)
                              : 1u);
    }
    mesh_budget_ = frame.budget == CrowdBudget::Triangles || frame.budget == CrowdBudget::SkinnedVertices;
    applyBudget(frame);
    if (settings_.metric != LodMetric::ScreenError) projectErrors(frame);  // screen error projected above
    frame_phase_.store(kFrameBegun, std::memory_order_relaxed);
    return Result::Ok;
}

void CrowdContext::applyBudget(const CrowdFrame& frame) noexcept {
    budget_feasible_ = true;
    budget_demoted_ = 0;
    if (frame.budget == CrowdBudget::None) return;
    const uint32_t layer = frame.budget == CrowdBudget::Joints ? kSkeleton : kMesh;
    const uint32_t levels = settings_.level_count[layer];  // the most of any type: shorter rows repeat their last cost
    const bool driven = (options_.lod_layers >> layer) & 1u;
    uint32_t m = 0;
    uint64_t full_cost = 0;
    for (uint32_t slot = 0; slot < slots_.size(); ++slot) {
        const Slot& s = slots_[slot];
        if (!s.alive) continue;
        budget_live_[m] = slot;
        // Finite even for a character absurdly far away (the allocator refuses non-finite values).
        const float significance = -biasedDistance(glm::length(s.position - frame_eye_), s.bias);
        budget_significance_[m] = std::isfinite(significance) ? significance : -FLT_MAX;
        budget_requested_[m] = s.level[layer];
        const CharacterType& type = typeOf(s);
        const uint32_t own = type.levelCount(layer);
        uint32_t* row = &budget_costs_[static_cast<size_t>(m) * levels];
        for (uint32_t l = 0; l < levels; ++l) {
            uint32_t cost = row[l > 0 ? l - 1 : 0];
            if (l < own) {
                if (frame.budget == CrowdBudget::Joints) cost = type.reducedSkeleton(s.clip, l).kept_count;
                else if (frame.budget == CrowdBudget::Triangles) cost = type.sharedLevels().levelTriangleCount(l);
                else cost = type.levelVertexCount(l);
            }
            row[l] = l > 0 ? std::min(row[l - 1], cost) : cost;  // the allocator wants non-increasing rows
        }
        full_cost += row[0];
        ++m;
    }
    if (m == 0) return;
    if (!driven) {  // a layer held at full detail is not demoted; only report whether it fits
        budget_feasible_ = full_cost <= frame.budget_limit;
        return;
    }
    if (settings_.metric == LodMetric::ScreenError) {
        applyErrorBudget(frame, layer, m);
        return;
    }
    LodBudgetJob job;
    job.significance = budget_significance_.data();
    job.level_costs = budget_costs_.data();
    job.requested_levels = budget_requested_.data();
    job.character_count = m;
    job.level_count = levels;
    job.budget = frame.budget_limit;
    job.scratch = budget_order_.data();
    job.out_levels = budget_levels_.data();
    LodBudgetReport report;
    const Result res = allocateLodBudget(job, Logger{}, &report);
    if (!ok(res) && report.feasible) {  // refused for another reason: keep the controller's levels
        logf(log_, LogLevel::Warning, "crowd frame: budget not applied (allocator refused the job)");
        return;
    }
    budget_feasible_ = report.feasible;  // infeasible: everyone at the coarsest level, levels written
    budget_demoted_ = report.demoted_count;
    for (uint32_t i = 0; i < m; ++i) {  // a level past the type's last costs what its last does: clamp
        Slot& s = slots_[budget_live_[i]];
        s.level[layer] = static_cast<uint8_t>(std::min<uint32_t>(budget_levels_[i], typeOf(s).levelCount(layer) - 1));
    }
}

Result CrowdContext::updateRange(uint32_t first, uint32_t count, void* scratch, size_t scratch_bytes) noexcept {
    if (!created_) return fail(log_, Result::InvalidHandle, "crowd context: not created");
    if (first > slotCount() || count > slotCount() - first)
        return fail(log_, Result::InvalidArgument, "crowd update: range [%u, %u + %u) outside the %u slots", first, first,
                    count, slotCount());
    if (!scratch || scratch_bytes < scratch_bytes_)
        return fail(log_, Result::InvalidArgument, "crowd update: scratch of %zu bytes, %zu needed",
                    scratch ? scratch_bytes : size_t{0}, scratch_bytes_);
    const Result order = checkFrameOrder(FrameCall::Update);
    if (!ok(order)) return order;
    Transform* locals = static_cast<Transform*>(alignPointer(scratch, 64));
    Mat4* model = static_cast<Mat4*>(
        alignPointer(reinterpret_cast<unsigned char*>(locals) + sizeof(Transform) * joint_count_, 64));
    for (uint32_t slot = first; slot < first + count; ++slot) {
        Slot& s = slots_[slot];
        if (!s.alive) continue;
        HoldBounds bounds;
        bounds.frozen = -1.0f;  // not computed
        s.updated = dueForPosing(slot, &bounds);
        s.restored = 0;
        s.visited_frame = frame_index_;
        if (s.updated) updateCharacter(slot, locals, model);
        else if (hold_palettes_) showHeldPose(slot, bounds.frozen >= 0.0f ? bounds : holdBounds(s, s.stale_allowance));
    }
    frame_phase_.store(kFrameUpdated, std::memory_order_relaxed);
    return Result::Ok;
}

bool CrowdContext::dueForPosing(uint32_t slot, HoldBounds* out_bounds) const noexcept {
    const Slot& s = slots_[slot];
    // Update-rate LoD: re-pose on the character's stagger frame, or at once when its
    // levels or desc changed (so outputs never mix levels).
    const bool relevelled = std::memcmp(s.level, s.posed_level, sizeof(s.level)) != 0 || s.baked != s.posed_baked;
    const bool turn =
        settings_.metric == LodMetric::ScreenError ? heldPoseExpired(s, out_bounds) : (frame_index_ + slot) % s.interval == 0;
    return s.needs_update || relevelled || turn;
}

bool CrowdContext::posedThisFrame(uint32_t slot) const noexcept {
    const Slot& s = slots_[slot];
    return s.visited_frame == frame_index_ ? s.updated != 0 : dueForPosing(slot);
}

void CrowdContext::updateCharacter(uint32_t slot, Transform* locals, Mat4* model) noexcept {
    Slot& s = slots_[slot];
    // The last two posings make a velocity when nothing but playback moved between them (the
    // first posing, a desc change or time jump, a wrap, a clip or pose-level change break it).
    // A baked pose holds frozen: the velocity-change profiles bound the pose path's extrapolation.
    const bool consistent = !s.needs_update && !s.wrapped && s.posed_clip == s.clip && !s.baked && !s.posed_baked &&
                            s.posed_level[kSkeleton] == s.level[kSkeleton] && s.posed_level[kMotion] == s.level[kMotion];
    if (hold_palettes_) keepPreviousPose(slot, consistent);
    std::memcpy(s.posed_level, s.level, sizeof(s.level));
    s.posed_clip = s.clip;
    s.needs_update = 0;
    s.stale_time = 0.0f;
    s.posed_time = s.time;
    s.stale_frames = 0;
    s.wrapped = 0;
    const CharacterType& type = typeOf(s);
    s.posed_baked = s.baked;
    Mat4* palette = &palettes_[static_cast<size_t>(slot) * joint_count_];
    if (s.baked) {  // the baked level: one lerp of two samples per joint (chosen at skeleton level 0)
        type.bakedPalette(s.clip, s.time, s.loop != 0, palette);
    } else {
        // A Curve hold: the level's reduced skeleton in the hold window of this time.
        const ReducedSkeleton& reduced =
            type.reducedSkeleton(s.clip, s.level[kSkeleton], type.holdWindowAt(s.clip, s.time, s.loop != 0));
        const MotionKeys& keys = type.motionKeys(s.clip, s.level[kMotion]);
        MotionSampleOptions sample;
        sample.loop = s.loop != 0;
        sample.rotation = options_.rotation;
        sampleMotionJoints(keys, s.time, sample, &s.cursor, reduced.kept.data(), reduced.kept_count, locals);
        reducedLocalToModel(type.skeletonLod().graph(), reduced, locals, model);
        reducedSkinningPalette(type.skeleton(), reduced, model, palette);
    }

    const SharedMeshLevels& shared = type.sharedLevels();
    const uint32_t mesh_level = s.level[kMesh];
    if (mesh_states_.empty()) {
        s.mesh_records = shared.record_level[mesh_level];
        s.triangles = shared.levelTriangleCount(mesh_level);
        s.vertices = type.levelVertexCount(mesh_level);
        return;
    }
    // Incremental: the record level follows alpha continuously; a budget demotion (a level
    // coarser than the controller's own) caps it at that shared level's record count.
    MeshLodState& state = mesh_states_[slot];
    const MeshLod& lod = type.mesh();
    const uint32_t coarsest = shared.record_level[shared.levelCount() - 1];
    uint32_t target = static_cast<uint32_t>(std::lround(static_cast<double>(s.alpha[kMesh]) * coarsest));
    // ScreenError: the shared level's records are what its measured error covers.
    if (settings_.metric == LodMetric::ScreenError) target = shared.record_level[mesh_level];
    // Under a mesh budget the character is charged its level's shared count: never finer than that.
    if (mesh_budget_) target = std::max(target, shared.record_level[mesh_level]);
    target = std::min(target, lod.recordCount());
    if (s.view_dependent) {
        // The eye in model space (undo the yaw about +Y around the character's position), then in
        // the mesh's bind space through the root joint's current skinning matrix (bind -> model).
        const Vec3 d = frame_eye_ - s.position;
        const float c = std::cos(s.yaw), sn = std::sin(s.yaw);
        const Vec3 eye_model(c * d.x - sn * d.z, d.y, sn * d.x + c * d.z);
        const Mat4& root = palettes_[static_cast<size_t>(slot) * joint_count_];
        MeshLodView view;
        view.eye = Vec3(glm::inverse(root) * Vec4(eye_model, 1.0f));
        if (!isFinite(view.eye.x) || !isFinite(view.eye.y) || !isFinite(view.eye.z)) view.eye = eye_model;
        state.setViewDependent(lod.triangleCountAtLevel(target), view);
    } else {
        state.setLevel(target);
    }
    s.mesh_records = state.appliedCount();
    s.triangles = state.triangleCount();
    s.vertices = state.vertexCount();
}

}  // namespace mlod
