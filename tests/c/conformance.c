/* Conformance: renders every scene under $RTLAB_COURSE_SCENES (recursively)
 * and compares each camera's image with ref/<same sub-folder>/<ImageName>.
 *
 * Per image it prints MAE (0-255 units, all channels), the share of pixels
 * whose largest channel difference exceeds 8, and PSNR; an image fails when
 * MAE > 1.0 or more than 1 % of its pixels are off by more than 8.
 *
 * Environment:
 *   RTLAB_COURSE_SCENES  the folder; else RTLAB_COURSE_SCENES_DEFAULT, which
 *                        meson sets (absent: the test is skipped, exit 77)
 *   RTLAB_ACCEL          accelerator to render with (default naive)
 *   RTLAB_MAX_COST       pixels x primitives above which a scene is listed
 *                        as pending rather than rendered (default 2e10 for
 *                        naive, unlimited otherwise)
 *   RTLAB_CONFORMANCE_OUT  folder to write the renders to (optional)
 */
#define _XOPEN_SOURCE 700
#include <ftw.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "image/image.h"
#include "rtlab.h"

static const char *root;
static const char *accel;
static const char *out_dir;
static double max_cost;
static int failures, passes, pending;

typedef struct metrics {
    double mae, off_pct, psnr;
} metrics;

static unsigned char *read_png(const char *path, int *w, int *h)
{
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&img, path))
        return NULL;
    img.format = PNG_FORMAT_RGB;
    unsigned char *buf = malloc(PNG_IMAGE_SIZE(img));
    if (!buf || !png_image_finish_read(&img, NULL, buf, 0, NULL)) {
        free(buf);
        png_image_free(&img);
        return NULL;
    }
    *w = (int)img.width;
    *h = (int)img.height;
    return buf;
}

static metrics compare(const float *ours, const unsigned char *ref, size_t npixels)
{
    double sum = 0, sq = 0;
    size_t off = 0;
    for (size_t i = 0; i < npixels; i++) {
        int worst = 0;
        for (int c = 0; c < 3; c++) {
            int d = abs((int)rtl_to_byte(ours[3 * i + c]) - (int)ref[3 * i + c]);
            sum += d;
            sq += (double)d * d;
            if (d > worst)
                worst = d;
        }
        off += worst > 8;
    }
    double mse = sq / (3.0 * npixels);
    return (metrics){sum / (3.0 * npixels), 100.0 * off / npixels,
                     mse > 0 ? 10 * log10(255.0 * 255.0 / mse) : INFINITY};
}

static void check_camera(rtl_scene *s, int cam, const char *scene_path, const char *rel_dir, rtl_settings *st)
{
    char ref[8192];
    const char *name = rtl_scene_camera_image_name(s, cam);
    snprintf(ref, sizeof ref, "%s/ref/%s%s%s", root, rel_dir, *rel_dir ? "/" : "", name);
    int w, h;
    unsigned char *want = read_png(ref, &w, &h);
    if (!want) {
        printf("FAIL  %-40s no reference image %s\n", scene_path + strlen(root) + 1, ref);
        failures++;
        return;
    }
    rtl_image *img = rtl_render(s, cam, st);
    if (!img || w != rtl_image_width(img) || h != rtl_image_height(img)) {
        printf("FAIL  %-40s %s\n", name, img ? "size differs from the reference" : rtl_get_error_message());
        failures++;
    } else {
        metrics m = compare(rtl_image_data(img), want, (size_t)w * h);
        int ok = m.mae <= 1.0 && m.off_pct <= 1.0;
        printf("%s  %-40s MAE %6.3f  off>8 %6.2f%%  PSNR %6.2f dB  render %8.1f ms\n", ok ? "ok  " : "FAIL",
               name, m.mae, m.off_pct, m.psnr, rtl_image_render_ms(img));
        ok ? passes++ : failures++;
        if (out_dir) {
            char out[4096];
            snprintf(out, sizeof out, "%s/%s", out_dir, name);
            rtl_image_write(img, out);
        }
    }
    rtl_image_release(img);
    free(want);
}

static int visit(const char *path, const struct stat *sb, int type, struct FTW *ftw)
{
    (void)sb;
    size_t n = strlen(path);
    if (type != FTW_F || n < 5 || strcmp(path + n - 5, ".json"))
        return 0;
    if (strstr(path + strlen(root), "/ref/"))
        return 0;
    char rel_dir[4096];
    snprintf(rel_dir, sizeof rel_dir, "%.*s", ftw->base > (int)strlen(root) + 1 ? ftw->base - (int)strlen(root) - 2 : 0,
             path + strlen(root) + 1);
    rtl_scene *s = rtl_scene_load(path);
    if (!s) {
        printf("FAIL  %-40s %s\n", path + strlen(root) + 1, rtl_get_error_message());
        failures++;
        return 0;
    }
    rtl_settings *st = rtl_settings_new();
    if (rtl_settings_set(st, "accel", accel)) {
        fprintf(stderr, "conformance: %s\n", rtl_get_error_message());
        exit(1);
    }
    for (int c = 0; c < rtl_scene_camera_count(s); c++) {
        double cost = (double)rtl_scene_camera_width(s, c) * rtl_scene_camera_height(s, c) *
                      (double)rtl_scene_primitive_count(s);
        if (cost > max_cost) {
            printf("pend  %-40s %.1e pixel-primitives is over RTLAB_MAX_COST for accel %s\n",
                   rtl_scene_camera_image_name(s, c), cost, accel);
            pending++;
            continue;
        }
        check_camera(s, c, path, rel_dir, st);
        fflush(stdout);
    }
    rtl_settings_release(st);
    rtl_scene_release(s);
    return 0;
}

int main(void)
{
    root = getenv("RTLAB_COURSE_SCENES");
    if (!root || !*root)
        root = getenv("RTLAB_COURSE_SCENES_DEFAULT");
    if (!root || !*root) {
        printf("SKIP: RTLAB_COURSE_SCENES is not set; point it at the course scenes (e.g. ../shared/scenes/course/hw1)\n");
        return 77;
    }
    struct stat sb;
    if (stat(root, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        printf("SKIP: RTLAB_COURSE_SCENES=%s is not a folder; the course scenes are absent\n", root);
        return 77;
    }
    accel = getenv("RTLAB_ACCEL") ? getenv("RTLAB_ACCEL") : "naive";
    out_dir = getenv("RTLAB_CONFORMANCE_OUT");
    const char *mc = getenv("RTLAB_MAX_COST");
    max_cost = mc ? atof(mc) : !strcmp(accel, "naive") ? 2e10 : INFINITY;
    printf("conformance: scenes under %s, accel %s\n", root, accel);
    if (nftw(root, visit, 16, FTW_PHYS) != 0) {
        perror(root);
        return 1;
    }
    printf("conformance: %d passed, %d failed, %d pending\n", passes, failures, pending);
    return failures ? 1 : 0;
}
