/* libFuzzer target: the PLY reader on arbitrary bytes. */
#include <stdint.h>

#include "parse/ply.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    rtl_ply_mesh m;
    if (rtl_ply_parse("fuzz.ply", data, size, &m) == RTL_ERROR_NONE)
        rtl_ply_free(&m);
    return 0;
}
