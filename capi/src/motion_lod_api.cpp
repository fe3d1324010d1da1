// The motion LoD layer behind the C ABI: mlod_motion_lod wraps one clip's ClipMotionLod
// (the motion tree and its materialized levels); sampling goes straight to sampleMotion
// with the caller's uint32_t as the MotionCursor, so it never allocates.
#include <cstring>
#include <new>

#include "asset_handle.hpp"
#include "boundary.hpp"
#include "layer_common.hpp"
#include "mlod/motion/motion_level.hpp"
#include "mlod/motion/motion_level_error.hpp"
#include "mlod/motion/motion_sampler.hpp"

namespace mlod::capi {

constexpr uint32_t kMotionLodMagic = 0x4D4C4D4Fu;  // "MLMO"

}  // namespace mlod::capi

struct mlod_motion_lod {
    mlod_motion_lod(const mlod_asset* a, const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : asset(a), host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator), lod(&resource),
          errors(&resource) {}
    mlod_motion_lod(const mlod_motion_lod&) = delete;
    mlod_motion_lod& operator=(const mlod_motion_lod&) = delete;

    uint32_t magic = mlod::capi::kMotionLodMagic;
    const mlod_asset* asset;  // names the file in messages; must outlive this object
    uint32_t clip = 0;
    mlod_logger host_logger;
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::ClipMotionLod lod;
    mlod::MotionLevelErrors errors;  // per materialized level, measured at create
};

