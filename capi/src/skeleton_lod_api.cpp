// The skeleton LoD layer behind the C ABI: mlod_skeleton_lod (one per asset, immutable)
// wraps SkeletonLod; mlod_reduced_skeleton (one per character) holds a ReducedSkeleton
// plus the pose scratch, all sized at creation so extraction and palettes never allocate.
#include <cstring>

#include "asset_handle.hpp"
#include "boundary.hpp"
#include "layer_common.hpp"
#include "mlod/skeleton/skeleton_lod.hpp"
#include "mlod/skeleton/skeleton_pose.hpp"

namespace mlod::capi {

static_assert(sizeof(Mat4) == 16 * sizeof(float), "palettes are copied as 16 floats per joint");
constexpr uint32_t kSkeletonLodMagic = 0x4D4C534Bu;      // "MLSK"
constexpr uint32_t kReducedSkeletonMagic = 0x4D4C5253u;  // "MLRS"

}  // namespace mlod::capi

struct mlod_skeleton_lod {
    mlod_skeleton_lod(const mlod_asset* a, const mlod_allocator& allocator, const mlod_logger& logger) noexcept
        : asset(a), host_logger(logger), log(mlod::capi::coreLogger(&host_logger)), resource(allocator), lod(&resource) {}
    mlod_skeleton_lod(const mlod_skeleton_lod&) = delete;
    mlod_skeleton_lod& operator=(const mlod_skeleton_lod&) = delete;

    uint32_t magic = mlod::capi::kSkeletonLodMagic;
    const mlod_asset* asset;  // read by palette evaluation; must outlive this object
    mlod_logger host_logger;
    mlod::Logger log;
    mlod::capi::HostMemoryResource resource;
    mlod::SkeletonLod lod;
};

struct mlod_reduced_skeleton {
    mlod_reduced_skeleton(const mlod_skeleton_lod* l, const mlod_allocator& allocator) noexcept
        : lod(l), resource(allocator), reduced(&resource), locals(&resource), model(&resource), palette(&resource) {}
    mlod_reduced_skeleton(const mlod_reduced_skeleton&) = delete;
    mlod_reduced_skeleton& operator=(const mlod_reduced_skeleton&) = delete;

    uint32_t magic = mlod::capi::kReducedSkeletonMagic;
    const mlod_skeleton_lod* lod;
    mlod::capi::HostMemoryResource resource;
    mlod::ReducedSkeleton reduced;
    int32_t clip = 0;                      // of the last extraction (a Curve hold re-extracts per window)
    uint32_t window = 0;                   // the hold window `reduced` holds
    mlod::Array<mlod::Transform> locals;  // per original joint
    mlod::Array<mlod::Mat4> model;        // per kept joint (sized for all)
    mlod::Array<mlod::Mat4> palette;      // per original joint (the caller's floats may be unaligned)
};

