// Update-rate LoD (beyond the paper): a far character re-samples its motion only every
// k frames and blends the two most recent samples in between. k comes from the motion
// layer's alpha: k(alpha) = 1 + alpha * (max_interval_frames - 1), a real number of
// frames, continuous and monotone (alpha = 0 samples every frame, exactly as
// sampleMotion). The next sample is taken ahead (at the time the blend will reach it),
// so the blend interpolates and never extrapolates.
#pragma once
#include <cstdint>

#include "mlod/motion/motion_sampler.hpp"

namespace mlod {

struct UpdateRateOptions {
    float max_interval_frames = 8.0f;  // k at alpha = 1 (values below 1 are taken as 1)
    // How the two cached poses blend; nlerp is enough between poses a few frames apart.
    RotationBlend blend = RotationBlend::Nlerp;
};

// k(alpha) in frames; alpha clamps to [0, 1], NaN reads as 0.
float updateIntervalFrames(float alpha, const UpdateRateOptions& options) noexcept;

// Per character, with 2 x joint_count transforms of caller memory for the cached poses.
struct UpdateRateState {
    float time_a = 0.0f;  // playback time of the older cached pose
    float time_b = 0.0f;  // and of the newer one (ahead of the current time)
    uint32_t newer = 0;   // which half of the pose buffer holds the newer pose
    uint32_t valid = 0;   // 0: nothing cached (the next call samples both)
    MotionCursor cursor;
};

// Poses the character at playback time `time` (seconds, increasing from frame to frame;
// a jump backwards or far ahead re-samples both poses) with frame step `frame_dt`.
// `pose_cache` holds 2 * joint_count transforms kept between calls. InvalidArgument
// (logged) for a NaN or infinite time, a frame_dt that is not positive and finite, or
// outputs that are too short. Allocation: none.
Result sampleUpdateRate(const MotionKeys& keys, float time, float frame_dt, float alpha,
                        const UpdateRateOptions& options, const MotionSampleOptions& sample_options,
                        UpdateRateState& state, Transform* pose_cache, uint32_t cache_count, Transform* out,
                        uint32_t out_count, const Logger& log) noexcept;

}  // namespace mlod