namespace mlod::capi {
namespace {

constexpr const char* kCreate = "mlod_motion_lod_create";

const mlod_motion_lod* liveLod(const mlod_motion_lod* l) noexcept {
    return l && l->magic == kMotionLodMagic ? l : nullptr;
}

template <class Body>
mlod_result lodCall(const mlod_motion_lod* lod, const char* function, Body&& body) noexcept {
    const mlod_motion_lod* l = liveLod(lod);
    if (!l) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(l->log, function, [&]() -> Result { return body(*l); });
}

uint32_t levelCount(const mlod_motion_lod& l) noexcept { return static_cast<uint32_t>(l.lod.levels.size()); }

Result checkLevel(const mlod_motion_lod& l, const char* function, uint32_t level) {
    if (level < levelCount(l)) return Result::Ok;
    return fail(l.log, Result::InvalidArgument, "%s: %s: motion level %u of clip '%s' is out of range (levels 0..%u)",
                function, l.asset->context(), level, l.asset->asset.clips[l.clip].name.c_str(), levelCount(l) - 1);
}

Result createLod(const mlod_asset& asset, const mlod_motion_lod_desc* in, mlod_motion_lod** out_lod,
                 const Logger& log) {
    mlod_motion_lod_desc desc;
    const Result read = readDesc(log, kCreate, "desc", in, sizeof(uint32_t), desc);
    if (!ok(read)) return read;
    const Asset& a = asset.asset;
    if (desc.clip_index >= a.clips.size())
        return fail(log, Result::NotFound, "%s: %s: clip %u does not exist (the asset has %zu)", kCreate,
                    asset.context(), desc.clip_index, a.clips.size());
    if (desc.cost > MLOD_MOTION_COST_DEVIATION)
        return fail(log, Result::InvalidArgument, "%s: %s: cost %u is not an MLOD_MOTION_COST_* value", kCreate,
                    asset.context(), desc.cost);
    if (!isFinite(desc.point_distance) || desc.point_distance < 0.0f)
        return fail(log, Result::InvalidArgument, "%s: %s: point_distance %g is not a distance (>= 0; 0 -> 1/50 of the bind extent)",
                    kCreate, asset.context(), static_cast<double>(desc.point_distance));
    Result failure = Result::Ok;
    HandleGuard<mlod_motion_lod> handle(
        newLayerHandle<mlod_motion_lod>(asset, desc.allocator, desc.logger, log, kCreate, "motion LoD", failure));
    if (!handle.get()) return failure;
    mlod_motion_lod& h = *handle.get();
    h.clip = desc.clip_index;
    MotionLodOptions options;
    options.tree.cost = static_cast<MergeCost>(desc.cost);
    if (desc.point_distance > 0.0f) options.tree.point_distance = desc.point_distance;
    if (desc.materialized_levels > 0) options.materialized_levels = desc.materialized_levels;
    Result r = buildClipMotionLod(a.skeleton, a.clips[desc.clip_index], options, h.log, h.lod);
    if (ok(r)) r = measureMotionLevelErrors(a, desc.clip_index, h.lod, RotationBlend::Slerp, h.log, h.errors);
    if (!ok(r)) return r;
    *out_lod = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_create(const mlod_asset* asset, const mlod_motion_lod_desc* desc,
                                                      uint32_t header_version, mlod_motion_lod** out_lod) {
    return createFromAsset(asset, desc, header_version, out_lod, kCreate,
                           MLOD_PREFIX_END(mlod_motion_lod_desc, clip_index),
                           [&](const mlod_asset& a, const Logger& log) { return createLod(a, desc, out_lod, log); });
}

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_destroy(mlod_motion_lod* lod) {
    return destroyHandle(lod, [](const mlod_motion_lod* h) { return liveLod(h) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_get_level_count(const mlod_motion_lod* lod, uint32_t* out_level_count) {
    constexpr const char* fn = "mlod_motion_lod_get_level_count";
    return lodCall(lod, fn, [&](const mlod_motion_lod& l) -> Result {
        if (!out_level_count) return fail(l.log, Result::InvalidArgument, "%s: out_level_count is NULL", fn);
        *out_level_count = levelCount(l);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_get_level_info(const mlod_motion_lod* lod, uint32_t level,
                                                              mlod_motion_level_info* out_info) {
    constexpr const char* fn = "mlod_motion_lod_get_level_info";
    return lodCall(lod, fn, [&](const mlod_motion_lod& l) -> Result {
        constexpr size_t kMinimal = MLOD_PREFIX_END(mlod_motion_level_info, key_count);
        if (!out_info) return fail(l.log, Result::InvalidArgument, "%s: out_info is NULL", fn);
        const Result size = checkStructSize<mlod_motion_level_info>(l.log, fn, "out_info", out_info->struct_size, kMinimal);
        if (!ok(size)) return size;
        const Result r = checkLevel(l, fn, level);
        if (!ok(r)) return r;
        const MotionKeys& keys = l.lod.levels[level];
        mlod_motion_level_info info{};
        info.key_count = keys.keyCount();
        info.tree_level = keys.level;
        info.max_error_m = l.errors.levels[level].max_m;
        info.rms_error_m = l.errors.levels[level].rms_m;
        return writeOutput(l.log, fn, "out_info", out_info, kMinimal, info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_level_for_alpha(const mlod_motion_lod* lod, float alpha,
                                                               uint32_t* out_level) {
    constexpr const char* fn = "mlod_motion_lod_level_for_alpha";
    return lodCall(lod, fn, [&](const mlod_motion_lod& l) -> Result {
        if (!out_level) return fail(l.log, Result::InvalidArgument, "%s: out_level is NULL", fn);
        if (alpha != alpha)
            return fail(l.log, Result::InvalidArgument, "%s: %s: alpha is NaN (a detail fraction in [0, 1])", fn,
                        l.asset->context());
        *out_level = materializedLevelForAlpha(l.lod, alpha);
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_motion_lod_sample(const mlod_motion_lod* lod, uint32_t level, float time,
                                                      uint32_t flags, uint32_t* inout_cursor, float* out_trs,
                                                      uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_motion_lod_sample";
    return lodCall(lod, fn, [&](const mlod_motion_lod& l) -> Result {
        Result r = checkLevel(l, fn, level);
        if (!ok(r)) return r;
        bool loop = true, nlerp = false;
        if (!parseSampleFlags(flags, true, l.log, fn, loop, nlerp)) return Result::InvalidArgument;
        const MotionKeys& keys = l.lod.levels[level];
        if (!out_trs) return fail(l.log, Result::InvalidArgument, "%s: out_trs is NULL", fn);
        if (joint_capacity < keys.joint_count)
            return fail(l.log, Result::InvalidArgument, "%s: %s: joint_capacity is %u but the skeleton has %u joints",
                        fn, l.asset->context(), joint_capacity, keys.joint_count);
        MotionSampleOptions options;
        options.loop = loop;
        options.rotation = nlerp ? RotationBlend::Nlerp : RotationBlend::Slerp;
        MotionCursor cursor;
        if (inout_cursor) cursor.segment = *inout_cursor;
        // The caller's floats are the Transforms, laid out as the ABI's 10 floats (t xyz,
        // r xyzw, s xyz): sampling writes them in place, with no scratch to allocate.
        static_assert(sizeof(Transform) == 10 * sizeof(float) && alignof(Transform) <= alignof(float),
                      "Transform is 10 packed floats, as mlod.h lays it out");
        if (!isFinite(time))  // checked before the caller's memory becomes Transforms: it stays untouched
            return fail(l.log, Result::InvalidArgument, "%s: %s: time %g is not a finite number", fn,
                        l.asset->context(), static_cast<double>(time));
        Transform* pose = reinterpret_cast<Transform*>(out_trs);
        for (uint32_t j = 0; j < keys.joint_count; ++j) new (pose + j) Transform;
        r = sampleMotion(keys, time, options, inout_cursor ? &cursor : nullptr, pose, keys.joint_count, l.log);
        if (!ok(r)) return r;
        if (inout_cursor) *inout_cursor = cursor.segment;
        return Result::Ok;
    });
}

}  // extern "C"