namespace mlod::capi {
namespace {

const mlod_skeleton_lod* liveLod(const mlod_skeleton_lod* l) noexcept {
    return l && l->magic == kSkeletonLodMagic ? l : nullptr;
}
mlod_reduced_skeleton* liveReduced(mlod_reduced_skeleton* r) noexcept {
    return r && r->magic == kReducedSkeletonMagic && liveLod(r->lod) ? r : nullptr;
}
const mlod_reduced_skeleton* liveReduced(const mlod_reduced_skeleton* r) noexcept {
    return liveReduced(const_cast<mlod_reduced_skeleton*>(r));
}

const char* context(const mlod_skeleton_lod& l) noexcept { return l.asset->context(); }
uint32_t jointCount(const mlod_skeleton_lod& l) noexcept { return l.lod.graph().jointCount(); }

// NotFound (logged) unless `clip` is MLOD_ALL_CLIPS or a clip of the asset.
Result checkClip(const mlod_skeleton_lod& l, const char* function, int32_t clip) {
    if (clip == kAllClips || (clip >= 0 && static_cast<uint32_t>(clip) < l.lod.clipCount())) return Result::Ok;
    return fail(l.log, Result::NotFound, "%s: %s: clip %d does not exist (the asset has %u; -1 for all clips)",
                function, context(l), clip, l.lod.clipCount());
}

Result checkCapacity(const mlod_skeleton_lod& l, const char* function, const void* out, uint32_t capacity) {
    if (!out) return fail(l.log, Result::InvalidArgument, "%s: %s: the output pointer is NULL", function, context(l));
    if (capacity < jointCount(l))
        return fail(l.log, Result::InvalidArgument, "%s: %s: joint_capacity is %u but the skeleton has %u joints",
                    function, context(l), capacity, jointCount(l));
    return Result::Ok;
}

template <class Body>
mlod_result lodQuery(const mlod_skeleton_lod* lod, const char* function, Body&& body) noexcept {
    const mlod_skeleton_lod* l = liveLod(lod);
    if (!l) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(l->log, function, [&]() -> Result { return body(*l); });
}

template <class Reduced, class Body>
mlod_result reducedCall(Reduced* reduced, const char* function, Body&& body) noexcept {
    Reduced* r = liveReduced(reduced);
    if (!r) return MLOD_ERROR_INVALID_HANDLE;
    return guarded(r->lod->log, function, [&]() -> Result { return body(*r, *r->lod); });
}

constexpr const char* kCreate = "mlod_skeleton_lod_create";

Result createLod(const mlod_asset& asset, const mlod_skeleton_lod_desc* in, mlod_skeleton_lod** out_lod,
                 const Logger& log) {
    mlod_skeleton_lod_desc desc;
    const Result read = readDesc(log, kCreate, "desc", in, sizeof(uint32_t), desc);
    if (!ok(read)) return read;
    if (desc.hold > MLOD_SKELETON_HOLD_CURVE || desc.order > MLOD_SKELETON_ORDER_ENERGY)
        return fail(log, Result::InvalidArgument, "%s: %s: unknown skeleton hold %u or order %u", kCreate,
                    asset.context(), desc.hold, desc.order);
    SkeletonLodOptions options;
    options.hold = desc.hold == MLOD_SKELETON_HOLD_BIND    ? SkeletonHold::BindPose
                   : desc.hold == MLOD_SKELETON_HOLD_FIT   ? SkeletonHold::Fitted
                   : desc.hold == MLOD_SKELETON_HOLD_CURVE ? SkeletonHold::Curve
                                                           : SkeletonHold::ClipMean;
    options.order = desc.order == MLOD_SKELETON_ORDER_ENERGY ? SkeletonOrder::Energy : SkeletonOrder::MeasuredCost;
    Result failure = Result::Ok;
    HandleGuard<mlod_skeleton_lod> handle(
        newLayerHandle<mlod_skeleton_lod>(asset, desc.allocator, desc.logger, log, kCreate, "skeleton LoD", failure));
    if (!handle.get()) return failure;
    const Result r = handle.get()->lod.build(asset.asset, options, handle.get()->log);
    if (!ok(r)) return r;
    *out_lod = handle.release();
    return Result::Ok;
}

}  // namespace
}  // namespace mlod::capi

using namespace mlod;
using namespace mlod::capi;

