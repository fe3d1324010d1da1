#include "mlod/skeleton/removal_cost.hpp"

#include <algorithm>

#include <glm/gtc/matrix_inverse.hpp>

#include "mlod/core/pose.hpp"

namespace mlod {
namespace {

// Per joint, in its own bind space (u = invBind * v): sum w, sum w u, sum w u u^T.
struct BindMoments {
    double w = 0.0;
    glm::dvec3 m{0.0};
    glm::dmat3 s{0.0};
};

// Subtree moments at one key: of the reduced positions p and of their displacement d = p - p_full.
struct Moments {
    double w = 0.0;
    glm::dvec3 mp{0.0};  // sum w p
    glm::dmat3 spp{0.0}; // sum w p p^T
    glm::dvec3 md{0.0};  // sum w d
    glm::dmat3 spd{0.0}; // sum w p d^T

    void add(const Moments& o) noexcept {
        w += o.w;
        mp += o.mp;
        spp += o.spp;
        md += o.md;
        spd += o.spd;
    }
};

void bindMoments(const Asset& asset, const ErrorPoints& points, Array<BindMoments>& out) {
    for (uint32_t p = 0; p < points.count(); ++p)
        for (uint32_t s = 0; s < points.slots; ++s) {
            const size_t slot = static_cast<size_t>(p) * kMaxInfluences + s;
            const double w = points.weights[slot];
            if (w == 0.0) continue;
            const uint32_t j = points.joints[slot];
            const glm::dvec3 u(glm::dmat4(asset.skeleton.inverse_bind[j]) *
                               glm::dvec4(glm::dvec3(points.positions[p]), 1.0));
            BindMoments& mo = out[j];
            mo.w += w;
            mo.m += w * u;
            mo.s += w * glm::outerProduct(u, u);
        }
}

}  // namespace

void computeMovingJoints(const Asset& asset, const ErrorPoints& points, uint8_t* out_moves) {
    const uint32_t nj = asset.skeleton.jointCount();
    Array<double> weight(nj, 0.0, asset.resource);
    for (uint32_t p = 0; p < points.count(); ++p)
        for (uint32_t s = 0; s < points.slots; ++s) {
            const size_t slot = static_cast<size_t>(p) * kMaxInfluences + s;
            weight[points.joints[slot]] += points.weights[slot];
        }
    for (uint32_t j = nj; j-- > 0;)  // children come after their parents
        if (asset.skeleton.parents[j] != kNoParent) weight[asset.skeleton.parents[j]] += weight[j];
    for (uint32_t j = 0; j < nj; ++j) out_moves[j] = weight[j] > 0.0 ? 1 : 0;
}

void computeRemovalScores(const Asset& asset, const ErrorPoints& points, const HeldPose& held,
                          const uint8_t* removable, uint32_t clip_first, uint32_t clip_count, float* out_score) {
    const Skeleton& sk = asset.skeleton;
    const int32_t* parents = sk.parents.data();
    const uint32_t nj = sk.jointCount();
    MemoryResource* res = asset.resource;
    std::fill(out_score, out_score + nj, 0.0f);
    uint32_t candidates = 0;
    for (uint32_t j = 0; j < nj; ++j) candidates += removable[j] != 0;
    if (candidates == 0 || clip_count == 0) return;

    // Sampled keys: the error sampling's, cut to the greedy budget; one step when even 2 keys overflow it.
    const uint64_t influences = static_cast<uint64_t>(points.count()) * points.slots;
    const uint64_t per_key = static_cast<uint64_t>(candidates) * nj;
    const bool greedy = per_key * 2 * clip_count <= kGreedyBudget;
    Array<uint32_t> sample_clip(res), sample_key(res);
    uint32_t keys[kMaxErrorKeysPerClip];
    for (uint32_t c = clip_first; c < clip_first + clip_count; ++c) {
        const uint32_t total = errorSampleKeys(asset.clips[c], 1, nj, influences, clip_count, keys);
        uint32_t m = total;
        if (greedy) m = static_cast<uint32_t>(std::min<uint64_t>(m, kGreedyBudget / (per_key * clip_count)));
        for (uint32_t i = 0; i < m; ++i) {  // evenly among the error keys
            sample_clip.push_back(c);
            sample_key.push_back(keys[m == 1 ? 0 : static_cast<uint64_t>(i) * (total - 1) / (m - 1)]);
        }
    }
    const uint32_t samples = static_cast<uint32_t>(sample_key.size());
    if (samples == 0) return;

    Array<BindMoments> bind(nj, res);
    bindMoments(asset, points, bind);
    // Full-detail locals and model matrices of every sample.
    Array<glm::dmat4> local(static_cast<size_t>(samples) * nj, res), full(static_cast<size_t>(samples) * nj, res);
    {
        Array<Transform> locals(nj, res);
        for (uint32_t s = 0; s < samples; ++s) {
            const Clip& clip = asset.clips[sample_clip[s]];
            sampleClip(clip, nj, clip.keyTime(sample_key[s]), false, locals.data());
            glm::dmat4* l = local.data() + static_cast<size_t>(s) * nj;
            glm::dmat4* f = full.data() + static_cast<size_t>(s) * nj;
            for (uint32_t j = 0; j < nj; ++j) {
                l[j] = glm::dmat4(toMatrix(locals[j]));
                f[j] = parents[j] == kNoParent ? l[j] : f[parents[j]] * l[j];
            }
        }
    }
    Array<glm::dmat4> held_matrix(nj, res), model(nj, res);
    for (uint32_t j = 0; j < nj; ++j) held_matrix[j] = glm::dmat4(held.matrix[j]);
    Array<Moments> sub(nj, res);
    Array<double> added(nj, res);
    Array<uint8_t> removed(nj, 0, res);
    double total = 0.0, score = 0.0;
    const uint32_t steps = greedy ? candidates : 1;
    for (uint32_t step = 0; step < steps; ++step) {
        std::fill(added.begin(), added.end(), 0.0);
        for (uint32_t s = 0; s < samples; ++s) {
            const glm::dmat4* l = local.data() + static_cast<size_t>(s) * nj;
            const glm::dmat4* f = full.data() + static_cast<size_t>(s) * nj;
            for (uint32_t j = 0; j < nj; ++j) {  // the S-reduced pose, removed joints at their held local
                const glm::dmat4& lj = removed[j] ? held_matrix[j] : l[j];
                model[j] = parents[j] == kNoParent ? lj : model[parents[j]] * lj;
                // Moments of the points on j: p = L u + t, d = Ld u + td with (Ld, td) = model - full.
                const BindMoments& b = bind[j];
                const glm::dmat3 lp(model[j]), ld = lp - glm::dmat3(f[j]);
                const glm::dvec3 tp(model[j][3]), td = tp - glm::dvec3(f[j][3]);
                const glm::dvec3 lpm = lp * b.m, ldm = ld * b.m;
                Moments& o = sub[j];
                o.w = b.w;
                o.mp = lpm + b.w * tp;
                o.md = ldm + b.w * td;
                o.spp = lp * b.s * glm::transpose(lp) + glm::outerProduct(lpm, tp) + glm::outerProduct(tp, lpm) +
                        b.w * glm::outerProduct(tp, tp);
                o.spd = lp * b.s * glm::transpose(ld) + glm::outerProduct(lpm, td) + glm::outerProduct(tp, ldm) +
                        b.w * glm::outerProduct(tp, td);
            }
            for (uint32_t j = nj; j-- > 0;)
                if (parents[j] != kNoParent) sub[parents[j]].add(sub[j]);
            for (uint32_t j = 0; j < nj; ++j) {
                if (!removable[j] || removed[j] || sub[j].w == 0.0) continue;
                // E = M_p H_j M_j^-1; x = A p + b with A = E - I: the added error is
                // sum w (|x + d|^2 - |d|^2) = sum w |x|^2 + 2 sum w x.d.
                const glm::dmat4 e = model[parents[j]] * held_matrix[j] * glm::affineInverse(model[j]);
                const glm::dmat3 a = glm::dmat3(e) - glm::dmat3(1.0);
                const glm::dvec3 b(e[3]);
                const Moments& o = sub[j];
                const glm::dmat3 asa = a * o.spp * glm::transpose(a);
                const glm::dmat3 apd = a * o.spd;
                const double xx = asa[0][0] + asa[1][1] + asa[2][2] + 2.0 * glm::dot(b, a * o.mp) + o.w * glm::dot(b, b);
                const double xd = apd[0][0] + apd[1][1] + apd[2][2] + glm::dot(b, o.md);
                added[j] += xx + 2.0 * xd;
            }
        }
        if (!greedy) {  // every joint against full detail, alone
            for (uint32_t j = 0; j < nj; ++j)
                if (removable[j]) out_score[j] = static_cast<float>(std::max(added[j], 0.0) / samples);
            return;
        }
        uint32_t best = nj;
        for (uint32_t j = 0; j < nj; ++j)
            if (removable[j] && !removed[j] && (best == nj || added[j] < added[best])) best = j;
        removed[best] = 1;
        total += added[best] / samples;
        score = std::max(score, total);  // a removal that helps (counter-rotation) joins the previous level
        out_score[best] = static_cast<float>(score);
    }
}

}  // namespace mlod
