#include "sample/sampler.h"

#include <math.h>
#include <string.h>

#include "sample/hash.h"

/* Division by root as a multiplication: stratified.c's div_by. */
static inline uint64_t magic_of(uint32_t d) { return ((uint64_t)1 << 42) / d + 1; }

static const rtl_sampler_type *const registry[] = {
    &rtl_sampler_stratified,
    &rtl_sampler_independent,
    &rtl_sampler_halton,
    &rtl_sampler_sobol,
};
enum { NSAMPLERS = sizeof registry / sizeof registry[0] };

int rtl_sampler_type_count(void) { return NSAMPLERS; }
const rtl_sampler_type *rtl_sampler_type_at(int i) { return i >= 0 && i < NSAMPLERS ? registry[i] : NULL; }

const rtl_sampler_type *rtl_sampler_find(const char *name)
{
    for (int i = 0; i < NSAMPLERS; i++)
        if (!strcmp(registry[i]->name, name))
            return registry[i];
    return NULL;
}

/* What depends on the sample count alone. */
static void set_count(rtl_pixel_sampler *s, uint32_t spp)
{
    uint32_t root = (uint32_t)sqrt((double)spp);
    while (root * root > spp)
        root--;
    while ((root + 1) * (root + 1) <= spp)
        root++;
    s->spp = spp;
    s->root = root * root == spp ? root : 0;
    s->root_magic = magic_of(root ? root : 1);
    s->inv_spp = RTL_R(1.0) / (rtl_real)spp;
    s->inv_root = RTL_R(1.0) / (rtl_real)root;
}

void rtl_sampler_restart(rtl_pixel_sampler *s, uint64_t seed, uint64_t pixel, uint32_t spp)
{
    if (s->spp != spp || !s->root_magic)
        set_count(s, spp);
    s->key = rtl_mix64(rtl_mix64(seed + 0x632be59bd9b4e019ull) ^ pixel);
    s->seed = seed, s->pixel = pixel;
}

void rtl_sampler_split(const rtl_pixel_sampler *s, uint32_t parts, uint32_t k, rtl_pixel_sampler *out)
{
    *out = *s;
    set_count(out, s->spp * parts);
    out->index = s->index * parts + k;
}

rtl_real rtl_sample_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    return (s->type ? s->type : &rtl_sampler_stratified)->get1d(s, dim);
}

void rtl_sample_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    (s->type ? s->type : &rtl_sampler_stratified)->get2d(s, dim, a, b);
}

static const rtl_sampler_type *type_of(const rtl_pixel_sampler *s, unsigned lanes)
{
    const rtl_sampler_type *t = lanes ? s[__builtin_ctz(lanes)].type : NULL;
    return t ? t : &rtl_sampler_stratified;
}

void rtl_sample_1d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *v)
{
    const rtl_sampler_type *t = type_of(s, lanes);
    if (t->get1d_n)
        {
            t->get1d_n(s, lanes, dim, v);
            return;
        }
    for (unsigned m = lanes; m; m &= m - 1)
        v[__builtin_ctz(m)] = t->get1d(&s[__builtin_ctz(m)], dim);
}

void rtl_sample_2d_n(const rtl_pixel_sampler *s, unsigned lanes, uint32_t dim, rtl_real *a, rtl_real *b)
{
    const rtl_sampler_type *t = type_of(s, lanes);
    if (t->get2d_n)
        {
            t->get2d_n(s, lanes, dim, a, b);
            return;
        }
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        t->get2d(&s[k], dim, &a[k], &b[k]);
    }
}

rtl_real rtl_sample_hash(uint64_t key, uint64_t index, uint32_t dim)
{
    return rtl_unit24(rtl_mix64(rtl_mix64(key ^ index) + dim));
}
