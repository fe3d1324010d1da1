// The off-axis error projection (screen_error.hpp, ErrorProjection; LodCamera::forward and
// viewport_width): the pixel scale it gives bounds an independent pinhole projection's
// magnification over the character's bounding sphere, the camera fields are validated, and a
// crowd uses it (finer levels toward the screen's corners).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "crowd_test_util.hpp"
#include "mlod/runtime/screen_error.hpp"

using namespace mlod;
using test::cesiumCrowd;

namespace {

LodCamera camera(const Vec3& forward, float width = 1920.0f, float height = 1080.0f) {
    LodCamera c;
    c.eye = Vec3(0.5f, 1.7f, -2.0f);
    c.vertical_fov = 1.0471976f;  // 60 degrees
    c.viewport_height = height;
    c.viewport_width = width;
    c.forward = forward;
    return c;
}

// The largest magnification (pixels per unit of displacement, any direction) of the pinhole
// camera over visible points of the sphere: at eye-space (x, y, z) it is f |q| / z^2 (the
// 2x3 Jacobian's largest singular value), f = H / (2 tan(fov / 2)). Sampled: the sphere's
// surface on a fine grid, and shells inside it. 0 when no sample is on screen.
double referenceMagnification(const LodCamera& c, const Vec3& centre, float radius) {
    const glm::dvec3 f = glm::normalize(glm::dvec3(c.forward));
    const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0.0, 1.0, 0.0)));
    const glm::dvec3 up = glm::cross(right, f);
    const double focal = c.viewport_height / (2.0 * std::tan(0.5 * c.vertical_fov));
    double best = 0.0;
    const int n = 64;
    for (const double shell : {1.0, 0.75, 0.5, 0.0})
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j < 2 * n; ++j) {
                const double theta = 3.141592653589793 * i / n, phi = 3.141592653589793 * j / n;
                const glm::dvec3 dir(std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi));
                const glm::dvec3 q = glm::dvec3(centre - c.eye) + shell * radius * dir;
                const double x = glm::dot(q, right), y = glm::dot(q, up), z = glm::dot(q, f);
                if (!(z > 0.0)) continue;
                if (std::fabs(focal * x / z) > 0.5 * c.viewport_width || std::fabs(focal * y / z) > 0.5 * c.viewport_height)
                    continue;  // off screen
                best = std::max(best, focal * glm::length(q) / (z * z));
            }
    return best;
}

// The camera's direction toward a screen point (u, v) in [-1, 1]^2 (corners at +-1).
Vec3 towardScreen(const LodCamera& c, float u, float v) {
    const Vec3 f = c.forward;
    const Vec3 right = glm::normalize(glm::cross(f, Vec3(0.0f, 1.0f, 0.0f)));
    const Vec3 up = glm::cross(right, f);
    const float t = std::tan(0.5f * c.vertical_fov), aspect = c.viewport_width / c.viewport_height;
    return glm::normalize(f + right * (u * t * aspect) + up * (v * t));
}

}  // namespace

TEST_CASE("the off-axis projection bounds the pinhole magnification over the bounding sphere", "[screen_error]") {
    const LodCamera c = camera(glm::normalize(Vec3(0.3f, -0.1f, 1.0f)));
    const ErrorProjection projection(c);
    const double focal = c.viewport_height / (2.0 * std::tan(0.5 * c.vertical_fov));
    double worst_ratio = 0.0, loosest_far = 0.0;
    const float screen[][2] = {{0.0f, 0.0f}, {0.5f, 0.2f}, {-0.9f, 0.6f}, {1.0f, 1.0f}, {-1.0f, -1.0f}, {1.05f, 0.0f}, {0.0f, -0.98f}};
    for (const auto& uv : screen)
        for (const float distance : {2.5f, 6.0f, 20.0f, 100.0f})
            for (const float bias : {0.0f, 1.0f}) {
                const float radius = 1.0f;
                const Vec3 centre = c.eye + towardScreen(c, uv[0], uv[1]) * distance;
                const float d = projection.distance(centre, radius, bias);
                // The reference sees the character where the bias puts it: 2^bias as far.
                const Vec3 seen = c.eye + (centre - c.eye) * std::exp2(bias);
                const double ref = referenceMagnification(c, seen, radius);
                INFO("screen (" << uv[0] << ", " << uv[1] << ") at " << distance << " m, bias " << bias << ": distance "
                                << d << ", reference magnification " << ref);
                if (d == 0.0f) continue;  // full detail: nothing to bound
                // One unit shows at most focal / d pixels: never less than the pinhole shows.
                const double bound = focal / d;
                CHECK(bound >= ref * (1.0 - 1e-4));
                worst_ratio = std::max(worst_ratio, ref / bound);
                if (distance >= 20.0f && ref > 0.0) loosest_far = std::max(loosest_far, bound / ref);
                CHECK(d <= errorDistance(glm::length(centre - c.eye), radius, bias) * 1.0001f);  // never looser than on axis
            }
    CHECK(worst_ratio > 0.9);       // tight somewhere
    CHECK(loosest_far < 1.35);      // and not far off where the sphere is small on screen
    // The corner of a 16:9, 60-degree view: about 1 / cos^2 = 2.39 times the on-axis scale.
    const Vec3 corner = c.eye + towardScreen(c, 1.0f, 1.0f) * 200.0f;
    const float ratio = errorDistance(200.0f, 1.0f, 0.0f) / projection.distance(corner, 1.0f, 0.0f);
    CHECK(ratio == Approx(2.39).epsilon(0.02));
    // On the axis, far: the on-axis scale within the sphere's own angular size.
    const Vec3 ahead = c.eye + c.forward * 200.0f;
    CHECK(projection.distance(ahead, 1.0f, 0.0f) == Approx(errorDistance(200.0f, 1.0f, 0.0f)).epsilon(1e-4));
}

