// The import options' own checks (in base: both importers and loadAsset use them).
#include <cmath>

#include "mlod/io/import.hpp"

namespace mlod {

Result checkImportOptions(const ImportOptions& options, const char* context, const Logger& log) {
    if (!(options.bvh_unit_metres > 0.0f) || !std::isfinite(options.bvh_unit_metres))
        return fail(log, Result::InvalidArgument, "%s: the BVH unit %g m is not a positive length", context,
                    static_cast<double>(options.bvh_unit_metres));
    if (!(options.resample_rate >= 0.0f) || !std::isfinite(options.resample_rate))
        return fail(log, Result::InvalidArgument, "%s: the resample rate %g is not a finite rate >= 0", context,
                    static_cast<double>(options.resample_rate));
    return Result::Ok;
}

}  // namespace mlod
