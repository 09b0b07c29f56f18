#include "camera/camera.h"

#include <math.h>
#include <string.h>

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