TEST_CASE("the off-axis projection: no forward, behind the eye, off screen, at the eye's plane", "[screen_error]") {
    const LodCamera c = camera(Vec3(0.0f, 0.0f, 1.0f));
    const ErrorProjection projection(c);
    LodCamera none = c;
    none.forward = Vec3(0.0f);
    none.viewport_width = 0.0f;
    const ErrorProjection on_axis(none);
    const Vec3 p = c.eye + Vec3(13.0f, 2.0f, 30.0f);
    CHECK(on_axis.distance(p, 1.0f, 0.5f) == errorDistance(glm::length(p - c.eye), 1.0f, 0.5f));  // today's rule
    // Wholly behind the eye, or outside the corner's cone: nothing shows, the on-axis distance stays.
    const Vec3 behind = c.eye + Vec3(3.0f, 0.0f, -40.0f), beside = c.eye + Vec3(50.0f, 0.0f, 0.5f);
    CHECK(projection.distance(behind, 1.0f, 0.0f) == errorDistance(glm::length(behind - c.eye), 1.0f, 0.0f));
    CHECK(projection.distance(beside, 1.0f, 0.0f) == errorDistance(glm::length(beside - c.eye), 1.0f, 0.0f));
    // Around the eye: full detail. Reaching the eye's plane inside the view's cone: (l - r) cos^2
    // of the corner's angle, which bounds the pinhole's magnification over what is on screen.
    CHECK(projection.distance(c.eye + Vec3(0.2f, 0.0f, 0.3f), 1.0f, 0.0f) == 0.0f);
    const double focal = c.viewport_height / (2.0 * std::tan(0.5 * c.vertical_fov));
    const double cos2_corner = 1.0 / (1.0 + std::pow(std::tan(0.5 * c.vertical_fov), 2) *
                                                (1.0 + std::pow(c.viewport_width / c.viewport_height, 2)));
    uint32_t bounded = 0;
    for (const Vec3 offset : {Vec3(1.2f, 0.0f, 0.8f), Vec3(0.0f, 0.9f, 0.7f), Vec3(-1.5f, 0.4f, 0.2f), Vec3(0.3f, 0.2f, 0.95f)}) {
        const Vec3 centre = c.eye + offset;
        INFO("sphere at eye + (" << offset.x << ", " << offset.y << ", " << offset.z << ")");
        REQUIRE(offset.z - 1.0f <= 0.0f);  // reaches the eye's plane
        const float d = projection.distance(centre, 1.0f, 0.0f);
        CHECK(d == Approx((glm::length(offset) - 1.0) * cos2_corner).epsilon(1e-4));
        const double ref = referenceMagnification(c, centre, 1.0f);
        if (ref > 0.0) ++bounded;
        CHECK(focal / d >= ref * (1.0 - 1e-4));
    }
    CHECK(bounded >= 3);  // most of these spheres show on screen
}

