// mlod_mesh_lod_desc -> MeshLodOptions, shared by mlod_mesh_lod_create and the crowd
// context (which takes the same mesh build options).
#pragma once
#include "mlod/core/log.hpp"
#include "mlod/mesh/mesh_lod.hpp"
#include "mlod/mlod.h"

namespace mlod::capi {

// Reads the build-option fields of `in` (a struct_size prefix; NULL -> defaults) into
// `options` (zero -> the C++ default). InvalidArgument (logged, naming `function` and
// `context`) for values the C layer owns: cost, eligibility, flags. Ranges are checked
// by buildMeshLod, which logs.
Result readMeshLodOptions(const mlod_mesh_lod_desc* in, const char* function, const char* context, const Logger& log,
                          MeshLodOptions& options);

}  // namespace mlod::capi
