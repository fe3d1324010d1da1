// The pose quadrics' lane kernels (sdk/src/mesh/pose_quadric_lanes.hpp): the AVX2 build of
// each loop gives the baseline's bits (the mesh LoD must not depend on the CPU), a lane
// skins exactly as mat4 * vec4 does, and a lane's plane quadric is the scalar one's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

#include "mesh/mesh_test_util.hpp"
#include "mesh/pose_quadric_lanes.hpp"
#include "mesh/pose_quadrics.hpp"
#include "mlod/mesh/bind_graph_mesh.hpp"

using namespace mlod;

namespace {

constexpr uint32_t L = kPoseLanes;

struct LaneInputs {
    std::vector<float> palettes, quadrics;
    std::vector<uint16_t> joints;
    std::vector<float> weights;
    std::vector<Vec3> points;
    std::vector<Mat4> matrices;  // per joint, per pose of block 0
};

// Random palettes (2 blocks, 5 joints), quadric blocks with wide magnitudes and points.
LaneInputs makeInputs(uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), e(-8.0f, 2.0f);
    LaneInputs in;
    const uint32_t joints = 5, blocks = 2;
    in.palettes.resize(static_cast<size_t>(joints) * blocks * 12 * L);
    in.matrices.resize(static_cast<size_t>(joints) * L);
    for (uint32_t j = 0; j < joints; ++j)
        for (uint32_t b = 0; b < blocks; ++b)
            for (uint32_t l = 0; l < L; ++l) {
                Mat4 m(1.0f);
                for (uint32_t c = 0; c < 4; ++c)
                    for (uint32_t r = 0; r < 3; ++r) m[c][r] = u(rng) * (c == 3 ? 3.0f : 1.0f);
                for (uint32_t r = 0; r < 3; ++r)
                    for (uint32_t c = 0; c < 4; ++c) in.palettes[((j * blocks + b) * 12 + r * 4 + c) * L + l] = m[c][r];
                if (b == 0) in.matrices[j * L + l] = m;
            }
    in.quadrics.resize(3 * 10 * L);
    for (float& q : in.quadrics) q = u(rng) * std::pow(10.0f, e(rng));
    for (uint32_t i = 0; i < 64; ++i) {
        in.points.push_back(Vec3(u(rng), u(rng), u(rng)) * 2.0f);
        float w[kMaxInfluences] = {};
        uint16_t jt[kMaxInfluences] = {};
        const uint32_t n = 1 + i % 4;
        float sum = 0.0f;
        for (uint32_t s = 0; s < n; ++s) {
            w[s] = 0.1f + 0.9f * std::fabs(u(rng));
            jt[s] = static_cast<uint16_t>((i + s * 3) % joints);
            sum += w[s];
        }
        for (uint32_t s = 0; s < n; ++s) w[s] /= sum;
        in.weights.insert(in.weights.end(), w, w + kMaxInfluences);
        in.joints.insert(in.joints.end(), jt, jt + kMaxInfluences);
    }
    return in;
}

}  // namespace

TEST_CASE("pose quadric lanes: a lane skins as mat4 * vec4 times the weight, summed over influences", "[mesh][quadric]") {
    const LaneInputs in = makeInputs(7);
    const PoseLaneKernels& k = poseLaneKernelsBaseline();
    const Vec3 center(0.25f, -0.5f, 0.125f);
    const float inv_scale = 0.75f;
    for (size_t i = 0; i < in.points.size(); ++i) {
        float out[3 * L];
        k.skin(in.palettes.data(), 2, 0, in.points[i], &in.joints[i * kMaxInfluences], &in.weights[i * kMaxInfluences],
               center, inv_scale, out);
        for (uint32_t l = 0; l < L; ++l) {
            Vec4 acc(0.0f);
            for (uint32_t s = 0; s < kMaxInfluences && in.weights[i * kMaxInfluences + s] > 0.0f; ++s)
                acc += (in.matrices[in.joints[i * kMaxInfluences + s] * L + l] * Vec4(in.points[i], 1.0f)) *
                       in.weights[i * kMaxInfluences + s];
            const Vec3 want = (Vec3(acc) - center) * inv_scale;
            CHECK(out[l] == want.x);
            CHECK(out[L + l] == want.y);
            CHECK(out[2 * L + l] == want.z);
        }
    }
}

