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
    uint32_t matched_to_ancestor = 0;  // candidate joints without a namesake: frozen to their nearest matched ancestor
};

// NotFound when a candidate joint has neither a namesake nor a matched ancestor;
// InvalidArgument when either skeleton is inconsistent (array sizes, parent order).
Result mapJointsByName(const Skeleton& original, const Skeleton& candidate, const Logger& log, JointNameMap& out);

// A palette source for Character::palette that reads `map` (which must outlive it).
PaletteSource paletteFromJointNameMap(const JointNameMap& map) noexcept;

}  // namespace mlod
