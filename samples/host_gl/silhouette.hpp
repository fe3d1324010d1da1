// Screen-space error between two renders of the same crowd from the same camera: the share
// of pixels whose color differs, and the largest silhouette shift, per character, from id
// renders (color i + 1 = character i, 0 = background).
#pragma once
#include "image.hpp"

struct SilhouetteDiff {
    double differing_share = 0;       // shaded pixels differing by more than a small threshold
    double covered_share = 0;         // pixels covered by a character in the reference
    double max_shift = 0;             // pixels
};

// `shaded_*` are the two color renders, `ids_*` the id renders, all the same size.
SilhouetteDiff compareRenders(const Image& shaded_reference, const Image& shaded_test, const Image& ids_reference,
                              const Image& ids_test);

// A heat map of the per-pixel color difference (black: equal; dark red to yellow: larger).
Image differenceHeatMap(const Image& a, const Image& b);
