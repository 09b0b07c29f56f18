#include "render/adaptive.h"
#include "render/wavefront.h"

#include <stdlib.h>
#include <string.h>

#include "util/alloc.h"
#include "util/error.h"

/* One round's state: every pixel's sums, which pixels take samples in
 * it, and how many they are to have after it. */
typedef struct sample_round {
    rtl_pixel_sums *sums;
    const unsigned char *active;
    uint32_t upto;
    int width;
} sample_round;

static void round_tile(const rtl_tracer *tr, const rtl_camera *cam, const rtl_pixel_plan *pl, int x0, int y0, int x1,
                       int y1, void *arg)
{
    const sample_round *r = arg;
    rtl_wave *w = rtl_wave_new(tr, pl, 0);
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            size_t at = (size_t)y * r->width + x;
            if (r->active[at])
                rtl_pixel_add_samples(tr, w, cam, pl, x, y, r->upto, &r->sums[at]);
        }
    rtl_wave_free(w);
}

/* active = some pixel within r of it (a (2r+1)^2 square) is above the
 * target; the number of active pixels. */
static size_t next_active(const rtl_pixel_sums *sums, unsigned char *above, unsigned char *active, int w, int h,
                          float target, int r)
{
    for (size_t i = 0; i < (size_t)w * h; i++)
        above[i] = (unsigned char)rtl_pixel_above(&sums[i], target);
    size_t n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char a = 0;
            for (int dy = -r; dy <= r && !a; dy++)
                for (int dx = -r; dx <= r && !a; dx++) {
                    int u = x + dx, v = y + dy;
                    a = u >= 0 && v >= 0 && u < w && v < h && above[(size_t)v * w + u];
                }
            active[(size_t)y * w + x] = a;
            n += a;
        }
    return n;
}

/* The next round's count: twice this one's, or the cap. */
static uint32_t next_count(uint32_t c, uint32_t cap) { return c > cap / 2 ? cap : 2 * c; }

static int rounds_of(const rtl_pixel_plan *pl)
{
    int n = 1;
    for (uint32_t c = pl->min_spp; c < pl->spp; c = next_count(c, pl->spp))
        n++;
    return n;
}

rtl_error rtl_render_adaptive(const struct rtl_scene *scene, rtl_context *ctx, const rtl_render_params *p,
                              const rtl_camera *cam, const rtl_pixel_plan *plan, struct rtl_image *img,
                              rtl_counters *per_thread)
{
    int w = cam->width, h = cam->height;
    size_t n = (size_t)w * h;
    rtl_pixel_sums *sums = rtl_calloc_large(n, sizeof *sums);
    unsigned char *active = malloc(n), *above = malloc(n);
    if (!sums || !active || !above) {
        free(sums), free(active), free(above);
        return rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "out of memory for adaptive sampling of a %dx%d image", w, h);
    }
    /* Progress counts the tiles of every round there may be. */
    atomic_store(&ctx->progress_total, rtl_tile_count(cam, p) * rounds_of(plan));
    memset(active, 1, n);
    sample_round r = {sums, active, plan->min_spp, w};
    for (;;) {
        rtl_render_tiles(scene, ctx, p, cam, plan, per_thread, round_tile, &r);
        if (r.upto >= plan->spp || atomic_load(&ctx->cancel) ||
            !next_active(sums, above, active, w, h, plan->adaptive, plan->window))
            break;
        r.upto = next_count(r.upto, plan->spp);
    }
    atomic_store(&ctx->progress_done, atomic_load(&ctx->progress_total));
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            rtl_pixel_store(img, x, y, &sums[(size_t)y * w + x]);
    free(sums), free(active), free(above);
    return RTL_ERROR_NONE;
}
