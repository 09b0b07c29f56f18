#include "camera/camera.h"

#include <math.h>
#include <string.h>

#include "util/cpu.h"

int rtl_camera_init_gaze(rtl_camera *cam, rtl_vec3 pos, rtl_vec3 gaze, rtl_vec3 up, const rtl_real near_lrbt[4],
                         rtl_real near_dist, int width, int height)
{
    rtl_vec3 w = v3_normalize(v3_neg(gaze));
    rtl_vec3 u = v3_cross(up, w);
    if (v3_len(w) == RTL_R(0.0) || v3_len(u) == RTL_R(0.0))
        return 0;
    cam->e = pos;
    cam->w = w;
    cam->u = v3_normalize(u);
    cam->u_raw = u;
    cam->v = v3_cross(cam->w, cam->u);
    cam->l = near_lrbt[0];
    cam->r = near_lrbt[1];
    cam->b = near_lrbt[2];
    cam->t = near_lrbt[3];
    cam->dist = near_dist;
    cam->width = width;
    cam->height = height;
    cam->num_samples = 1;
    cam->aperture = cam->focus = RTL_R(0.0);
    return 1;
}

int rtl_camera_init_look_at(rtl_camera *cam, rtl_vec3 pos, rtl_vec3 gaze_point, rtl_vec3 up, rtl_real fovy_deg,
                            rtl_real near_dist, int width, int height)
{
    rtl_real half_h = near_dist * rtl_tan(fovy_deg * (rtl_real)M_PI / RTL_R(360.0));
    rtl_real half_w = half_h * (rtl_real)width / (rtl_real)height;
    const rtl_real lrbt[4] = {-half_w, half_w, -half_h, half_h};
    return rtl_camera_init_gaze(cam, pos, v3_sub(gaze_point, pos), up, lrbt, near_dist, width, height);
}

rtl_ray rtl_camera_ray_at(const rtl_camera *cam, rtl_real x, rtl_real y, rtl_real lu, rtl_real lv, rtl_real time)
{
    rtl_real su = cam->l + (cam->r - cam->l) * x / (rtl_real)cam->width;
    rtl_real sv = cam->t - (cam->t - cam->b) * y / (rtl_real)cam->height;
    rtl_vec3 d = v3_scale(cam->w, -cam->dist);
    d = v3_madd(d, cam->u, su);
    d = v3_madd(d, cam->v, sv);
    if (!(cam->aperture > RTL_R(0.0)))
        return (rtl_ray){cam->e, d, time};
    /* d reaches the near plane at distance dist along the gaze, so the
     * focus point is d scaled to the focus distance. */
    rtl_vec3 focus = v3_madd(cam->e, d, cam->focus / cam->dist);
    rtl_vec3 o = v3_madd(v3_madd(cam->e, cam->u, (lu - RTL_R(0.5)) * cam->aperture), cam->v,
                         (lv - RTL_R(0.5)) * cam->aperture);
    return (rtl_ray){o, v3_sub(focus, o), time};
}

/* The lanes' directions and origins, then the rays packed: rtl_camera_ray_at
 * written out per coordinate, which the vectoriser runs in lanes
 * (interleaved rtl_ray stores in the same loop kept it scalar). */
