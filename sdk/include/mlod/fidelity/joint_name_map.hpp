// Poses a candidate on another skeleton (a file written by another tool: joints reordered,
// unused ones dropped or renamed) by the original's motion, matching joints by name.
#pragma once
#include <cstdint>

#include "mlod/core/model.hpp"
#include "mlod/fidelity/pose_space_error.hpp"

namespace mlod {

struct JointNameMap {
    Array<int32_t> original_joint;  // per candidate joint: the original joint whose motion it follows
    // Per candidate joint c following original joint o:
    //   inverse(bind_model_original[o]) * bind_model_candidate[c] * inverse_bind_candidate[c],
    // so palette[c] = original_model[o] * offset[c]: the candidate's joint moves rigidly with o
    // from the bind pose, and any bind change the other tool baked into its inverse binds
    // (gltfpack's dequantization) is kept.
    Array<Mat4> offset;
    uint32_t matched_by_name = 0;
    uint32_t matched_by_order = 0;     // all joints, by skin joint order (mapJoints: names that do not identify them)
    uint32_t matched_to_ancestor = 0;  // candidate joints without a namesake: frozen to their nearest matched ancestor
};

// Matches by name, a name counting only where it identifies its joint: given by the file
// (`*_named`, per joint, 1 where the file names it: Asset::source_joint_named; null: every name
// is the file's) and unique in its skeleton. Where some joint of either skeleton has no such
// name and both skeletons have the same hierarchy (joint count and parents), every joint is
// matched by skin joint order instead (tools keep it; an unnamed glTF node's "node<N>" label
// follows its index, which another tool renumbers). Otherwise a joint without an identifying
// name follows its nearest matched ancestor.
// NotFound when a candidate joint has neither a match nor a matched ancestor;
// InvalidArgument when either skeleton is inconsistent (array sizes, parent order).
Result mapJoints(const Skeleton& original, const uint8_t* original_named, const Skeleton& candidate,
                 const uint8_t* candidate_named, const Logger& log, JointNameMap& out);

// mapJoints with every name taken as the file's.
Result mapJointsByName(const Skeleton& original, const Skeleton& candidate, const Logger& log, JointNameMap& out);

// A palette source for Character::palette that reads `map` (which must outlive it).
PaletteSource paletteFromJointNameMap(const JointNameMap& map) noexcept;

}  // namespace mlod
