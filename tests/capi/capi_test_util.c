#include "capi_test_util.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* Header stored just before each block: where malloc's block starts, and the size. */
typedef struct block_header {
    void* raw;
    size_t size;
} block_header;

static void* MLOD_CALL heap_alloc(size_t size, size_t alignment, void* user_data) {
    counting_heap* heap = (counting_heap*)user_data;
    unsigned char* raw;
    uintptr_t start;
    block_header* header;
    if (alignment == 0 || (alignment & (alignment - 1)) != 0) {
        ++heap->misaligned;
        return NULL;
    }
    if (heap->fail_after >= 0 && heap->total_allocs >= heap->fail_after) return NULL;
    if (alignment < sizeof(void*)) alignment = sizeof(void*);
    raw = (unsigned char*)malloc(size + alignment + sizeof(block_header));
    if (!raw) return NULL;
    start = ((uintptr_t)(raw + sizeof(block_header)) + alignment - 1) & ~(uintptr_t)(alignment - 1);
    header = (block_header*)start - 1;
    header->raw = raw;
    header->size = size;
    ++heap->total_allocs;
    ++heap->live_blocks;
    heap->live_bytes += size;
    return (void*)start;
}

static void MLOD_CALL heap_free(void* ptr, size_t size, void* user_data) {
    counting_heap* heap = (counting_heap*)user_data;
    block_header* header;
    if (!ptr) return;
    header = (block_header*)ptr - 1;
    if (header->size != size) ++heap->size_mismatches;
    --heap->live_blocks;
    heap->live_bytes -= header->size;
    free(header->raw);
}

void counting_heap_init(counting_heap* heap) {
    memset(heap, 0, sizeof(*heap));
    heap->fail_after = -1;
}

mlod_allocator counting_allocator(counting_heap* heap) {
    mlod_allocator a;
    a.alloc = heap_alloc;
    a.free = heap_free;
    a.user_data = heap;
    return a;
}

static void MLOD_CALL log_capture(mlod_log_level level, const char* message, void* user_data) {
    captured_log* log = (captured_log*)user_data;
    const size_t used = strlen(log->all);
    ++log->messages;
    if (level == MLOD_LOG_ERROR) ++log->errors;
    if (used + strlen(message) + 2 < sizeof(log->all)) {
        strcat(log->all, message);
        strcat(log->all, "\n");
    }
}

void captured_log_init(captured_log* log) { memset(log, 0, sizeof(*log)); }

mlod_logger capturing_logger(captured_log* log) {
    mlod_logger l;
    l.log = log_capture;
    l.user_data = log;
    return l;
}

int captured_log_contains(const captured_log* log, const char* needle) { return strstr(log->all, needle) != NULL; }

mlod_asset* load_plain(test_state* t, const char* path) {
    mlod_asset_load_desc desc;
    mlod_asset* asset = NULL;
    MLOD_INIT(&desc);
    desc.path = path;
    CHECK_RESULT(t, mlod_asset_load(&desc, MLOD_HEADER_VERSION, &asset), MLOD_OK);
    return asset;
}

int run_tests(int argc, char** argv, const test_case* tests, size_t count, void (*after_each)(void)) {
    test_state t = {0, 0};
    size_t i;
    int ran = 0;
    for (i = 0; i < count; ++i) {
        if (argc > 1 && strcmp(argv[1], tests[i].name) != 0) continue;
        tests[i].run(&t);
        if (after_each) after_each();
        ++ran;
    }
    if (!ran) {
        fprintf(stderr, "unknown test %s\n", argc > 1 ? argv[1] : "");
        return 2;
    }
    printf("%d passed, %d failed\n", t.checks - t.failures, t.failures);
    return t.failures ? 1 : 0;
}

int write_file(const char* path, const void* bytes, size_t size) {
    FILE* f = fopen(path, "wb");
    size_t written;
    if (!f) return -1;
    written = size ? fwrite(bytes, 1, size, f) : 0;
    return fclose(f) == 0 && written == size ? 0 : -1;
}

/* ctest runs every test in its own process; building the default type is most of a context
 * test's time (seconds under ASan). With MLOD_TEST_COOKED_TYPES set (tests/CMakeLists.txt
 * empties that directory at the start of every ctest run) the first process cooks the type
 * there and later ones load it; the cache round-trip tests check a loaded type equals a built one. */
mlod_character_type* default_type(test_state* t, const mlod_asset* asset, const char* key,
                                  const mlod_allocator* allocator) {
    const char* dir = getenv("MLOD_TEST_COOKED_TYPES");
    char path[1024], aside[1100];
    mlod_character_type_desc desc;
    mlod_character_type_load_desc load;
    mlod_character_type* type = NULL;
    FILE* existing;
    MLOD_INIT(&desc);
    if (allocator) desc.allocator = *allocator;
    if (!dir || !*dir || snprintf(path, sizeof path, "%s/capi-%s.mlod", dir, key) >= (int)sizeof path) {
        CHECK_RESULT(t, mlod_character_type_create(asset, &desc, MLOD_HEADER_VERSION, &type), MLOD_OK);
        return type;
    }
    existing = fopen(path, "rb");
    if (existing) {
        fclose(existing);
        MLOD_INIT(&load);
        load.path = path;
        if (allocator) load.allocator = *allocator;
        CHECK_RESULT(t, mlod_character_type_load(&load, MLOD_HEADER_VERSION, &type), MLOD_OK);
        return type;
    }
    CHECK_RESULT(t, mlod_character_type_create(asset, &desc, MLOD_HEADER_VERSION, &type), MLOD_OK);
    if (!type) return NULL;
    /* Written aside, then renamed: a process running at the same time never reads half a file. */
    snprintf(aside, sizeof aside, "%s.%lx.tmp", path, (unsigned long)(uintptr_t)&desc ^ (unsigned long)clock());
    /* Not cooked (no such directory: a binary run by hand) -> this process keeps its own build. */
    if (mlod_character_type_save(type, aside) == MLOD_OK) CHECK(t, rename(aside, path) == 0);
    return type;
}
