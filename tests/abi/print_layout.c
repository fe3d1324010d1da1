/* Prints the layout of every public struct as this compiler lays it out, one line each:
 *   size STRUCT BYTES
 *   offset STRUCT FIELD BYTES
 * The struct and field list is layout_<model>.inc (the frozen table test_layout.c checks),
 * so an appended field needs no change here. The bindings' tests compare their own struct
 * declarations with this output (docs/bindings.md). usage: mlod_print_abi_layout OUT_FILE */
#include <stdio.h>

#include "mlod/mlod.h"

#if UINTPTR_MAX == 0xFFFFFFFFFFFFFFFFu
#define LAYOUT_INC "layout_lp64.inc"
#else
#define LAYOUT_INC "layout_ilp32.inc"
#endif

int main(int argc, char** argv) {
    FILE* out;
    if (argc != 2) {
        fprintf(stderr, "usage: mlod_print_abi_layout OUT_FILE\n");
        return 2;
    }
    out = fopen(argv[1], "w");
    if (!out) {
        fprintf(stderr, "mlod_print_abi_layout: cannot write %s\n", argv[1]);
        return 1;
    }
#define CHECK_SIZE(T, n) fprintf(out, "size %s %lu\n", #T, (unsigned long)sizeof(T))
#define CHECK_OFFSET(T, f, n) fprintf(out, "offset %s %s %lu\n", #T, #f, (unsigned long)offsetof(T, f))
#include LAYOUT_INC
#undef CHECK_SIZE
#undef CHECK_OFFSET
    return fclose(out) == 0 ? 0 : 1;
}
