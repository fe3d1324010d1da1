// Screen-space error between two renders of the same crowd from the same camera: the share
// of pixels whose color differs, and each character's silhouette shift (its own silhouette,
// rendered alone, so occlusion by others does not count).
#pragma once
#include "image.hpp"

// The Hausdorff distance, in pixels, between two silhouettes of the same size (non-black
// pixels): the farthest pixel of either from the other; the box's diagonal when only one
// is empty, 0 when both are.
double silhouetteShift(const Image& a, const Image& b);

struct SilhouetteDiff {
    double differing_share = 0;  // shaded pixels differing by more than a small threshold
    double covered_share = 0;    // pixels covered by a character in the reference (id render)
};

// `shaded_*` are the two color renders, `ids_reference` the reference's id render.
SilhouetteDiff compareRenders(const Image& shaded_reference, const Image& shaded_test, const Image& ids_reference);

// A heat map of the per-pixel color difference (black: equal; dark red to yellow: larger).
Image differenceHeatMap(const Image& a, const Image& b);
