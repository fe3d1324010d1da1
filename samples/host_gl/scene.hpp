// The crowd scene every picture and the CI check share: a camera, characters laid out in
// its view at distances from near to far (deterministic, no random numbers), and frames.
#pragma once
#include <string>
#include <vector>

#include "crowd.hpp"
#include "math3d.hpp"

struct Camera {
    V3 eye = v3(0, 1.6f, 0);
    V3 target = v3(0, 1.0f, 10);
    float vertical_fov = 1.0471976f;  // 60 degrees, the screen-error reference
    int width = 1280, height = 720;
    M4 viewProjection() const {
        return perspective(vertical_fov, float(width) / float(height), 0.1f, 500.0f) * lookAt(eye, target, v3(0, 1, 0));
    }
};

struct CrowdLayout {
    uint32_t characters = 300;
    float near_distance = 1.0f, far_distance = 200.0f;  // from the eye, metres
};

// Spawns layout.characters, cycling through the crowd's types, each in the camera's view,
// facing about the camera, playing its type's clip from a different time.
bool spawnCrowd(Crowd& crowd, const std::vector<CharacterType>& types, const CrowdLayout& layout,
                const Camera& camera, std::string& error);

// Runs `frames` frames of dt seconds with the camera's eye, fov and height.
bool runFrames(Crowd& crowd, const Camera& camera, uint32_t frames, float dt, std::string& error);