TEST_CASE("pose quadric lanes: a lane's plane quadric is the scalar one of that pose's triangle", "[mesh][quadric]") {
    const PoseLaneKernels& k = poseLaneKernelsBaseline();
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    float v[3][3 * L];
    for (auto& corner : v)
        for (float& x : corner) x = u(rng);
    for (uint32_t c = 0; c < 3; ++c) v[c][L + 5] = v[c][5] = v[c][2 * L + 5] = 0.25f;  // lane 5: no area
    std::vector<float> d(3 * 10 * L, 0.0f);
    k.addPlanes(v[0], v[1], v[2], L, &d[0], &d[10 * L], &d[20 * L]);
    for (uint32_t l = 0; l < L; ++l) {
        const Vec3 q0(v[0][l], v[0][L + l], v[0][2 * L + l]), q1(v[1][l], v[1][L + l], v[1][2 * L + l]),
            q2(v[2][l], v[2][L + l], v[2][2 * L + l]);
        const Vec3 cr = glm::cross(q1 - q0, q2 - q0);
        const float len = glm::length(cr);
        if (!(len > 0.0f)) {
            for (uint32_t t = 0; t < 10; ++t) CHECK(d[t * L + l] == 0.0f);
            continue;
        }
        const Vec3 n = cr / len;
        const float dd = -glm::dot(n, q0), area = 0.5f * len;
        const float want[10] = {n.x * n.x, n.x * n.y, n.x * n.z, n.y * n.y, n.y * n.z,
                                n.z * n.z, n.x * dd,  n.y * dd,  n.z * dd,  dd * dd};
        for (uint32_t node = 0; node < 3; ++node)
            for (uint32_t t = 0; t < 10; ++t) CHECK(d[(node * 10 + t) * L + l] == area * want[t]);
    }
}

TEST_CASE("pose quadric lanes: the AVX2 kernels give the baseline's bits", "[mesh][quadric]") {
    const PoseLaneKernels* avx2 = poseLaneKernelsAvx2();
    if (!avx2) {
        WARN("no AVX2 kernels in this build or on this CPU: nothing to compare");
        return;
    }
    const PoseLaneKernels& base = poseLaneKernelsBaseline();
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        const LaneInputs in = makeInputs(seed);
        const Vec3 center(0.1f, 0.2f, -0.3f);
        for (size_t i = 0; i < in.points.size(); ++i)
            for (uint32_t b = 0; b < 2; ++b) {
                float va[3 * L], vb[3 * L];
                const uint16_t* j = &in.joints[i * kMaxInfluences];
                const float* w = &in.weights[i * kMaxInfluences];
                base.skin(in.palettes.data(), 2, b, in.points[i], j, w, center, 1.3f, va);
                avx2->skin(in.palettes.data(), 2, b, in.points[i], j, w, center, 1.3f, vb);
                REQUIRE(std::memcmp(va, vb, sizeof va) == 0);
                float ra[3 * L], rb[3 * L];
                base.skinReference(in.palettes.data(), 2, b, in.points[i], j, w, center, 1.3f, ra);
                avx2->skinReference(in.palettes.data(), 2, b, in.points[i], j, w, center, 1.3f, rb);
                REQUIRE(std::memcmp(ra, rb, sizeof ra) == 0);
                if (i >= 2) {  // a triangle of this point's and the two before's positions (some lanes masked)
                    float p0[3 * L], p1[3 * L];
                    base.skin(in.palettes.data(), 2, b, in.points[i - 1], j, w, center, 1.3f, p0);
                    base.skin(in.palettes.data(), 2, b, in.points[i - 2], j, w, center, 1.3f, p1);
                    std::vector<float> da(3 * 10 * L, 0.5f), db(3 * 10 * L, 0.5f);
                    const uint32_t valid = 1 + static_cast<uint32_t>(i % L);
                    base.addPlanes(va, p0, p1, valid, &da[0], &da[10 * L], &da[20 * L]);
                    avx2->addPlanes(va, p0, p1, valid, &db[0], &db[10 * L], &db[20 * L]);
                    REQUIRE(std::memcmp(da.data(), db.data(), da.size() * sizeof(float)) == 0);
                    for (uint32_t l = valid; l < L; ++l) CHECK(da[9 * L + l] == 0.5f);  // masked lanes add nothing
                }
                const float* q[3] = {&in.quadrics[0], &in.quadrics[10 * L], &in.quadrics[20 * L]};
                for (uint32_t n = 1; n <= 3; ++n) {
                    double ta[10 * L], tb[10 * L], ca[L], cb[L];
                    base.sum(q, n, ta);
                    avx2->sum(q, n, tb);
                    REQUIRE(std::memcmp(ta, tb, sizeof ta) == 0);
                    base.cost(ta, va, ca);
                    avx2->cost(ta, va, cb);
                    REQUIRE(std::memcmp(ca, cb, sizeof ca) == 0);
                    // The midpoint cost: cost() at the float midpoint, the same bits either way.
                    float mid[3 * L];
                    for (uint32_t k = 0; k < 3 * L; ++k) mid[k] = 0.5f * (va[k] + ra[k]);
                    double cm[L];
                    base.cost(ta, mid, cm);
                    base.costMidpoint(ta, va, ra, ca);
                    avx2->costMidpoint(ta, va, ra, cb);
                    REQUIRE(std::memcmp(ca, cm, sizeof ca) == 0);
                    REQUIRE(std::memcmp(cb, cm, sizeof cb) == 0);
                }
            }
    }
}

