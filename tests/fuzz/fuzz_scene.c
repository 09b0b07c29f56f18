/* libFuzzer target: the JSON scene reader on arbitrary bytes, then the
 * layout a commit builds from what it read (shared and flattened), which
 * follows instance chains and composes matrices. A scene may name PLY
 * files; they are looked up in a folder that does not exist, so only the
 * JSON side is fuzzed here (fuzz_ply.c does the PLY reader). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "parse/scene_json.h"
#include "scene/geometry.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    struct rtl_scene *s = rtl_scene_parse_json("fuzz.json", text, "/nonexistent-rtlab-fuzz");
    for (int flatten = 0; s && flatten < 2; flatten++) {
        const rtl_geometry_options opt = {flatten, 0};
        rtl_geometry_free(rtl_geometry_build(s, &opt));
    }
    rtl_scene_destroy(s);
    free(text);
    return 0;
}
