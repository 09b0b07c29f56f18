/* A checkerboard (_type checkerboard) in the object's own space: cells
 * of edge 1 / Scale, shifted by Offset on every axis, BlackColor where
 * floor((x + Offset) Scale) + floor((y + Offset) Scale) + floor((z +
 * Offset) Scale) is odd, WhiteColor where it is even. The course's
 * write-up truncates towards zero instead of flooring, which doubles the
 * cells on either side of each axis's zero; rtlab keeps every cell the
 * same size. Its height is flat: bump_normal leaves the normal as it is. */
#include <math.h>

#include "parse/json_read.h"
#include "textures/texture.h"

static long cell(rtl_real x, const rtl_texture *t) { return rtl_floor_long(((double)x + t->offset) * t->scale); }

static rtl_vec3 color(const rtl_texture *t, const rtl_texture_at *at)
{
    long sum = cell(at->p.x, t) + cell(at->p.y, t) + cell(at->p.z, t);
    return sum & 1 ? t->black : t->white;
}

static rtl_height_gradient height(const rtl_texture *t, const rtl_texture_at *at)
{
    (void)t, (void)at;
    return (rtl_height_gradient){1, 0, 0, v3(0, 0, 0)};
}

static int parse(rtl_json *p, const cJSON *item, const char *path, rtl_texture *t)
{
    const rtl_real one = RTL_R(1.0), zero = RTL_R(0.0);
    const rtl_vec3 black = v3(0, 0, 0), white = v3(1, 1, 1);
    rtl_json_path sub;
    rtl_json_join(sub, path, "Scale");
    return rtl_json_get_float(p, item, path, "Scale", &t->scale, &one) &&
           (t->scale > 0 || rtl_json_fail(p, sub, "must be positive")) &&
           rtl_json_get_float(p, item, path, "Offset", &t->offset, &zero) &&
           rtl_json_get_vec3(p, item, path, "BlackColor", &t->black, &black) &&
           rtl_json_get_vec3(p, item, path, "WhiteColor", &t->white, &white);
}

const rtl_texture_type rtl_texture_checkerboard = {
    .name = "checkerboard",
    .description = "a checkerboard in the object's space: Scale, Offset, BlackColor, WhiteColor",
    .parse = parse,
    .color = color,
    .height = height,
};
