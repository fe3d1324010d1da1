#include "scene.hpp"

#include <cmath>

bool spawnCrowd(Crowd& crowd, const std::vector<CharacterType>& types, const CrowdLayout& layout,
                const Camera& camera, std::string& error) {
    const V3 forward = normalize(v3(camera.target.x - camera.eye.x, 0, camera.target.z - camera.eye.z));
    const V3 right = v3(forward.z, 0, -forward.x);
    const float half_h = std::atan(std::tan(camera.vertical_fov * 0.5f) * float(camera.width) / float(camera.height));
    for (uint32_t i = 0; i < layout.characters; ++i) {
        // Distances from near to far, a few close ones and most of them far (where a crowd's
        // characters are); bearings from a golden-ratio sequence fill the view's width.
        const float u = layout.characters > 1 ? float(i) / float(layout.characters - 1) : 0.0f;
        const float d = layout.near_distance + (layout.far_distance - layout.near_distance) * std::pow(u, 0.85f);
        const float g = std::fmod(0.5f + 0.61803398875f * float(i), 1.0f);
        // Near characters stand toward the edges, so they frame the view rather than fill it.
        float bearing = (2.0f * g - 1.0f) * half_h * 0.9f;
        if (d < 8.0f) bearing = (bearing < 0 ? -1.0f : 1.0f) * half_h * (0.8f + 0.15f * g);
        const float horizontal = std::sqrt(std::max(d * d - camera.eye.y * camera.eye.y, 0.25f));
        const V3 dir = forward * std::cos(bearing) + right * std::sin(bearing);
        mlod_character_desc c;
        MLOD_INIT(&c);
        const uint32_t type = i % uint32_t(types.size());
        c.clip = types[type].clip;
        c.position[0] = camera.eye.x + dir.x * horizontal;
        c.position[2] = camera.eye.z + dir.z * horizontal;
        c.time = 0.37f * float(i);
        c.speed = 0.9f + 0.2f * g;
        // Face the camera, give or take 60 degrees (the characters' +Z is their front).
        c.yaw = std::atan2(-dir.x, -dir.z) + (g - 0.5f) * 2.0f;
        if (!crowd.spawn(type, c, error)) return false;
    }
    return true;
}

bool runFrames(Crowd& crowd, const Camera& camera, uint32_t frames, float dt, std::string& error) {
    for (uint32_t f = 0; f < frames; ++f) {
        mlod_frame_desc desc;
        MLOD_INIT(&desc);
        desc.eye[0] = camera.eye.x, desc.eye[1] = camera.eye.y, desc.eye[2] = camera.eye.z;
        desc.dt = dt;
        desc.vertical_fov = camera.vertical_fov;
        desc.viewport_height = float(camera.height);
        // The view direction and width: the controller bounds the pixel scale off the axis too
        // (up to 2.4x larger at a 16:9, 60-degree corner than on the axis).
        const V3 look = camera.target - camera.eye;
        const float length = std::sqrt(look.x * look.x + look.y * look.y + look.z * look.z);
        if (length > 0.0f) {  // eye on the target: no direction, the on-axis rule (fields stay 0)
            desc.forward[0] = look.x / length, desc.forward[1] = look.y / length, desc.forward[2] = look.z / length;
            desc.viewport_width = float(camera.width);
        }
        if (!crowd.frame(desc, error)) return false;
    }
    return true;
}
