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

// Largest eigenvector of a symmetric 4x4 matrix (cyclic Jacobi; ten sweeps reach float precision).
glm::dvec4 largestEigenvector(glm::dmat4 a) noexcept {
    glm::dmat4 v(1.0);
    for (int sweep = 0; sweep < 10; ++sweep)
        for (int p = 0; p < 3; ++p)
            for (int q = p + 1; q < 4; ++q) {
                if (std::fabs(a[p][q]) < 1e-300) continue;
                const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), sn = t * c;
                for (int k = 0; k < 4; ++k) {  // a = J^T a J, columns then rows
                    const double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - sn * akq;
                    a[k][q] = sn * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {
                    const double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - sn * aqk;
                    a[q][k] = sn * apk + c * aqk;
                }
                for (int k = 0; k < 4; ++k) {
                    const double vkp = v[p][k], vkq = v[q][k];  // v's columns are the eigenvectors
                    v[p][k] = c * vkp - sn * vkq;
                    v[q][k] = sn * vkp + c * vkq;
                }
            }
    int best = 0;
    for (int i = 1; i < 4; ++i)
        if (a[i][i] > a[best][best]) best = i;
    return v[best];
}

// Cross moments of one candidate over the samples, for its least-squares held local:
// y = M_j^-1 p (its subtree's points in its own frame), z = M_parent^-1 p_full (where they belong).
struct Fit {
    double w = 0.0;
    glm::dvec3 y{0.0}, z{0.0};
    glm::dmat3 zy{0.0};  // sum w z y^T
};

// The rigid-plus-held-scale local T(t) R D minimising sum w |T R D y - z|^2 (Horn's quaternion
// method); `current` (the clip mean) when the fit is degenerate.
Transform fitHeld(const Fit& f, const Transform& current) noexcept {
    if (!(f.w > 0.0)) return current;
    const glm::dvec3 d(current.scale);
    const glm::dvec3 yc = d * f.y / f.w, zc = f.z / f.w;
    // S = sum w (D y - yc)(z - zc)^T = D (zy^T) - w yc zc^T, entries S[a][b] = sum y_a z_b.
    glm::dmat3 s = glm::transpose(f.zy);  // sum w y z^T, glm [col][row]: s[b][a] = sum y_a z_b
    for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) s[b][a] = d[a] * s[b][a] - f.w * yc[a] * zc[b];
    auto S = [&](int a, int b) { return s[b][a]; };
    glm::dmat4 n;
    n[0][0] = S(0, 0) + S(1, 1) + S(2, 2);
    n[1][1] = S(0, 0) - S(1, 1) - S(2, 2);
    n[2][2] = -S(0, 0) + S(1, 1) - S(2, 2);
    n[3][3] = -S(0, 0) - S(1, 1) + S(2, 2);
    n[0][1] = n[1][0] = S(1, 2) - S(2, 1);
    n[0][2] = n[2][0] = S(2, 0) - S(0, 2);
    n[0][3] = n[3][0] = S(0, 1) - S(1, 0);
    n[1][2] = n[2][1] = S(0, 1) + S(1, 0);
    n[1][3] = n[3][1] = S(2, 0) + S(0, 2);
    n[2][3] = n[3][2] = S(1, 2) + S(2, 1);
    const glm::dvec4 e = largestEigenvector(n);  // (w, x, y, z)
    const double len = glm::length(e);
    if (!(len > 0.0) || !std::isfinite(len)) return current;
    glm::dquat q(e[0] / len, e[1] / len, e[2] / len, e[3] / len);
    Transform out = current;
    out.rotation = glm::normalize(Quat(static_cast<float>(q.w), static_cast<float>(q.x), static_cast<float>(q.y),
                                       static_cast<float>(q.z)));
    out.translation = Vec3(zc - glm::dmat3(glm::mat3_cast(glm::dquat(out.rotation))) * yc);
    if (!isFinite(out.rotation) || !isFinite(out.translation)) return current;
    return out;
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

