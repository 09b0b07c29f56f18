#include "lights/light.h"

#include "scene/scene.h"

/* Every kind, in the order a scene's table holds them (point lights
 * first: the wavefront's shadow groups and the sampler's dimensions follow
 * this order, so a new kind goes at the end). */
static const rtl_light_type *const types[] = {&rtl_light_point, &rtl_light_area};

int rtl_light_type_count(void) { return (int)(sizeof types / sizeof types[0]); }

const rtl_light_type *rtl_light_type_at(int index)
{
    return index >= 0 && index < rtl_light_type_count() ? types[index] : NULL;
}

int rtl_lights_index(rtl_light *lights, int n)
{
    int dims = 0;
    for (int i = 0; i < n; i++) {
        lights[i].dim = (uint32_t)dims;
        dims += lights[i].type->dims;
    }
    return dims;
}

rtl_vec3 rtl_lights_escaped(const struct rtl_scene *s, const rtl_ray *r)
{
    if (!s->ninfinite)
        return s->background;
    rtl_vec3 c = v3(0, 0, 0);
    for (int i = 0; i < s->nlights; i++)
        if (s->lights[i].type->escaped)
            c = v3_add(c, s->lights[i].type->escaped(&s->lights[i], r));
    return c;
}
