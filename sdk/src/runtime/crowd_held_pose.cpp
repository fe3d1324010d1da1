// What a held pose shows and when it must be re-posed (update-rate LoD, screen-error metric;
// docs/lod_control.md, "Held poses"). Frozen: the palette stays as posed, its drift bounded by
// the clip's drift profile. Extrapolated (PoseHold::Extrapolated): the palette moves on at the
// velocity of the last two posings, P(t) = P1 + (t - t1) (P1 - P0) / (t1 - t0); skinning is
// linear in the palette, so every skinned vertex is the linear extrapolation of its two posed
// positions, whose distance from the clip is bounded by the velocity-change profile
// (core/drift_profile.hpp). A held frame shows the frozen pose while its bound fits the
// allowance, else the extrapolated one (re-posed when neither fits). No allocation: the kept
// palette and the velocity live in hold_palettes_ from create.
#include <cmath>
#include <cstring>
#include <limits>

#include "mlod/runtime/crowd_context.hpp"

namespace mlod {

namespace {

// Two posings closer in clip time than this make no velocity: the palettes' float rounding
// (about 1e-7 of their size) would be magnified by (time held) / (their distance).
constexpr float kMinVelocitySpan = 1e-3f;
constexpr uint32_t kMotionLayer = static_cast<uint32_t>(LodLayer::Motion);

}  // namespace

bool CrowdContext::canExtrapolate(const Slot& s) const noexcept {
    return hold_palettes_ && s.has_velocity && !s.wrapped && !s.skinned.get();
}

CrowdContext::HoldBounds CrowdContext::holdBounds(const Slot& s, float frozen_enough) const noexcept {
    HoldBounds b;
    if (s.stale_time == 0.0f) return b;
    const CharacterType& type = typeOf(s);
    // The held pose is the clip at posed_time; the pose it stands for is the clip at time (no
    // wrap in between: a wrap re-poses). The profile bounds that, tighter than speed * time.
    b.frozen = type.driftBetween(s.posed_clip, s.posed_time, s.time);
    // A frozen pose within frozen_enough is shown as it is: the other bound is not needed.
    b.extrapolated = b.frozen > frozen_enough && canExtrapolate(s)
                         ? type.extrapolationDrift(s.posed_clip, s.posed_level[kMotionLayer], s.base_time, s.posed_time, s.time)
                         : std::numeric_limits<float>::infinity();
    return b;
}

float CrowdContext::heldDrift(const Slot& s) const noexcept {
    if (s.stale_time == 0.0f) return 0.0f;
    const CharacterType& type = typeOf(s);
    return s.extrapolated ? type.extrapolationDrift(s.posed_clip, s.posed_level[kMotionLayer], s.base_time, s.posed_time, s.time)
                          : type.driftBetween(s.posed_clip, s.posed_time, s.time);
}

bool CrowdContext::heldPoseExpired(const Slot& s, HoldBounds* out_bounds) const noexcept {
    if (s.stale_frames >= std::max(1u, std::min(options_.max_update_interval, 255u))) return true;
    if (s.wrapped || !((options_.lod_layers >> static_cast<uint32_t>(LodLayer::Motion)) & 1u)) return true;
    // The host skinned an extrapolated palette on the CPU and keeps that output: neither bound
    // covers it from here on.
    if (s.extrapolated && s.skinned.get()) return true;
    const HoldBounds b = holdBounds(s, s.stale_allowance);
    if (out_bounds) *out_bounds = b;
    return std::min(b.frozen, b.extrapolated) > s.stale_allowance;
}

// Hold storage per slot: `kept` (joint_count_ matrices), then `velocity`. Until a hold first
// extrapolates, kept is the palette of the posing before the last (P0) and the palette shown is
// the last posing's (P1); the first extrapolated frame turns kept into P1 and fills velocity.
// So a posing copies one palette at most, and a hold that never needs to move writes nothing.
void CrowdContext::keepPreviousPose(uint32_t slot, bool consistent) noexcept {
    Slot& s = slots_[slot];
    const float span = s.time - s.posed_time;
    // A character the host skins on the CPU holds frozen: no velocity needed.
    s.has_velocity = consistent && !s.skinned.get() && std::fabs(span) >= kMinVelocitySpan ? 1 : 0;
    if (s.has_velocity && !s.velocity_ready) {  // the shown palette is still the posed one
        const size_t n = static_cast<size_t>(typeOf(s).jointCount());
        std::memcpy(&hold_palettes_[static_cast<size_t>(slot) * 2 * joint_count_],
                    &palettes_[static_cast<size_t>(slot) * joint_count_], n * sizeof(Mat4));
    }  // else kept already holds the last posing's palette (an extrapolated hold kept it)
    s.base_time = s.posed_time;
    s.extrapolated = 0;
    s.velocity_ready = 0;
    s.skinned.set(false);
}

void CrowdContext::showHeldPose(uint32_t slot, const HoldBounds& b) noexcept {
    Slot& s = slots_[slot];
    const size_t n = static_cast<size_t>(typeOf(s).jointCount()) * 16;  // floats of the type's palette
    float* shown = reinterpret_cast<float*>(&palettes_[static_cast<size_t>(slot) * joint_count_]);
    float* kept = reinterpret_cast<float*>(&hold_palettes_[static_cast<size_t>(slot) * 2 * joint_count_]);
    float* velocity = kept + static_cast<size_t>(joint_count_) * 16;
    // The frozen pose while it is within the allowance (nothing to write); the extrapolated one
    // once only it is (not expired: one of the two fits).
    if (b.frozen <= s.stale_allowance || !(b.extrapolated < b.frozen)) {
        if (s.extrapolated) {  // back to the posed palette: it changed, so the host must fetch it
            std::memcpy(shown, kept, n * sizeof(float));
            s.restored = 1;
        }
        s.extrapolated = 0;
        return;
    }
    if (!s.velocity_ready) {  // shown is P1, kept P0: the velocity, then kept becomes P1
        const float inv = 1.0f / (s.posed_time - s.base_time);
        for (size_t i = 0; i < n; ++i) velocity[i] = (shown[i] - kept[i]) * inv;
        std::memcpy(kept, shown, n * sizeof(float));
        s.velocity_ready = 1;
    }
    // Clip time: a speed change between posings is no error. Moved on from the last shown frame
    // (two streams, not three); the rounding this accumulates over at most 255 frames is about
    // 1e-5 of the palette's size.
    if (s.extrapolated) {
        const float step = s.time - s.shown_time;
        for (size_t i = 0; i < n; ++i) shown[i] += velocity[i] * step;
    } else {
        const float held = s.time - s.posed_time;
        for (size_t i = 0; i < n; ++i) shown[i] = kept[i] + velocity[i] * held;
    }
    s.shown_time = s.time;
    s.extrapolated = 1;
}

}  // namespace mlod