TEST_CASE("the camera's forward and viewport width are validated together", "[screen_error]") {
    test::CapturedLog log;
    CHECK(validateLodCamera(camera(Vec3(0.0f, 0.0f, 1.0f)), LodMetric::ScreenError, log.logger()) == Result::Ok);
    CHECK(validateLodCamera(camera(Vec3(0.0f), 0.0f), LodMetric::ScreenError, log.logger()) == Result::Ok);  // neither
    CHECK(validateLodCamera(camera(glm::normalize(Vec3(1.0f, 2.0f, 3.0f))), LodMetric::ScreenError, log.logger()) ==
          Result::Ok);
    struct Bad {
        Vec3 forward;
        float width;
        const char* message;
    };
    const float nan = std::nanf(""), inf = INFINITY;
    const Bad bad[] = {{Vec3(0.0f, 0.0f, 0.5f), 1920.0f, "not a finite unit vector"},
                       {Vec3(0.0f, 0.0f, 1.01f), 1920.0f, "not a finite unit vector"},
                       {Vec3(nan, 0.0f, 1.0f), 1920.0f, "not a finite unit vector"},
                       {Vec3(inf, 0.0f, 0.0f), 1920.0f, "not a finite unit vector"},
                       {Vec3(0.0f), 1920.0f, "without a forward direction"},
                       {Vec3(0.0f, 0.0f, 1.0f), 0.0f, "viewport_width 0"},
                       {Vec3(0.0f, 0.0f, 1.0f), -5.0f, "viewport_width -5"},
                       {Vec3(0.0f, 0.0f, 1.0f), inf, "viewport_width inf"}};
    // Under every metric: each one's projected error (error_px) reads the view.
    for (LodMetric metric : {LodMetric::ScreenError, LodMetric::ScreenSize, LodMetric::Distance})
        for (const Bad& b : bad) {
            INFO(b.message << ", metric " << static_cast<int>(metric));
            log.entries.clear();
            CHECK(validateLodCamera(camera(b.forward, b.width), metric, log.logger()) == Result::InvalidArgument);
            INFO(log.joined());
            CHECK(log.contains(b.message));
        }
    // A crowd refuses such a frame and keeps its state.
    const auto& fx = cesiumCrowd();
    CrowdContextOptions o;
    o.max_characters = 1;
    CrowdContext ctx;
    REQUIRE(ctx.create(fx.crowd, o, log.logger()) == Result::Ok);
    CrowdFrame frame;
    frame.camera = camera(Vec3(0.0f, 0.0f, 0.0f), 1920.0f);
    frame.dt = 1.0f / 60.0f;
    CHECK(ctx.beginFrame(frame) == Result::InvalidArgument);
    // ... and so does a distance-metric crowd (its error_px would read a NaN forward).
    CrowdContextOptions d = o;
    d.metric = LodMetric::Distance;
    CrowdContext by_distance;
    REQUIRE(by_distance.create(fx.crowd, d, log.logger()) == Result::Ok);
    frame.camera = camera(Vec3(std::nanf(""), 0.0f, 1.0f), 1920.0f);
    CHECK(by_distance.beginFrame(frame) == Result::InvalidArgument);
}

TEST_CASE("a screen-error crowd that knows the view keeps the corners within the tolerance", "[screen_error]") {
    const auto& fx = cesiumCrowd();
    const LodCamera c = camera(Vec3(0.0f, 0.0f, 1.0f));
    const double focal = c.viewport_height / (2.0 * std::tan(0.5 * c.vertical_fov));
    const float tolerance = 1.0f;
    // Characters near the top-right corner, 20 to 200 m; what each one shows on screen, in pixels:
    // its error in scene units (error_px over the pixel scale the controller used) times the
    // pinhole camera's largest magnification over its bounding sphere (independent of mlod).
    auto shownPx = [&](const LodCamera& frame_camera) {
        CrowdContextOptions o;
        o.max_characters = 16;
        o.screen_error.pixel_tolerance = tolerance;
        CrowdContext ctx;
        REQUIRE(ctx.create(fx.crowd, o, Logger{}) == Result::Ok);
        std::vector<CharacterId> ids;
        std::vector<Vec3> where;
        std::vector<double> magnification;
        for (uint32_t i = 0; i < 16; ++i) {
            CharacterDesc d;
            d.position = c.eye + towardScreen(c, 0.97f, 0.95f) * (20.0f + 12.0f * static_cast<float>(i));
            d.time = 0.05f * static_cast<float>(i);
            CharacterId id = kNoCharacter;
            REQUIRE(ctx.spawn(d, &id) == Result::Ok);
            ids.push_back(id);
            where.push_back(d.position);
            magnification.push_back(referenceMagnification(c, d.position, 1.0f));
        }
        std::vector<unsigned char> scratch(ctx.scratchBytes());
        CrowdFrame frame;
        frame.camera = frame_camera;
        frame.dt = 1.0f / 60.0f;
        double worst = 0.0;
        const ErrorProjection projection(frame_camera);
        for (int f = 0; f < 6; ++f) {
            test::runFrame(ctx, frame, scratch);
            CHECK(ctx.stats().max_error_px <= tolerance * 1.0001f);  // what the controller believes
            for (size_t i = 0; i < ids.size(); ++i) {
                CharacterLod lod;
                REQUIRE(ctx.characterLod(ids[i], &lod) == Result::Ok);
                const double units = lod.error_px * projection.distance(where[i], 1.0f, 0.0f) / focal;
                worst = std::max(worst, units * magnification[i]);
            }
        }
        return worst;
    };
    LodCamera blind = c;
    blind.forward = Vec3(0.0f);
    blind.viewport_width = 0.0f;
    const double on_axis = shownPx(blind), off_axis = shownPx(c);
    INFO("worst shown error: on-axis scale " << on_axis << " px, off-axis " << off_axis << " px");
    CHECK(on_axis > 1.5 * tolerance);             // the on-axis scale underestimates the corner
    CHECK(off_axis <= tolerance * 1.0001);        // the off-axis bound holds there
    CHECK(off_axis > 0.5 * tolerance);            // and still uses the tolerance
}
