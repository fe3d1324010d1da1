// The crowd frame's order (docs/crowd.md, "Frame order"): begin_frame, then any number of
// update_range calls (any threads), then outputs. update_range before the first begin_frame
// and a second begin_frame with no update in between are refused with CallOrder and change
// nothing; outputs are defined at any time.
#include <catch2/catch.hpp>

#include <thread>
#include <vector>

#include "runtime/crowd_test_util.hpp"

using namespace mlod;

namespace {

CrowdFrame frameWith(float dt) {
    CrowdFrame f;
    f.camera.eye = Vec3(0.0f);
    f.dt = dt;
    return f;
}

struct OrderFixture {
    test::CapturedLog log;
    CrowdContext ctx;
    std::vector<unsigned char> scratch;
    CharacterId id = kNoCharacter;

    OrderFixture() {
        CrowdContextOptions o;
        o.max_characters = 8;
        REQUIRE(ctx.create(test::cesiumCrowd().crowd, o, log.logger()) == Result::Ok);
        scratch.resize(ctx.scratchBytes());
        CharacterDesc d;
        d.position = Vec3(3.0f, 0.0f, 0.0f);
        REQUIRE(ctx.spawn(d, &id) == Result::Ok);
    }
    Result update(uint32_t first = 0, uint32_t count = ~0u) {
        return ctx.updateRange(first, count == ~0u ? ctx.slotCount() - first : count, scratch.data(), scratch.size());
    }
    float time() const {
        CharacterDesc d;
        REQUIRE(ctx.character(id, &d) == Result::Ok);
        return d.time;
    }
};

}  // namespace

TEST_CASE("frame order: update_range before the first begin_frame is refused", "[control]") {
    OrderFixture f;
    // Outputs before any frame are defined: the bind pose.
    const Mat4* palette = nullptr;
    REQUIRE(f.ctx.palette(f.id, &palette) == Result::Ok);
    CHECK(palette[0] == Mat4(1.0f));
    CHECK(f.update() == Result::CallOrder);
    CHECK(f.log.contains("before any begin_frame"));
    // A refused begin_frame (bad dt) does not open a frame either.
    CHECK(f.ctx.beginFrame(frameWith(-1.0f)) == Result::InvalidArgument);
    CHECK(f.update() == Result::CallOrder);
    REQUIRE(f.ctx.beginFrame(frameWith(0.1f)) == Result::Ok);
    CHECK(f.update() == Result::Ok);
}

TEST_CASE("frame order: a second begin_frame with no update is refused and does not advance playback",
          "[control]") {
    OrderFixture f;
    REQUIRE(f.ctx.beginFrame(frameWith(0.25f)) == Result::Ok);
    const float after_one = f.time();
    CHECK(after_one == Approx(0.25f));
    CHECK(f.ctx.beginFrame(frameWith(0.25f)) == Result::CallOrder);
    CHECK(f.log.contains("begin_frame twice"));
    CHECK(f.time() == after_one);  // dt applied once, not twice
    // A failed update_range does not count as the frame's update.
    CHECK(f.ctx.updateRange(0, f.ctx.slotCount() + 1, f.scratch.data(), f.scratch.size()) == Result::InvalidArgument);
    CHECK(f.ctx.beginFrame(frameWith(0.25f)) == Result::CallOrder);
    REQUIRE(f.update() == Result::Ok);
    REQUIRE(f.update() == Result::Ok);  // several updates per frame (one per job) are the norm
    REQUIRE(f.ctx.beginFrame(frameWith(0.25f)) == Result::Ok);
    CHECK(f.time() == Approx(0.5f));
}

TEST_CASE("frame order: updates of one frame from two threads count as the frame's update", "[control][threads]") {
    OrderFixture f;
    std::vector<unsigned char> second(f.ctx.scratchBytes());
    for (int frame = 0; frame < 4; ++frame) {
        REQUIRE(f.ctx.beginFrame(frameWith(1.0f / 30.0f)) == Result::Ok);
        Result a = Result::Internal, b = Result::Internal;
        const uint32_t half = f.ctx.slotCount() / 2;
        std::thread t([&] { a = f.ctx.updateRange(0, half, f.scratch.data(), f.scratch.size()); });
        b = f.ctx.updateRange(half, f.ctx.slotCount() - half, second.data(), second.size());
        t.join();
        REQUIRE(a == Result::Ok);
        REQUIRE(b == Result::Ok);
    }
}
