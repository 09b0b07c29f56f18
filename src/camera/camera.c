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

rtl_ray rtl_camera_ray(const rtl_camera *cam, int i, int j)
{
    rtl_real su = cam->l + (cam->r - cam->l) * ((rtl_real)i + RTL_R(0.5)) / (rtl_real)cam->width;
    rtl_real sv = cam->t - (cam->t - cam->b) * ((rtl_real)j + RTL_R(0.5)) / (rtl_real)cam->height;
    rtl_vec3 d = v3_scale(cam->w, -cam->dist);
    d = v3_madd(d, cam->u, su);
    d = v3_madd(d, cam->v, sv);
    return (rtl_ray){cam->e, d};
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