// PoseQuadrics::addPlane (the boundary planes) writes pose p into the lane init accumulated
// for it (pose 0 the bind terms, pose p >= 1 block (p - 1) / 8, lane (p - 1) % 8): the cost at
// a vertex grows by weight x its squared distance to the plane in that pose and no other.
TEST_CASE("pose quadrics: a plane added in one pose costs the vertex's distance in that pose only", "[mesh][quadric]") {
    Asset a;
    test::makeGrid(a, 2);  // the top row (y = +1) follows the bending child joint
    BindGraphMesh bgm;
    REQUIRE(ok(buildBindGraphMesh(a.mesh, "grid", Logger{}, bgm)));
    Array<Mat4> palettes;
    samplePosePalettes(a, 11, palettes);  // 12 poses: two blocks, the second partly padded
    PoseQuadrics base;
    base.init(a, bgm, palettes, bgm.weldedCount(), a.mesh.vertexCount());
    REQUIRE(base.poseCount() == 12);
    const uint32_t v = 8, node = bgm.welded_of_source[v];  // corner (1, 1)
    const Vec3& bind = a.mesh.positions[v];
    const uint16_t* joints = &a.mesh.joints[static_cast<size_t>(v) * kMaxInfluences];
    const float* weights = &a.mesh.weights[static_cast<size_t>(v) * kMaxInfluences];
    const double before = base.mergeCost(&node, 1, bind, joints, weights);
    std::vector<float> xs;
    for (uint32_t p = 0; p < base.poseCount(); ++p) {
        const Vec3 x = base.sourcePosition(v, bind, p);
        xs.push_back(x.x);
        PoseQuadrics q = base;
        q.addPlane(node, p, Vec3(1.0f, 0.0f, 0.0f), 0.0f, 2.0f);  // the plane x = 0, weight 2
        const double grown = q.mergeCost(&node, 1, bind, joints, weights) - before;
        INFO("pose " << p);
        CHECK(grown == Approx(2.0 * x.x * x.x).epsilon(1e-4).margin(1e-7));
    }
    // The poses put the corner at different x (else the check could not tell the lanes apart).
    std::sort(xs.begin(), xs.end());
    CHECK(std::unique(xs.begin(), xs.end()) - xs.begin() >= 6);
}
