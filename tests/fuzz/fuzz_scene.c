/* libFuzzer target: the JSON scene reader on arbitrary bytes. A scene may
 * name PLY files; they are looked up in a folder that does not exist, so
 * only the JSON side is fuzzed here (fuzz_ply.c does the PLY reader). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "parse/scene_json.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    struct rtl_scene *s = rtl_scene_parse_json("fuzz.json", text, "/nonexistent-rtlab-fuzz");
    rtl_scene_destroy(s);
    free(text);
    return 0;
}
