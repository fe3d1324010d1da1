// Caps on what one input may hold. The importers check each before the memory it implies
// is allocated; validateAsset checks them again on the finished asset (host data too).
// Past one: Result::LimitExceeded, logged with the value, the limit and the field to raise.
// The defaults (docs/reliability.md) admit any character a game would ship; lower them to
// bound what an untrusted file may cost.
#pragma once
#include <cstdint>

#include "mlod/core/log.hpp"

namespace mlod {

struct InputLimits {
    uint64_t max_file_bytes = uint64_t(1) << 31;  // 2 GiB (tinygltf reads 32-bit lengths)
    uint32_t max_joints = 65535;                  // joint indices are 16-bit in the skinned mesh
    uint32_t max_chain_depth = 65535;             // joints on the longest root-to-leaf path
    uint32_t max_vertices = 1u << 24;
    uint32_t max_triangles = 1u << 24;
    uint32_t max_clip_keys = 1u << 20;            // keys of one clip (9.7 h at 30 Hz)
    float max_clip_seconds = 3600.0f;             // one clip's duration (and its last key time)
    float max_sample_rate = 10000.0f;             // keys per second
};

// `value` past `limit`: logs "<context>: <value> <what>, more than the limit of <limit>
// (limits.<field>)" and returns LimitExceeded; Ok otherwise.
Result checkLimit(const Logger& log, const char* context, const char* what, double value, double limit,
                  const char* field) noexcept;

// Joints on the longest root-to-leaf path of a topologically ordered parent array
// (parents[j] < j, -1 for roots); 0 for no joint.
uint32_t chainDepth(const int32_t* parents, uint32_t joint_count);

}  // namespace mlod
