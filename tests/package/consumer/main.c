/* Consumer of an installed mlod: prints the library version and loads argv[1]. */
#include <stdio.h>

#include <mlod/mlod.h>

static void MLOD_CALL print_log(mlod_log_level level, const char* message, void* user_data) {
    (void)user_data;
    fprintf(stderr, "mlod[%d]: %s\n", (int)level, message);
}

int main(int argc, char** argv) {
    const uint32_t version = mlod_get_version();
    mlod_asset_load_desc desc;
    mlod_asset* asset = NULL;
    mlod_asset_info info;
    mlod_result r;
    printf("mlod %u.%u.%u (header %u.%u.%u)\n", MLOD_VERSION_GET_MAJOR(version), MLOD_VERSION_GET_MINOR(version),
           MLOD_VERSION_GET_PATCH(version), MLOD_VERSION_MAJOR, MLOD_VERSION_MINOR, MLOD_VERSION_PATCH);
    if (MLOD_VERSION_GET_MAJOR(version) != MLOD_VERSION_MAJOR) return 1;
    if (argc != 2) {
        fprintf(stderr, "usage: mlod_consumer FILE\n");
        return 1;
    }
    MLOD_INIT(&desc);
    desc.path = argv[1];
    desc.logger.log = print_log;
    r = mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset);
    if (r != MLOD_OK) {
        fprintf(stderr, "load failed: %s\n", mlod_result_string(r));
        return 1;
    }
    MLOD_INIT(&info);
    r = mlod_asset_get_info(asset, &info);
    if (r == MLOD_OK)
        printf("%s: %u joints, %u vertices, %u triangles, %u clips\n", argv[1], info.joint_count, info.vertex_count,
               info.triangle_count, info.clip_count);
    mlod_asset_destroy(asset);
    return r == MLOD_OK && info.joint_count > 0 ? 0 : 1;
}
