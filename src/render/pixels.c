#include "render/pixels.h"

#include <math.h>

#include "util/cpu.h"

int rtl_render_spp(const rtl_camera *cam, const rtl_render_params *p)
{
    return p->spp > 0 ? p->spp : cam->num_samples;
}

rtl_pixel_plan rtl_pixel_plan_make(const rtl_camera *cam, const rtl_render_params *p, int moving)
{
    rtl_pixel_plan pl = {.sampler = p->sampler,
                         .spp = (uint32_t)rtl_render_spp(cam, p),
                         .seed = p->seed,
                         .correlated = !!(p->bugs & RTL_BUG_CORRELATED_SAMPLES)};
    pl.jitter = pl.spp > 1 && p->stage >= RTL_STAGE_JITTERED;
    pl.lens = cam->aperture > RTL_R(0.0) && p->stage >= RTL_STAGE_DOF;
    pl.time = moving && p->stage >= RTL_STAGE_MOTION;
    pl.adaptive = pl.spp > 1 ? p->adaptive : 0.0f;
    pl.min_spp = p->adaptive_min > 0 ? (uint32_t)p->adaptive_min : 1;
    pl.window = p->adaptive_window > 0 ? p->adaptive_window : 0;
    pl.isa = rtl_cpu_best();
    pl.moments = pl.adaptive > 0.0f ? RTL_MOMENTS_CLAMPED : pl.spp > 1 ? RTL_MOMENTS_VARIANCE : RTL_MOMENTS_NONE;
    return pl;
}

/* Pixel (x, y)'s sample i started in ps. */
static void start_pixel_sample(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                               uint32_t i)
{
    rtl_sampler_start(ps, pl->seed, (uint64_t)y * (uint64_t)cam->width + (uint64_t)x, pl->spp, i);
    ps->type = pl->sampler;
    ps->correlated = pl->correlated;
    ps->isa = pl->isa;
}

/* Pixel (x, y)'s sample i started in ps, and the film and lens points
 * and time it draws. */
static void draw_camera_sample(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                               uint32_t i, rtl_real *fx, rtl_real *fy, rtl_real *lu, rtl_real *lv, rtl_real *t)
{
    start_pixel_sample(cam, pl, ps, x, y, i);
    rtl_real px = RTL_R(0.5), py = RTL_R(0.5);
    *lu = *lv = RTL_R(0.5), *t = RTL_R(0.0);
    if (pl->jitter)
        rtl_sample_2d(ps, RTL_DIM_PIXEL, &px, &py);
    if (pl->lens)
        rtl_sample_2d(ps, RTL_DIM_LENS, lu, lv);
    if (pl->time)
        *t = rtl_sample_1d(ps, RTL_DIM_TIME);
    *fx = (rtl_real)x + px, *fy = (rtl_real)y + py;
}

rtl_ray rtl_pixel_sample_ray(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, int x, int y,
                             uint32_t i)
{
    rtl_real fx, fy, lu, lv, t;
    draw_camera_sample(cam, pl, ps, x, y, i, &fx, &fy, &lu, &lv, &t);
    return rtl_camera_ray_at(cam, fx, fy, lu, lv, t);
}

void rtl_pixel_sample_rays(const rtl_camera *cam, const rtl_pixel_plan *pl, rtl_pixel_sampler *ps, unsigned lanes,
                           const int *x, const int *y, uint32_t i, rtl_ray *out)
{
    enum { L = RTL_CAMERA_LANES };
    _Static_assert(L == 16, "rtl_sample_2d_n's lanes");
    rtl_real fx[L], fy[L], px[L], py[L], lu[L], lv[L], t[L];
    for (int k = 0; k < L; k++) /* the lanes not asked for: any value the camera takes; the others' defaults */
        px[k] = py[k] = lu[k] = lv[k] = RTL_R(0.5), t[k] = RTL_R(0.0);
    int n = 0;
    for (unsigned m = lanes; m; m &= m - 1) {
        int k = __builtin_ctz(m);
        start_pixel_sample(cam, pl, &ps[k], x[k], y[k], i);
        n = k + 1;
    }
    if (pl->jitter)
        rtl_sample_2d_n(ps, lanes, RTL_DIM_PIXEL, px, py);
    if (pl->lens)
        rtl_sample_2d_n(ps, lanes, RTL_DIM_LENS, lu, lv);
    if (pl->time)
        rtl_sample_1d_n(ps, lanes, RTL_DIM_TIME, t);
    for (int k = 0; k < L; k++)
        fx[k] = (rtl_real)x[k] + px[k], fy[k] = (rtl_real)y[k] + py[k];
    rtl_camera_rays_at(cam, pl->isa, n, fx, fy, lu, lv, t, out);
}

void rtl_pixel_add(rtl_pixel_sums *ps, rtl_vec3 c, int moments)
{
    if (!(isfinite(c.x) && isfinite(c.y) && isfinite(c.z))) {
        ps->nonfinite++;
        c = v3(0, 0, 0);
    }
    ps->sum = ps->n ? v3_add(ps->sum, c) : c;
    ps->n++;
    if (moments == RTL_MOMENTS_NONE)
        return;
    const rtl_real v[3] = {c.x, c.y, c.z};
    for (int k = 0; k < 3; k++) {
        double x = (double)v[k];
        ps->s1[k] += x, ps->s2[k] += x * x;
    }
    if (moments != RTL_MOMENTS_CLAMPED)
        return;
    for (int k = 0; k < 3; k++) {
        double x = (double)v[k], cl = x < 0.0 ? 0.0 : x > 255.0 ? 255.0 : x;
        ps->c1[k] += cl, ps->c2[k] += cl * cl;
    }
}

/* The sample variance over n of sums s1, s2 of n values: the variance of
 * their mean. */
static double mean_variance(double s1, double s2, uint32_t n)
{
    if (n < 2)
        return 0.0;
    double v = (s2 - s1 * s1 / n) / (n - 1);
    return v > 0.0 ? v / n : 0.0;
}

int rtl_pixel_above(const rtl_pixel_sums *ps, float target)
{
    double t2 = (double)target * (double)target;
    for (int k = 0; k < 3; k++)
        if (mean_variance(ps->c1[k], ps->c2[k], ps->n) > t2)
            return 1;
    return 0;
}

void rtl_pixel_store(struct rtl_image *img, int x, int y, const rtl_pixel_sums *ps)
{
    rtl_vec3 c = ps->n == 1 ? ps->sum : v3_scale(ps->sum, RTL_R(1.0) / (rtl_real)ps->n);
    size_t at = (size_t)(y - img->y0) * img->width + (x - img->x0);
    float *px = img->data + at * 3;
    px[0] = (float)c.x;
    px[1] = (float)c.y;
    px[2] = (float)c.z;
    if (ps->nonfinite)
        __atomic_fetch_add(&img->nonfinite, (unsigned long long)ps->nonfinite, __ATOMIC_RELAXED);
    if (img->samples) {
        img->samples[at] = (float)ps->n;
        for (int k = 0; k < 3; k++)
            img->variance[at * 3 + k] = (float)mean_variance(ps->s1[k], ps->s2[k], ps->n);
    }
}
