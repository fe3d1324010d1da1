#include "mlod/mesh/eligibility.hpp"

#include <vector>

namespace mlod {

void jointMeanWeights(const SkinnedMesh& mesh, uint32_t joint_count, float* out_eta) {
    std::vector<double> sum(joint_count, 0.0);
    std::vector<uint32_t> count(joint_count, 0);
    for (size_t s = 0; s < mesh.weights.size(); ++s) {
        const float w = mesh.weights[s];
        const uint16_t j = mesh.joints[s];
        if (w > 0.0f && j < joint_count) {
            sum[j] += w;
            ++count[j];
        }
    }
    for (uint32_t j = 0; j < joint_count; ++j)
        out_eta[j] = count[j] ? static_cast<float>(sum[j] / count[j]) : 0.0f;
}

void sourceEligibility(const SkinnedMesh& mesh, uint32_t joint_count, EligibilityRule rule, float tau,
                       uint8_t* out_eligible) {
    const uint32_t nv = mesh.vertexCount();
    if (rule == EligibilityRule::All) {
        for (uint32_t v = 0; v < nv; ++v) out_eligible[v] = 1;
        return;
    }
    std::vector<float> eta(joint_count);
    jointMeanWeights(mesh, joint_count, eta.data());
    for (uint32_t v = 0; v < nv; ++v) {
        const size_t base = static_cast<size_t>(v) * kMaxInfluences;
        if (rule == EligibilityRule::BlendZoneLock) {
            // Slot 0 holds the largest weight (influences are sorted).
            const uint16_t k1 = mesh.joints[base];
            out_eligible[v] = k1 < joint_count && mesh.weights[base] >= tau * eta[k1];
            continue;
        }
        bool eligible = true;
        for (uint32_t s = 0; s < kMaxInfluences; ++s) {
            const float w = mesh.weights[base + s];
            if (w > 0.0f && mesh.joints[base + s] < joint_count && !(w < tau * eta[mesh.joints[base + s]]))
                eligible = false;
        }
        out_eligible[v] = eligible;
    }
}

}  // namespace mlod