extern "C" {

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_create(const mlod_asset* asset, const mlod_skeleton_lod_desc* desc,
                                                        uint32_t header_version, mlod_skeleton_lod** out_lod) {
    return createFromAsset(asset, desc, header_version, out_lod, kCreate, sizeof(uint32_t),
                           [&](const mlod_asset& a, const Logger& log) { return createLod(a, desc, out_lod, log); });
}

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_destroy(mlod_skeleton_lod* lod) {
    return destroyHandle(lod, [](const mlod_skeleton_lod* h) { return liveLod(h) != nullptr; });
}

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_labels(const mlod_skeleton_lod* lod, mlod_joint_label* out_labels,
                                                            uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_skeleton_lod_get_labels";
    return lodQuery(lod, fn, [&](const mlod_skeleton_lod& l) -> Result {
        const Result r = checkCapacity(l, fn, out_labels, joint_capacity);
        if (!ok(r)) return r;
        for (uint32_t j = 0; j < jointCount(l); ++j) out_labels[j] = static_cast<mlod_joint_label>(l.lod.graph().label(j));
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_energies(const mlod_skeleton_lod* lod, int32_t clip,
                                                              float* out_energies, uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_skeleton_lod_get_energies";
    return lodQuery(lod, fn, [&](const mlod_skeleton_lod& l) -> Result {
        Result r = checkClip(l, fn, clip);
        if (ok(r)) r = checkCapacity(l, fn, out_energies, joint_capacity);
        if (!ok(r)) return r;
        std::memcpy(out_energies, l.lod.clipEnergies(clip), sizeof(float) * jointCount(l));
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_level_count(const mlod_skeleton_lod* lod, int32_t clip,
                                                                 uint32_t* out_level_count) {
    constexpr const char* fn = "mlod_skeleton_lod_get_level_count";
    return lodQuery(lod, fn, [&](const mlod_skeleton_lod& l) -> Result {
        if (!out_level_count) return fail(l.log, Result::InvalidArgument, "%s: out_level_count is NULL", fn);
        const Result r = checkClip(l, fn, clip);
        if (!ok(r)) return r;
        *out_level_count = l.lod.dropOrder(clip).levelCount();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_skeleton_lod_get_level_info(const mlod_skeleton_lod* lod, int32_t clip,
                                                                uint32_t level, mlod_skeleton_level_info* out_info) {
    constexpr const char* fn = "mlod_skeleton_lod_get_level_info";
    return lodQuery(lod, fn, [&](const mlod_skeleton_lod& l) -> Result {
        constexpr size_t kMinimal = MLOD_PREFIX_END(mlod_skeleton_level_info, kept_count);
        if (!out_info) return fail(l.log, Result::InvalidArgument, "%s: out_info is NULL", fn);
        const Result size = checkStructSize<mlod_skeleton_level_info>(l.log, fn, "out_info", out_info->struct_size, kMinimal);
        if (!ok(size)) return size;
        const Result r = checkClip(l, fn, clip);
        if (!ok(r)) return r;
        const uint32_t levels = l.lod.levelCount(clip);
        if (level >= levels)
            return fail(l.log, Result::NotFound, "%s: %s: level %u does not exist (clip %d has %u)", fn, context(l), level,
                        clip, levels);
        const DropOrder& order = l.lod.dropOrder(clip);
        const LevelError e = l.lod.levelError(clip, level);
        mlod_skeleton_level_info info{};
        info.kept_count = jointCount(l) - order.removedCount(level);
        info.threshold = order.levelThreshold(level);
        info.max_error_m = e.max_m;
        info.rms_error_m = e.rms_m;
        return writeOutput(l.log, fn, "out_info", out_info, kMinimal, info);
    });
}

MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_create(const mlod_skeleton_lod* lod, uint32_t header_version,
                                                            mlod_reduced_skeleton** out_reduced) {
    constexpr const char* fn = "mlod_reduced_skeleton_create";
    return lodQuery(lod, fn, [&](const mlod_skeleton_lod& l) -> Result {
        if (!out_reduced) return fail(l.log, Result::InvalidArgument, "%s: out_reduced is NULL", fn);
        if (!sameMajorVersion(header_version)) return Result::VersionMismatch;
        const Result v = checkHeaderVersion(header_version, l.log, fn);
        if (!ok(v)) return v;
        HandleGuard<mlod_reduced_skeleton> handle(newHandle<mlod_reduced_skeleton>(l.resource.allocator(), &l,
                                                                                   l.resource.allocator()));
        if (!handle.get()) return fail(l.log, Result::OutOfMemory, "%s: %s: out of memory", fn, context(l));
        mlod_reduced_skeleton& h = *handle.get();
        const uint32_t n = jointCount(l);
        h.reduced.resize(n);
        h.locals.resize(n);
        h.model.resize(n);
        h.palette.resize(n);
        const Result r = l.lod.extract(kAllClips, 0.0f, h.reduced, l.log);  // level 0: every joint
        if (!ok(r)) return r;
        h.clip = kAllClips;
        *out_reduced = handle.release();
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_destroy(mlod_reduced_skeleton* reduced) {
    return destroyHandle(reduced, [](const mlod_reduced_skeleton* h) { return h->magic == kReducedSkeletonMagic; });
}

MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_extract(mlod_reduced_skeleton* reduced, int32_t clip,
                                                             float threshold) {
    constexpr const char* fn = "mlod_reduced_skeleton_extract";
    return reducedCall(reduced, fn, [&](mlod_reduced_skeleton& h, const mlod_skeleton_lod& l) -> Result {
        const Result r = checkClip(l, fn, clip);
        if (!ok(r)) return r;
        const Result e = l.lod.extract(clip, threshold, h.reduced, l.log);  // validates the threshold, logs
        if (ok(e)) {
            h.clip = clip;
            h.window = 0;
        }
        return e;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_get_joints(const mlod_reduced_skeleton* reduced,
                                                                uint32_t joint_capacity, uint16_t* out_kept_joints,
                                                                int32_t* out_kept_parents, uint16_t* out_remap,
                                                                uint32_t* out_kept_count, uint32_t* out_level) {
    constexpr const char* fn = "mlod_reduced_skeleton_get_joints";
    return reducedCall(reduced, fn, [&](const mlod_reduced_skeleton& h, const mlod_skeleton_lod& l) -> Result {
        const ReducedSkeleton& rs = h.reduced;
        if ((out_kept_joints || out_kept_parents || out_remap) && joint_capacity < rs.joint_count)
            return fail(l.log, Result::InvalidArgument, "%s: %s: joint_capacity is %u but the skeleton has %u joints",
                        fn, context(l), joint_capacity, rs.joint_count);
        if (out_kept_joints) std::memcpy(out_kept_joints, rs.kept.data(), sizeof(uint16_t) * rs.kept_count);
        if (out_kept_parents)
            for (uint32_t k = 0; k < rs.kept_count; ++k) out_kept_parents[k] = rs.parentOriginal(k);
        if (out_remap) std::memcpy(out_remap, rs.remap.data(), sizeof(uint16_t) * rs.joint_count);
        if (out_kept_count) *out_kept_count = rs.kept_count;
        if (out_level) *out_level = rs.level;
        return Result::Ok;
    });
}

MLOD_API mlod_result MLOD_CALL mlod_reduced_skeleton_evaluate_palette(mlod_reduced_skeleton* reduced,
                                                                      uint32_t clip_index, float time, uint32_t flags,
                                                                      float* out_palette, uint32_t joint_capacity) {
    constexpr const char* fn = "mlod_reduced_skeleton_evaluate_palette";
    return reducedCall(reduced, fn, [&](mlod_reduced_skeleton& h, const mlod_skeleton_lod& l) -> Result {
        const Asset& asset = l.asset->asset;
        if (clip_index >= asset.clips.size())
            return fail(l.log, Result::NotFound, "%s: %s: clip %u does not exist (the asset has %zu)", fn, context(l),
                        clip_index, asset.clips.size());
        if (!isFinite(time))
            return fail(l.log, Result::InvalidArgument, "%s: %s: time %g is not a finite number", fn, context(l),
                        static_cast<double>(time));
        bool loop = true, nlerp = false;
        if (!parseSampleFlags(flags, false, l.log, fn, loop, nlerp)) return Result::InvalidArgument;
        const Result r = checkCapacity(l, fn, out_palette, joint_capacity);
        if (!ok(r)) return r;
        // A Curve hold: the extracted level in the window of this time, by the extraction clip's
        // timing (its holds; kAllClips holds one constant); extracted again only when it changes.
        if (l.lod.holdWindows() > 1 && h.clip != kAllClips) {
            const uint32_t w = holdWindow(asset.clips[static_cast<uint32_t>(h.clip)], time, loop, l.lod.holdWindows());
            if (w != h.window) {
                l.lod.extractLevel(h.clip, h.reduced.level, h.reduced, w);
                h.window = w;
            }
        }
        sampleKeptJoints(asset.clips[clip_index], h.reduced, time, loop, h.locals.data());
        reducedLocalToModel(l.lod.graph(), h.reduced, h.locals.data(), h.model.data());
        reducedSkinningPalette(asset.skeleton, h.reduced, h.model.data(), h.palette.data());
        std::memcpy(out_palette, h.palette.data(), sizeof(Mat4) * jointCount(l));
        return Result::Ok;
    });
}

}  // extern "C"
