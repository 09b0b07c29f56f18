/* The course camera: an eye, an orthonormal frame and a near-plane window
 * (l r b t at distance d); one ray through each pixel centre, or, with
 * samples, rays through points of the pixel, from points of a thin lens,
 * at times in the exposure. */
#ifndef RTL_CAMERA_H
#define RTL_CAMERA_H

#include "geometry/ray.h"
#include "image/tonemap.h"

enum { RTL_CAMERA_TONEMAPS = 8 };

/* Homework 6's path tracer as a camera asks for it (RendererParams,
 * MinRecursionDepth, SplittingFactor, SampleMaxVal), or as the settings
 * of the same names put in its place (integrators/path.c). */
typedef enum rtl_mis { RTL_MIS_NONE, RTL_MIS_BALANCE, RTL_MIS_POWER, RTL_MIS_KINDS } rtl_mis;
typedef struct rtl_path_options {
    int importance; /* ImportanceSampling: each BSDF's own sampling (else uniform over the hemisphere) */
    int nee;        /* NextEventEstimation: emitters and environments sampled at each hit */
    rtl_mis mis;    /* MIS_BALANCE (MIS_POWER): both strategies, weighed */
    int roulette;   /* RussianRoulette: past min_depth a path ends by chance, its survivors reweighed */
    int min_depth;  /* MinRecursionDepth: bounces that roulette leaves alone */
    int splitting;  /* SplittingFactor: rays the first hit sends on (>= 1) */
    rtl_real max_val; /* SampleMaxVal: each sample's channels clamped to it (0: not clamped) */
} rtl_path_options;

typedef struct rtl_camera {
    char id[64];
    char image_name[256]; /* base name only; see rtl_camera_set_image_name */
    rtl_vec3 e;           /* position */
    rtl_vec3 u, v, w;     /* right, up, backwards (w = -gaze), unit length */
    rtl_vec3 u_raw;       /* up x w before normalising (the unnormalized-u bug) */
    rtl_real l, r, b, t, dist;
    int width, height;
    int num_samples;          /* NumSamples: samples per pixel (1: the centre) */
    rtl_real aperture, focus; /* ApertureSize (0: a pinhole) and FocusDistance */
    rtl_tonemap tonemaps[RTL_CAMERA_TONEMAPS]; /* Tonemap, in the file's order */
    int ntonemaps;
    int path_tracing; /* Renderer: 0 RayTracing (whitted), 1 PathTracing (path) */
    rtl_path_options path;
} rtl_camera;

/* The Gaze + Up + NearPlane form. Fails (returns 0) when gaze or up is zero
 * or they are parallel, which would leave the frame undefined. */
int rtl_camera_init_gaze(rtl_camera *cam, rtl_vec3 pos, rtl_vec3 gaze, rtl_vec3 up, const rtl_real near_lrbt[4],
                         rtl_real near_dist, int width, int height);

/* The lookAt form: the window follows from the vertical field of view
 * (degrees) and the image's aspect ratio, centred on the gaze. */
int rtl_camera_init_look_at(rtl_camera *cam, rtl_vec3 pos, rtl_vec3 gaze_point, rtl_vec3 up, rtl_real fovy_deg,
                            rtl_real near_dist, int width, int height);

/* The ray through the centre of pixel (i = column, j = row from the top). */
rtl_ray rtl_camera_ray(const rtl_camera *cam, int i, int j);

/* The ray through image point (x, y) (pixel i's centre is x = i + 0.5),
 * from lens point (lu, lv) in [0, 1)^2, at time `time`. A thin lens, as the
 * course defines it: the aperture a square of edge ApertureSize centred on
 * the eye in the u-v plane, every ray through (x, y) meeting the others
 * FocusDistance along the gaze. Without an aperture the ray is the
 * pinhole's, and the lens point is not used. */
rtl_ray rtl_camera_ray_at(const rtl_camera *cam, rtl_real x, rtl_real y, rtl_real lu, rtl_real lv, rtl_real time);

/* out[k] = rtl_camera_ray_at(cam, x[k], y[k], lu[k], lv[k], time[k]) for k
 * < n <= RTL_CAMERA_LANES: the same operations in the same order, so the
 * same rays, worked out in SIMD lanes (structure of arrays; compiled for
 * SSE2, AVX2 and AVX-512). isa: an rtl_isa the CPU has (the caller's
 * choice, made once: rtl_cpu_best()); any other value, the SSE2 lanes. */
enum { RTL_CAMERA_LANES = 16 };
void rtl_camera_rays_at(const rtl_camera *cam, int isa, int n, const rtl_real *x, const rtl_real *y,
                        const rtl_real *lu, const rtl_real *lv, const rtl_real *time, rtl_ray *out);

/* Stores the base name of name (what follows the last '/' or '\\');
 * returns 0 when nothing usable is left ("", ".", ".."). */
int rtl_camera_set_image_name(rtl_camera *cam, const char *name);

#endif
