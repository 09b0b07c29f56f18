/* What textures do at a shading point: each DecalMode in one place
 * (decal.c), applied when a hit's material is resolved (rtl_bsdf_at). */
#ifndef RTL_DECAL_H
#define RTL_DECAL_H

#include "camera/camera.h"
#include "render/milestones.h"
#include "scene/surface.h"

struct rtl_scene;
struct rtl_bsdf;
struct rtl_bsdf_options;

/* The hit's object's textures applied as far as the milestone stage
 * goes (o's stage), with its bugs and texture filter: kd, ks or the whole colour replaced or
 * blended, the shading normal bent by a normal or bump map. */
void rtl_textures_apply(const struct rtl_bsdf_options *o, rtl_surface *s, struct rtl_bsdf *b);

/* 1 when one of object `object`'s textures is an image: only an image's
 * trilinear lookup reads the pixel's footprint (dp/dx, dp/dy and their
 * steps in u and v), so a hit on procedural textures alone skips it. */
int rtl_textures_read_footprint(const struct rtl_scene *sc, uint32_t object);

/* What a camera ray that meets nothing sees of the replace_background
 * texture: its value where the ray crosses cam's image window ((0, 0)
 * the top-left corner). 0 when the scene has none. */
int rtl_texture_background(const struct rtl_scene *sc, const rtl_camera *cam, const rtl_ray *r, rtl_vec3 *out);

#endif
