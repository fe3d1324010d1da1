// Measured error of one LoD level against full detail, shared by every layer (skeleton,
// mesh, motion): the skinned-vertex displacement in model-space metres, over the clip's
// keys (plus midpoints for motion), as max and RMS. Computed at build time and stored with
// the level, so the controller can turn a pixel tolerance into a level per layer.
#pragma once

namespace mlod {

struct LevelError {
    float max_m = 0.0f;  // largest displacement of any vertex at any sampled time
    float rms_m = 0.0f;  // root mean square over vertices and sampled times
};

}  // namespace mlod
