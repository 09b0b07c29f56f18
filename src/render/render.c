#include "render/render.h"

#include <omp.h>

#include "util/error.h"

enum { TILE = 16 };

static void render_tile(const rtl_tracer *tr, const rtl_camera *cam, int tx, int ty, float *out)
{
    int x1 = tx + TILE < cam->width ? tx + TILE : cam->width;
    int y1 = ty + TILE < cam->height ? ty + TILE : cam->height;
    for (int y = ty; y < y1; y++)
        for (int x = tx; x < x1; x++) {
            rtl_ray r = rtl_camera_ray(cam, x, y);
            rtl_vec3 c = rtl_trace(tr, &r, 0, v3(0, 0, 0));
            float *px = out + ((size_t)y * cam->width + x) * 3;
            px[0] = c.x;
            px[1] = c.y;
            px[2] = c.z;
        }
}

rtl_error rtl_render_camera(struct rtl_scene *scene, const rtl_accel *accel, int camera, int threads,
                            struct rtl_image *img)
{
    const rtl_camera *cam = &scene->cameras[camera];
    const rtl_tracer tr = {scene, accel};
    int tiles_x = (cam->width + TILE - 1) / TILE, tiles_y = (cam->height + TILE - 1) / TILE;
    long ntiles = (long)tiles_x * tiles_y;
    atomic_store(&scene->progress_done, 0);
    atomic_store(&scene->progress_total, ntiles);
    atomic_store(&scene->cancel, 0);
    if (threads <= 0)
        threads = omp_get_num_procs();
    /* Dynamic scheduling: tiles differ a lot in cost (sky vs. glass). */
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (long t = 0; t < ntiles; t++) {
        if (atomic_load_explicit(&scene->cancel, memory_order_relaxed))
            continue;
        render_tile(&tr, cam, (int)(t % tiles_x) * TILE, (int)(t / tiles_x) * TILE, img->data);
        atomic_fetch_add_explicit(&scene->progress_done, 1, memory_order_relaxed);
    }
    if (atomic_load(&scene->cancel))
        return rtl_fail(RTL_ERROR_CANCELLED, "%s: render cancelled", scene->path);
    return RTL_ERROR_NONE;
}
