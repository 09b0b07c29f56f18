/* independent: every value uniform and independent of the others (the
 * baseline every other sampler is measured against: its error falls as
 * 1/sqrt(N)). */
#include "sample/hash.h"

static rtl_real independent_1d(const rtl_pixel_sampler *s, uint32_t dim)
{
    return rtl_unit24(rtl_mix64(rtl_dim_key(s, dim) + s->index));
}

static void independent_2d(const rtl_pixel_sampler *s, uint32_t dim, rtl_real *a, rtl_real *b)
{
    uint64_t h = rtl_mix64(rtl_dim_key(s, dim) + s->index);
    *a = rtl_unit24(h), *b = rtl_unit24(h << 24);
}

const rtl_sampler_type rtl_sampler_independent = {
    .name = "independent",
    .description = "uniform random values, independent of each other",
    .get1d = independent_1d,
    .get2d = independent_2d,
};