void computeRemovalScores(const Asset& asset, const ErrorPoints& points, Transform* held_trs, Mat4* held_local,
                          const uint8_t* removable, uint32_t clip_first, uint32_t clip_count,
                          float* out_score) {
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
    for (uint32_t j = 0; j < nj; ++j) held_matrix[j] = glm::dmat4(held_local[j]);
    Array<Moments> sub(nj, res);
    Array<double> added(nj, res);
    Array<uint8_t> removed(nj, 0, res);
    double total = 0.0, score = 0.0;
    const uint32_t steps = greedy ? candidates : 1;
    Array<glm::dmat4> trial(nj, res);  // the held local each candidate would take
    Array<Transform> trial_trs(nj, res);
    Array<Fit> fit(nj, res);
    // The S-reduced pose of sample s (removed joints at their held local) and its subtree moments.
    auto poseSample = [&](uint32_t s) {
        const glm::dmat4* l = local.data() + static_cast<size_t>(s) * nj;
        const glm::dmat4* f = full.data() + static_cast<size_t>(s) * nj;
        for (uint32_t j = 0; j < nj; ++j) {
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
    };
    auto candidate = [&](uint32_t j) { return removable[j] && !removed[j] && sub[j].w > 0.0; };
    for (uint32_t step = 0; step < steps; ++step) {
        // Pass 1 (greedy): each candidate's least-squares held local given S.
        for (uint32_t j = 0; j < nj; ++j) {
            trial[j] = held_matrix[j];
            trial_trs[j] = held_trs[j];
        }
        if (greedy) {
            std::fill(fit.begin(), fit.end(), Fit{});
            for (uint32_t s = 0; s < samples; ++s) {
                poseSample(s);
                for (uint32_t j = 0; j < nj; ++j) {
                    if (!candidate(j)) continue;
                    const glm::dmat4 g = glm::affineInverse(model[j]), k = glm::affineInverse(model[parents[j]]);
                    const glm::dmat3 gl(g), kl(k);
                    const glm::dvec3 gt(g[3]), kt(k[3]);
                    const Moments& o = sub[j];
                    const glm::dvec3 target = o.mp - o.md, glm_mp = gl * o.mp;
                    Fit& fj = fit[j];
                    fj.w += o.w;
                    fj.y += glm_mp + o.w * gt;
                    fj.z += kl * target + o.w * kt;
                    fj.zy += kl * (o.spp - glm::transpose(o.spd)) * glm::transpose(gl) + glm::outerProduct(kl * target, gt) +
                             glm::outerProduct(kt, glm_mp) + o.w * glm::outerProduct(kt, gt);
                }
            }
            for (uint32_t j = 0; j < nj; ++j)
                if (fit[j].w > 0.0 && removable[j] && !removed[j]) {
                    trial_trs[j] = fitHeld(fit[j], held_trs[j]);
                    trial[j] = glm::dmat4(toMatrix(trial_trs[j]));
                }
        }
        // Pass 2: the error each candidate adds at its trial held local.
        std::fill(added.begin(), added.end(), 0.0);
        for (uint32_t s = 0; s < samples; ++s) {
            poseSample(s);
            for (uint32_t j = 0; j < nj; ++j) {
                if (!candidate(j)) continue;
                // E = M_p H_j M_j^-1; x = A p + b with A = E - I: the added error is
                // sum w (|x + d|^2 - |d|^2) = sum w |x|^2 + 2 sum w x.d.
                const glm::dmat4 e = model[parents[j]] * trial[j] * glm::affineInverse(model[j]);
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
        // The fitted local becomes the held one (its scale is the mean's, so `similar` stands).
        if (fit[best].w > 0.0) {
            held_matrix[best] = trial[best];
            held_trs[best] = trial_trs[best];
            held_local[best] = toMatrix(trial_trs[best]);
        }
        total += added[best] / samples;
        score = std::max(score, total);  // a removal that helps (counter-rotation) joins the previous level
        out_score[best] = static_cast<float>(score);
    }
}

}  // namespace mlod
