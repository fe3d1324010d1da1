#include "mlod/skeleton/removal_cost.hpp"

#include <algorithm>

#include <glm/gtc/matrix_inverse.hpp>

#include "mlod/core/pose.hpp"
#include "mlod/skeleton/rigid_fit.hpp"

namespace mlod {
void computeMovingJoints(const Asset& asset, const ErrorPoints& points, MemoryResource* scratch, uint8_t* out_moves) {
    const uint32_t nj = asset.skeleton.jointCount();
    Array<double> weight(nj, 0.0, scratch);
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
                          const RemovalOptions& options, MemoryResource* scratch, float* out_score) {
    const Skeleton& sk = asset.skeleton;
    const int32_t* parents = sk.parents.data();
    const uint32_t nj = sk.jointCount();
    MemoryResource* res = scratch;
    std::fill(out_score, out_score + nj, 0.0f);
    uint32_t candidates = 0;
    for (uint32_t j = 0; j < nj; ++j) candidates += removable[j] != 0;
    if (options.sequence) candidates = options.sequence_length;
    if (candidates == 0 || clip_count == 0 || points.count() == 0) return;

    // The points measured: an even stride of at most kGreedyPoints.
    const uint32_t stride = (points.count() + kGreedyPoints - 1) / kGreedyPoints;
    Array<uint32_t> subset(res);
    for (uint32_t p = 0; p < points.count(); p += stride) subset.push_back(p);
    Array<uint32_t> depth(nj, 0u, res);
    for (uint32_t j = 0; j < nj; ++j) depth[j] = parents[j] == kNoParent ? 0 : depth[parents[j]] + 1;
    uint64_t walk = nj;  // per sample: the pose, then every influence of every point walked to its root
    for (uint32_t p : subset)
        for (uint32_t s = 0; s < points.slots; ++s)
            if (points.weights[static_cast<size_t>(p) * kMaxInfluences + s] != 0.0f)
                walk += depth[points.joints[static_cast<size_t>(p) * kMaxInfluences + s]] + 1;

    // Sampled keys: the error sampling's, cut to the budget; one step when even 2 keys per clip
    // overflow it. A fitted hold walks the points twice per step (fit, then measure).
    const uint64_t passes = options.fit_hold ? 2 : 1;
    const bool greedy = options.sequence || static_cast<uint64_t>(candidates) * walk * 2 * clip_count * passes <= kGreedyBudget;
    const uint64_t per_clip =
        std::max<uint64_t>(2, kGreedyBudget / ((greedy ? candidates : 1) * walk * clip_count * passes));
    Array<uint32_t> sample_clip(res), sample_key(res);
    // Each sampled key stands for key_count / m keys of its clip, so over several clips the score
    // estimates the error summed over every key of every clip (a clip counts by its length, not by
    // how many of its keys the budget leaves). Relative to the first clip's: 1.0 exactly for one clip.
    Array<double> sample_weight(res);
    double weight_sum = 0.0;
    double first_per_key = 0.0;
    uint32_t keys[kMaxErrorKeysPerClip];
    const uint64_t influences = static_cast<uint64_t>(points.count()) * points.slots;
    for (uint32_t c = clip_first; c < clip_first + clip_count; ++c) {
        const uint32_t total = errorSampleKeys(asset.clips[c], 1, nj, influences, clip_count, keys);
        const uint32_t m = static_cast<uint32_t>(std::min<uint64_t>({total, per_clip, uint64_t{kGreedyKeysPerClip}}));
        const double per_key = m == 0 ? 0.0 : static_cast<double>(asset.clips[c].key_count) / m;
        if (first_per_key == 0.0) first_per_key = per_key;
        for (uint32_t i = 0; i < m; ++i) {  // evenly among the error keys
            sample_weight.push_back(per_key / first_per_key);
            weight_sum += sample_weight.back();
            sample_clip.push_back(c);
            sample_key.push_back(keys[m == 1 ? 0 : static_cast<uint64_t>(i) * (total - 1) / (m - 1)]);
        }
    }
    const uint32_t samples = static_cast<uint32_t>(sample_key.size());
    if (samples == 0) return;
    // Curve holds: the window of each sampled key (one clip), holdWindow's rule at a key.
    const uint32_t windows = options.fit_hold && clip_count == 1 && !options.sequence ? std::max(1u, options.windows) : 1u;
    Array<uint32_t> sample_window(samples, 0u, res);
    for (uint32_t s = 0; s < samples && windows > 1; ++s)
        sample_window[s] = static_cast<uint32_t>(static_cast<uint64_t>(sample_key[s]) * windows /
                                                 std::max(1u, asset.clips[sample_clip[s]].key_count));
    if (options.varies) std::fill(options.varies, options.varies + nj, uint8_t{0});

    // Full-detail locals and skinned subset points of every sample.
    const uint32_t np = static_cast<uint32_t>(subset.size());
    Array<glm::dmat4> local(static_cast<size_t>(samples) * nj, res);
    Array<glm::dvec3> target(static_cast<size_t>(samples) * np, res);
    Array<glm::dmat4> model(nj, res), palette(nj, res), held(static_cast<size_t>(windows) * nj, res), fitted(nj, res);
    for (size_t i = 0; i < held.size(); ++i) held[i] = glm::dmat4(held_local[i]);  // per window
    Array<Transform> fitted_trs(nj, res);
    // Curve candidates: per joint and window, the fit's sums, the held local and its matrix.
    const size_t curve_slots = windows > 1 ? static_cast<size_t>(windows) * nj : 0;
    Array<RigidFitSums> window_sums(curve_slots, res);
    Array<Transform> curve_trs(curve_slots, res);
    Array<glm::dmat4> curve(curve_slots, res);
    Array<uint8_t> has_curve(nj, 0, res);
    auto skin = [&](uint32_t p) {
        glm::dvec3 sum(0.0);
        const glm::dvec4 v(glm::dvec3(points.positions[p]), 1.0);
        for (uint32_t s = 0; s < points.slots; ++s) {
            const size_t slot = static_cast<size_t>(p) * kMaxInfluences + s;
            if (points.weights[slot] != 0.0f) sum += double(points.weights[slot]) * glm::dvec3(palette[points.joints[slot]] * v);
        }
        return sum;
    };
    {
        Array<Transform> locals(nj, res);
        for (uint32_t s = 0; s < samples; ++s) {
            const Clip& clip = asset.clips[sample_clip[s]];
            sampleClip(clip, nj, clip.keyTime(sample_key[s]), false, locals.data());
            glm::dmat4* l = local.data() + static_cast<size_t>(s) * nj;
            for (uint32_t j = 0; j < nj; ++j) {
                l[j] = glm::dmat4(toMatrix(locals[j]));
                model[j] = parents[j] == kNoParent ? l[j] : model[parents[j]] * l[j];
                palette[j] = model[j] * glm::dmat4(sk.inverse_bind[j]);
            }
            for (uint32_t i = 0; i < np; ++i) target[static_cast<size_t>(s) * np + i] = skin(subset[i]);
        }
    }
    Array<glm::dmat3> delta_a(nj, res), fit_a(nj, res), curve_a(nj, res);  // per candidate at this sample: E - I and E's translation
    Array<glm::dvec3> delta_b(nj, res), fit_b(nj, res), curve_b(nj, res), acc(nj, res);
    Array<glm::dmat4> to_joint(nj, res), to_parent(nj, res);  // fit pass: inverse model of j and of its parent
    Array<double> acc_w(nj, 0.0, res), added(nj, res), added_fit(nj, res), added_curve(nj, res), parent_scale2(nj, res);
    Array<RigidFitSums> sums(nj, res);
    Array<uint8_t> has_fit(nj, 0, res);
    Array<uint32_t> stamp(nj, 0u, res), touched(res);
    touched.reserve(nj);
    Array<uint8_t> removed(nj, 0, res);
    uint32_t visit = 0;
    uint32_t step = 0;
    auto active = [&](uint32_t j) {
        return options.sequence ? j == static_cast<uint32_t>(options.sequence[step]) : removable[j] && !removed[j];
    };
    auto reducedPose = [&](uint32_t s) {  // the S-reduced pose, removed joints at their (window's) held local
        const glm::dmat4* l = local.data() + static_cast<size_t>(s) * nj;
        const glm::dmat4* h = held.data() + static_cast<size_t>(sample_window[s]) * nj;
        for (uint32_t j = 0; j < nj; ++j) {
            model[j] = parents[j] == kNoParent ? (removed[j] ? h[j] : l[j])
                                               : model[parents[j]] * (removed[j] ? h[j] : l[j]);
            palette[j] = model[j] * glm::dmat4(sk.inverse_bind[j]);
        }
    };
    // Calls visit(j, now, goal, before) for every active joint above point i's influences,
    // with acc[j] / acc_w[j] the share of the point skinned through j's subtree.
    auto walkPoint = [&](uint32_t s, uint32_t i, auto&& visitJoint) {
        const uint32_t p = subset[i];
        const glm::dvec3 now = skin(p), goal = target[static_cast<size_t>(s) * np + i];
        const double before = glm::dot(now - goal, now - goal);
        // Each candidate above an influence moves that influence's share rigidly by its delta.
        ++visit;
        touched.clear();
        const glm::dvec4 v(glm::dvec3(points.positions[p]), 1.0);
        for (uint32_t sl = 0; sl < points.slots; ++sl) {
            const size_t slot = static_cast<size_t>(p) * kMaxInfluences + sl;
            const double w = points.weights[slot];
            if (w == 0.0) continue;
            const glm::dvec3 share = w * glm::dvec3(palette[points.joints[slot]] * v);
            for (int32_t j = points.joints[slot]; j != kNoParent; j = parents[j]) {
                if (stamp[j] != visit) {
                    stamp[j] = visit;
                    acc[j] = glm::dvec3(0.0);
                    acc_w[j] = 0.0;
                    touched.push_back(static_cast<uint32_t>(j));
                }
                acc[j] += share;
                acc_w[j] += w;
            }
        }
        for (uint32_t j : touched)
            if (active(j)) visitJoint(j, now, goal, before);
    };
    double total = 0.0, score = 0.0;
    const uint32_t steps = greedy ? candidates : 1;
    // One step's measurement for every active joint: added[j] (and the fitted hold where it
    // measures better: has_fit, fitted, fitted_trs), given `removed` and `held`.
    auto evaluate = [&]() {
        std::fill(has_fit.begin(), has_fit.end(), uint8_t{0});
        if (options.fit_hold) {
            // Fit pass: the held local that best carries j's share of every point (in j's frame)
            // onto where full detail puts it (in the parent's frame), weighted by the share's
            // squared weight times the parent's squared scale (exact for similarity parents; the
            // measuring pass below keeps the fit only where it measures better).
            std::fill(sums.begin(), sums.end(), RigidFitSums{});
            std::fill(window_sums.begin(), window_sums.end(), RigidFitSums{});
            for (uint32_t s = 0; s < samples; ++s) {
                reducedPose(s);
                for (uint32_t j = 0; j < nj; ++j) {
                    if (!active(j)) continue;
                    to_joint[j] = glm::affineInverse(model[j]);
                    to_parent[j] = glm::affineInverse(model[parents[j]]);
                    parent_scale2[j] = std::cbrt(glm::determinant(glm::dmat3(model[parents[j]])));
                    parent_scale2[j] *= parent_scale2[j];
                }
                for (uint32_t i = 0; i < np; ++i)
                    walkPoint(s, i, [&](uint32_t j, const glm::dvec3& now, const glm::dvec3& goal, double) {
                        const double w = acc_w[j];
                        const glm::dvec3 from = glm::dvec3(to_joint[j] * glm::dvec4(acc[j] / w, 1.0)) *
                                                glm::dvec3(held_trs[j].scale);
                        const glm::dvec3 to = glm::dvec3(to_parent[j] * glm::dvec4((goal - now + acc[j]) / w, 1.0));
                        sums[j].add(sample_weight[s] * w * w * parent_scale2[j], from, to);
                        if (windows > 1)
                            window_sums[static_cast<size_t>(j) * windows + sample_window[s]].add(
                                sample_weight[s] * w * w * parent_scale2[j], from, to);
                    });
            }
            for (uint32_t j = 0; j < nj; ++j) {
                glm::dquat r;
                glm::dvec3 t;
                if (!active(j) || !fitRigid(sums[j], r, t)) continue;
                Transform h = held_trs[j];
                h.rotation = glm::normalize(Quat(static_cast<float>(r.w), static_cast<float>(r.x),
                                                 static_cast<float>(r.y), static_cast<float>(r.z)));
                h.translation = Vec3(t);
                if (!isFinite(h)) continue;
                fitted_trs[j] = h;
                fitted[j] = glm::dmat4(toMatrix(h));
                has_fit[j] = 1;
            }
            // The step curve: each window fitted alone (a window without sampled keys, or a
            // degenerate fit, keeps the constant).
            std::fill(has_curve.begin(), has_curve.end(), uint8_t{0});
            for (uint32_t j = 0; j < nj && windows > 1; ++j) {
                if (!active(j)) continue;
                const Transform base = has_fit[j] ? fitted_trs[j] : held_trs[j];
                for (uint32_t w = 0; w < windows; ++w) {
                    const size_t i = static_cast<size_t>(j) * windows + w;
                    Transform h = base;
                    glm::dquat r;
                    glm::dvec3 t;
                    if (fitRigid(window_sums[i], r, t)) {
                        h.rotation = glm::normalize(Quat(static_cast<float>(r.w), static_cast<float>(r.x),
                                                         static_cast<float>(r.y), static_cast<float>(r.z)));
                        h.translation = Vec3(t);
                        if (!isFinite(h)) h = base;
                    }
                    curve_trs[i] = h;
                    curve[i] = glm::dmat4(toMatrix(h));
                }
                has_curve[j] = 1;
            }
        }
        std::fill(added.begin(), added.end(), 0.0);
        std::fill(added_fit.begin(), added_fit.end(), 0.0);
        std::fill(added_curve.begin(), added_curve.end(), 0.0);
        for (uint32_t s = 0; s < samples; ++s) {
            reducedPose(s);
            for (uint32_t j = 0; j < nj; ++j) {
                if (!active(j)) continue;
                // A candidate's own hold is still the same in every window.
                const glm::dmat4 e = model[parents[j]] * held[j] * glm::affineInverse(model[j]);
                delta_a[j] = glm::dmat3(e) - glm::dmat3(1.0);
                delta_b[j] = glm::dvec3(e[3]);
                if (!has_fit[j]) continue;
                const glm::dmat4 f = model[parents[j]] * fitted[j] * glm::affineInverse(model[j]);
                fit_a[j] = glm::dmat3(f) - glm::dmat3(1.0);
                fit_b[j] = glm::dvec3(f[3]);
            }
            for (uint32_t j = 0; j < nj && windows > 1; ++j) {
                if (!active(j) || !has_curve[j]) continue;
                const glm::dmat4 c =
                    model[parents[j]] * curve[static_cast<size_t>(j) * windows + sample_window[s]] * glm::affineInverse(model[j]);
                curve_a[j] = glm::dmat3(c) - glm::dmat3(1.0);
                curve_b[j] = glm::dvec3(c[3]);
            }
            for (uint32_t i = 0; i < np; ++i)
                walkPoint(s, i, [&](uint32_t j, const glm::dvec3& now, const glm::dvec3& goal, double before) {
                    const glm::dvec3 moved = now + delta_a[j] * acc[j] + acc_w[j] * delta_b[j];
                    added[j] += sample_weight[s] * (glm::dot(moved - goal, moved - goal) - before);
                    if (has_fit[j]) {
                        const glm::dvec3 fit = now + fit_a[j] * acc[j] + acc_w[j] * fit_b[j];
                        added_fit[j] += sample_weight[s] * (glm::dot(fit - goal, fit - goal) - before);
                    }
                    if (has_curve[j]) {  // measured whether or not the constant fit held
                        const glm::dvec3 stepped = now + curve_a[j] * acc[j] + acc_w[j] * curve_b[j];
                        added_curve[j] += sample_weight[s] * (glm::dot(stepped - goal, stepped - goal) - before);
                    }
                });
        }
        for (uint32_t j = 0; j < nj; ++j)  // the fitted hold where it measures better
            if (has_fit[j] && added_fit[j] < added[j]) added[j] = added_fit[j];
            else has_fit[j] = 0;
        for (uint32_t j = 0; j < nj; ++j)  // the curve where it measures better still
            if (has_curve[j] && added_curve[j] < added[j]) added[j] = added_curve[j];
            else has_curve[j] = 0;
    };
    for (; step < steps; ++step) {
        evaluate();
        auto hold = [&](uint32_t j) {  // every window's entry of j
            for (uint32_t w = 0; w < windows; ++w) {
                const size_t at = static_cast<size_t>(w) * nj + j;
                if (has_curve[j]) {
                    const size_t i = static_cast<size_t>(j) * windows + w;
                    held[at] = curve[i];
                    held_trs[at] = curve_trs[i];
                    held_local[at] = toMatrix(curve_trs[i]);
                } else if (has_fit[j]) {
                    held[at] = fitted[j];
                    held_trs[at] = fitted_trs[j];
                    held_local[at] = toMatrix(fitted_trs[j]);
                }
            }
            if (has_curve[j] && options.varies) options.varies[j] = 1;
        };
        if (!greedy) {  // every joint against full detail, alone
            for (uint32_t j = 0; j < nj; ++j)
                if (removable[j]) {
                    out_score[j] = static_cast<float>(std::max(added[j], 0.0) / weight_sum);
                    hold(j);
                }
            return;
        }
        uint32_t best = nj;
        if (options.sequence) best = static_cast<uint32_t>(options.sequence[step]);
        else
            for (uint32_t j = 0; j < nj; ++j)
                if (removable[j] && !removed[j] && (best == nj || added[j] < added[best])) best = j;
        removed[best] = 1;
        hold(best);
        total += added[best] / weight_sum;
        score = std::max(score, total);  // a removal that helps (counter-rotation) joins the previous level
        out_score[best] = static_cast<float>(score);
    }
}

}  // namespace mlod
