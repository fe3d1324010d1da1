// What the strip pictures share: one character posed by a full-detail crowd, framed in
// panels side by side with a caption under each.
#pragma once
#include <string>
#include <vector>

#include "crowd.hpp"
#include "image.hpp"
#include "math3d.hpp"

// Model-space bounds of the vertex buffer skinned (on the CPU) with `palette`; vertices
// with no weight are skipped.
void skinnedBounds(const VertexArrays& vertices, const float* palette, V3& lo, V3& hi);

// A camera looking at the box from the front-left, framing it in a panel of aspect w / h.
M4 panelViewProjection(V3 lo, V3 hi, int width, int height);

// Panels side by side on a white strip with a title and one caption (one or two lines,
// '\n' separated) under each.
Image composeStrip(const std::vector<Image>& panels, const std::vector<std::string>& captions,
                   const std::string& title);

// A full-detail crowd of one character of `type` at the origin (yaw 0), run `frames` frames.
bool poseOneCharacter(const CharacterType& type, Crowd& crowd, uint32_t frames, std::string& error);

// Model-space joint positions from a palette: palette[j] * inverse(inverse_bind[j]), the
// translation (inverse_bind: the asset's, 16 floats per joint).
std::vector<V3> jointPositions(const float* palette, const std::vector<float>& inverse_bind, uint32_t joints);

// The asset's inverse bind matrices and parents.
bool readSkeleton(const mlod_asset* asset, std::vector<float>& inverse_bind, std::vector<int32_t>& parents,
                  std::string& error);

std::string fileName(const std::string& path);
