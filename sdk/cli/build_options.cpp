// Build options read from the command line, shared by the commands that build a layer or a
// character type (bake, cook): one reader per option, MeshLodOptions' and
// CharacterTypeOptions' own defaults for what is not given.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cli.hpp"

namespace mlod::cli {

bool parseMeshOptions(const Args& args, MeshLodOptions* out) {
    if (const std::string* cost = args.get("--cost")) {
        if (*cost == "compactness") out->cost = CollapseCost::Compactness;
        else if (*cost == "quadric") out->cost = CollapseCost::PoseQuadric;
        else {
            std::fprintf(stderr, "mlod: --cost '%s' is not compactness or quadric\n", cost->c_str());
            return false;
        }
    }
    // Compactness measures triangles: it orders the triangle step unless --step says otherwise.
    if (out->cost == CollapseCost::Compactness) out->step = CollapseStep::Triangle;
    if (const std::string* step = args.get("--step")) {
        if (*step == "edge") out->step = CollapseStep::Edge;
        else if (*step == "triangle") out->step = CollapseStep::Triangle;
        else {
            std::fprintf(stderr, "mlod: --step '%s' is not edge or triangle\n", step->c_str());
            return false;
        }
    }
    if (const std::string* rule = args.get("--eligibility")) {
        if (*rule == "literal") out->eligibility = EligibilityRule::PaperLiteral;
        else if (*rule == "blend") out->eligibility = EligibilityRule::BlendZoneLock;
        else if (*rule == "all") out->eligibility = EligibilityRule::All;
        else {
            std::fprintf(stderr, "mlod: --eligibility '%s' is not literal, blend or all\n", rule->c_str());
            return false;
        }
    }
    if (const std::string* tau = args.get("--tau")) {
        char* end = nullptr;
        const float t = std::strtof(tau->c_str(), &end);
        if (tau->empty() || *end != '\0' || !(t > 0.0f) || !std::isfinite(t)) {
            std::fprintf(stderr, "mlod: --tau '%s' is not a finite number > 0\n", tau->c_str());
            return false;
        }
        out->tau = t;
    }
    return true;
}

bool parseTypeOptions(const Args& args, CharacterTypeOptions* out) {
    if (!parseMeshOptions(args, &out->mesh)) return false;
    const char* names[3] = {"--skeleton-levels", "--mesh-levels", "--motion-levels"};
    uint32_t* fields[3] = {&out->skeleton_levels, &out->mesh_levels, &out->motion_levels};
    for (int i = 0; i < 3; ++i) {
        long v = static_cast<long>(*fields[i]);
        if (!optionInteger(args, names[i], 1, 255, v)) return false;
        *fields[i] = static_cast<uint32_t>(v);
    }
    return true;
}

}  // namespace mlod::cli