static inline __attribute__((always_inline)) void rays_lanes(const rtl_camera *cam, int n, const rtl_real *x,
                                                             const rtl_real *y, const rtl_real *lu,
                                                             const rtl_real *lv, const rtl_real *time, rtl_ray *out)
{
    rtl_real dx[RTL_CAMERA_LANES], dy[RTL_CAMERA_LANES], dz[RTL_CAMERA_LANES];
    rtl_real ox[RTL_CAMERA_LANES], oy[RTL_CAMERA_LANES], oz[RTL_CAMERA_LANES];
    const rtl_real w = (rtl_real)cam->width, h = (rtl_real)cam->height, rl = cam->r - cam->l, tb = cam->t - cam->b;
    const rtl_vec3 d0 = v3_scale(cam->w, -cam->dist), e = cam->e, u = cam->u, v = cam->v;
    for (int k = 0; k < RTL_CAMERA_LANES; k++) {
        rtl_real su = cam->l + rl * x[k] / w, sv = cam->t - tb * y[k] / h;
        dx[k] = d0.x + u.x * su + v.x * sv;
        dy[k] = d0.y + u.y * su + v.y * sv;
        dz[k] = d0.z + u.z * su + v.z * sv;
    }
    int lens = cam->aperture > RTL_R(0.0);
    if (lens) {
        const rtl_real s = cam->focus / cam->dist, a = cam->aperture;
        for (int k = 0; k < RTL_CAMERA_LANES; k++) {
            rtl_real pu = (lu[k] - RTL_R(0.5)) * a, pv = (lv[k] - RTL_R(0.5)) * a;
            ox[k] = e.x + u.x * pu + v.x * pv;
            oy[k] = e.y + u.y * pu + v.y * pv;
            oz[k] = e.z + u.z * pu + v.z * pv;
            dx[k] = e.x + dx[k] * s - ox[k];
            dy[k] = e.y + dy[k] * s - oy[k];
            dz[k] = e.z + dz[k] * s - oz[k];
        }
    }
    for (int k = 0; k < n; k++)
        out[k] = (rtl_ray){lens ? v3(ox[k], oy[k], oz[k]) : e, v3(dx[k], dy[k], dz[k]), time[k]};
}

/* One wrapper per instruction set (the vectoriser's lanes), chosen at run
 * time as bvh-wide's kernels are. */
#define RAYS_ARGS                                                                                                      \
    const rtl_camera *cam, int n, const rtl_real *x, const rtl_real *y, const rtl_real *lu, const rtl_real *lv,        \
        const rtl_real *time, rtl_ray *out
static void rays_sse(RAYS_ARGS) { rays_lanes(cam, n, x, y, lu, lv, time, out); }
#if defined(__x86_64__)
RTL_TARGET(RTL_AVX2_FEATURES) static void rays_avx2(RAYS_ARGS) { rays_lanes(cam, n, x, y, lu, lv, time, out); }
RTL_TARGET(RTL_AVX512_FEATURES) static void rays_avx512(RAYS_ARGS)
{
    rays_lanes(cam, n, x, y, lu, lv, time, out);
}
#else /* no sets but the generic vectors' */
#define rays_avx2 rays_sse
#define rays_avx512 rays_sse
#endif

/* The wrappers by instruction set (rtl_isa's order). */
static void (*const rays_of[RTL_ISA_COUNT])(RAYS_ARGS) = {rays_sse, rays_avx2, rays_avx512};

void rtl_camera_rays_at(const rtl_camera *cam, int isa, int n, const rtl_real *x, const rtl_real *y,
                        const rtl_real *lu, const rtl_real *lv, const rtl_real *time, rtl_ray *out)
{
    rays_of[isa >= 0 && isa < RTL_ISA_COUNT ? isa : RTL_ISA_SSE](cam, n, x, y, lu, lv, time, out);
}

rtl_ray rtl_camera_ray(const rtl_camera *cam, int i, int j)
{
    return rtl_camera_ray_at(cam, (rtl_real)i + RTL_R(0.5), (rtl_real)j + RTL_R(0.5), RTL_R(0.5), RTL_R(0.5),
                             RTL_R(0.0));
}

int rtl_camera_set_image_name(rtl_camera *cam, const char *name)
{
    const char *base = name;
    for (const char *p = name; *p; p++)
        if (*p == '/' || *p == '\\')
            base = p + 1;
    if (!*base || !strcmp(base, ".") || !strcmp(base, "..") || strlen(base) >= sizeof cam->image_name)
        return 0;
    strcpy(cam->image_name, base);
    return 1;
}
