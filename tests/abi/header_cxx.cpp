// mlod.h must compile as C++ too (engines include it from C++), warning-free.
#include "mlod/mlod.h"

#include <type_traits>

static_assert(std::is_standard_layout<mlod_asset_create_desc>::value, "public structs are plain C structs");
static_assert(std::is_trivially_copyable<mlod_asset_info>::value, "public structs are plain C structs");

int main() {
    mlod_asset_info info;
    MLOD_INIT(&info);
    return info.struct_size == sizeof(info) && mlod_get_version() != 0u ? 0 : 1;
}
