// A parsed BVH file before conversion: the joints with their channels (End Sites are not
// joints; only counted) and the motion values, frame-major in channel order.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "mlod/core/log.hpp"
#include "mlod/core/math.hpp"
#include "mlod/core/model.hpp"
#include "mlod/io/import.hpp"

namespace mlod::bvh {

class TextCursor;

enum class Channel : uint8_t { XPosition, YPosition, ZPosition, XRotation, YRotation, ZRotation };

constexpr uint32_t kMaxJoints = 65535;  // joint indices are 16 bits in the skinned mesh

struct Joint {
    std::string name;
    int32_t parent = -1;
    Vec3 offset{0.0f};
    uint32_t channel_count = 0;   // 3 (rotations) or 6 (positions and rotations)
    Channel channels[6] = {};     // in file order: rotations compose in this order
    uint32_t first_value = 0;     // index of the joint's first value within a frame
};

struct Document {
    std::vector<Joint> joints;
    uint32_t end_sites = 0;
    uint32_t values_per_frame = 0;
    uint32_t frame_count = 0;
    double frame_time = 0.0;
    std::vector<float> values;  // frame_count * values_per_frame, degrees and file units
};

// HIERARCHY up to and including the MOTION keyword. Iterative (no recursion), so any depth is safe.
Result parseHierarchy(TextCursor& text, Document& doc, const char* path, const Logger& log,
                      const InputLimits& limits);
// "Frames:", "Frame Time:" and one line of values per frame.
Result parseMotion(TextCursor& text, Document& doc, const char* path, const Logger& log, const InputLimits& limits);

// The whole import from bytes in memory (`path` only names them in messages): what importBvh
// does after reading the file, and what the fuzzer drives.
Result importText(const char* data, size_t size, const char* path, const ImportOptions& options, const Logger& log,
                  Asset& out);

}  // namespace mlod::bvh
