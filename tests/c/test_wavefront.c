/* The wavefront render traces the recursive path's rays: the same rays,
 * each with the same answer, counted as a multiset (the order differs),
 * and the same picture, float for float (each sample sums its terms in
 * one order on both paths). Small scenes with every kind of
 * ray: glass with Beer's law, mirrors, conductors, rough conductors,
 * point and area lights with several light samples, the thin lens,
 * moving objects and instances under transforms. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fixtures.h"
#include "image/image.h"
#include "integrators/direct.h"
#include "integrators/direct_lanes.h"
#include "render/render.h"
#include "rtlab.h"
#include "scene/scene.h"
#include "util/cpu.h"

#define DEMO RTLAB_SOURCE_ROOT "/experiments/scenes/demo.json"
#define DEMO_SAMPLED RTLAB_SOURCE_ROOT "/experiments/scenes/demo_sampled.json"

/* A mesh drawn twice under transforms, one copy moving, beside glass and
 * a rough mirror, lit by a point light and an area light. */
static const char instanced_text[] =
    "{\"Scene\": {\"MaxRecursionDepth\": \"4\", \"Cameras\": {\"Camera\": {\"Position\": \"0 0 4\","
    " \"Gaze\": \"0 0 -1\", \"Up\": \"0 1 0\", \"NearPlane\": \"-0.8 0.8 -0.8 0.8\", \"NearDistance\": \"1\","
    " \"ImageResolution\": \"24 24\", \"NumSamples\": \"4\", \"ImageName\": \"i.png\"}},"
    " \"Lights\": {\"AmbientLight\": \"25 25 25\", \"PointLight\": {\"Position\": \"2 3 5\","
    " \"Intensity\": \"4000 4000 4000\"}, \"AreaLight\": {\"Position\": \"0 3 1\", \"Normal\": \"0 -1 0\","
    " \"Size\": \"1\", \"Radiance\": \"3000 3000 3000\"}},"
    " \"Materials\": {\"Material\": [{\"_id\": \"1\", \"AmbientReflectance\": \"1 1 1\","
    " \"DiffuseReflectance\": \"0.8 0.6 0.4\", \"SpecularReflectance\": \"0.5 0.5 0.5\", \"PhongExponent\": \"20\"},"
    " {\"_id\": \"2\", \"_type\": \"dielectric\", \"AmbientReflectance\": \"0 0 0\", \"DiffuseReflectance\": \"0 0 0\","
    " \"SpecularReflectance\": \"0 0 0\", \"RefractionIndex\": \"1.5\", \"AbsorptionCoefficient\": \"0.3 0.1 0.05\"},"
    " {\"_id\": \"3\", \"_type\": \"mirror\", \"MirrorReflectance\": \"0.7 0.7 0.7\", \"Roughness\": \"0.2\"}]},"
    " \"Transformations\": {\"Rotation\": {\"_id\": \"1\", \"_data\": \"40 1 1 0\"},"
    " \"Translation\": [{\"_id\": \"1\", \"_data\": \"1.2 0 0\"}, {\"_id\": \"2\", \"_data\": \"-1.2 0.3 0\"}]},"
    " \"VertexData\": {\"_data\": \"-0.5 -0.5 0  0.5 -0.5 0  0 0.5 0.3  0 0 -0.5  0 0 -1  0.8 -0.6 -1.5\"},"
    " \"Objects\": {\"Mesh\": {\"_id\": \"1\", \"Material\": \"1\", \"_shadingMode\": \"smooth\","
    " \"Faces\": {\"_data\": \"1 2 3 1 4 2 2 4 3 3 4 1\"}},"
    " \"MeshInstance\": [{\"_baseMeshId\": \"1\", \"Transformations\": \"r1 t1\"},"
    " {\"_baseMeshId\": \"1\", \"Transformations\": \"t2\", \"MotionBlur\": \"0 0.3 0\"}],"
    " \"Sphere\": [{\"Material\": \"2\", \"Center\": \"5\", \"Radius\": \"0.5\"},"
    " {\"Material\": \"3\", \"Center\": \"6\", \"Radius\": \"0.5\"}]}}}";

/* 1 for a record before b: any fixed order of the bytes will do. */
static int by_bytes(const void *a, const void *b) { return memcmp(a, b, sizeof(rtl_ray_record)); }

/* Camera 0 of s rendered at w x h on one thread, its rays in *log. */
static rtl_image *render_logged(rtl_scene *s, rtl_render_path path, int w, int h, int light_samples,
                                rtl_ray_log *log)
{
    rtl_settings *st = rtl_settings_new();
    assert_int_equal(rtl_settings_set(st, "accel", "bvh-wide"), RTL_ERROR_NONE);
    assert_int_equal(rtl_scene_commit(s, st), RTL_ERROR_NONE);
    rtl_settings_release(st);
    rtl_render_params p = {.threads = 1, .cull = RTL_CULL_PRIMARY, .stage = RTL_STAGE_GLOSSY, .max_depth = -1,
                           .spp = 3, .seed = 1, .light_samples = light_samples, .render = path, .log = log};
    rtl_image *img = rtl_image_alloc(w, h);
    rtl_counters counters = {0};
    assert_non_null(img);
    assert_int_equal(rtl_render_camera(s, s->ctx, 0, &p, img, &counters), RTL_ERROR_NONE);
    assert_false(log->failed);
    qsort(log->at, log->n, sizeof *log->at, by_bytes);
    return img;
}

/* The two paths' logs hold the same records, and (kinds > 0) that many
 * kinds of ray are among them; the images are the same floats. */
static void same_rays_and_picture(const char *path, int w, int h, int light_samples, int kinds)
{
    rtl_scene *s = rtl_scene_load(path);
    assert_non_null(s);
    rtl_ray_log rec = {0}, wave = {0};
    rtl_image *a = render_logged(s, RTL_RENDER_RECURSIVE, w, h, light_samples, &rec);
    rtl_image *b = render_logged(s, RTL_RENDER_WAVEFRONT, w, h, light_samples, &wave);
    assert_int_equal(rec.n, wave.n);
    assert_int_equal(memcmp(rec.at, wave.at, rec.n * sizeof *rec.at), 0);
    int seen[RTL_RAY_KINDS] = {0}, nkinds = 0;
    for (size_t i = 0; i < rec.n; i++)
        nkinds += !seen[rec.at[i].kind]++;
    if (kinds)
        assert_int_equal(nkinds, kinds);
    assert_memory_equal(a->data, b->data, (size_t)w * h * 3 * sizeof *a->data);
    free(rec.at), free(wave.at);
    rtl_image_release(a), rtl_image_release(b);
    rtl_scene_release(s);
}

static void wavefront_traces_the_recursive_rays_of_glass_mirrors_and_point_lights(void **state)
{
    (void)state;
    same_rays_and_picture(DEMO, 40, 30, 1, 4); /* primary, shadow, reflection, refraction */
}

static void wavefront_traces_the_recursive_rays_of_lens_motion_and_area_light_samples(void **state)
{
    (void)state;
    same_rays_and_picture(DEMO_SAMPLED, 40, 30, 3, 3); /* primary, reflection, area shadow */
}

/* One light sample a hit: a packet's hits draw their area-light points
 * together, in the sampler's lanes, before each is shaded. */
static void wavefront_traces_the_recursive_rays_of_area_light_points_drawn_together(void **state)
{
    (void)state;
    same_rays_and_picture(DEMO_SAMPLED, 40, 30, 1, 3);
}

static void wavefront_traces_the_recursive_rays_of_moving_transformed_instances(void **state)
{
    (void)state;
    same_rays_and_picture(fixture_write(fixture_dir(), "inst.json", instanced_text, strlen(instanced_text)), 24, 24,
                          2, 5);
}

/* A small random scene (seeded): a plane, a mesh of random triangles and
 * spheres, some moving, of random materials (rough or not), under point
 * lights and maybe an area light, seen through a lens or not. */
static unsigned next(unsigned *st) { return *st = *st * 1103515245u + 12345u, *st >> 8; }
static double uniform(unsigned *st, double lo, double hi) { return lo + (hi - lo) * (next(st) % 10000) / 10000.0; }

static int append(char *buf, int at, int cap, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + at, (size_t)(cap - at), fmt, ap);
    va_end(ap);
    assert_true(n >= 0 && at + n < cap);
    return at + n;
}

static const char *random_scene(unsigned seed)
{
    static char text[32768];
    enum { CAP = sizeof text, NV = 24, NS = 5 };
    unsigned st = seed;
    int at = append(text, 0, CAP, "{\"Scene\": {\"MaxRecursionDepth\": \"%u\", \"ShadowRayEpsilon\": \"1e-3\","
                    " \"Cameras\": {\"Camera\": {\"Position\": \"0 0.5 5\", \"Gaze\": \"0 -0.1 -1\","
                    " \"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1.5\","
                    " \"ImageResolution\": \"16 16\", \"NumSamples\": \"4\", \"ImageName\": \"r.png\"%s}},",
                    1 + next(&st) % 5, next(&st) % 2 ? ", \"ApertureSize\": \"0.1\", \"FocusDistance\": \"5\"" : "");
    at = append(text, at, CAP, " \"Lights\": {\"AmbientLight\": \"20 20 20\", \"PointLight\": [");
    int nl = 1 + (int)(next(&st) % 2);
    for (int i = 0; i < nl; i++)
        at = append(text, at, CAP, "%s{\"_id\": \"%d\", \"Position\": \"%.2f 4 %.2f\", \"Intensity\": \"2000 2000 2000\"}",
                    i ? ", " : "", i + 1, uniform(&st, -3, 3), uniform(&st, -1, 4));
    at = append(text, at, CAP, "]%s},", next(&st) % 2 ? ", \"AreaLight\": {\"Position\": \"0 3 0\", \"Normal\": \"0 -1 0\","
                                                        " \"Size\": \"1.5\", \"Radiance\": \"2000 2000 2000\"}" : "");
    at = append(text, at, CAP,
                " \"Materials\": {\"Material\": [{\"_id\": \"1\", \"AmbientReflectance\": \"1 1 1\","
                " \"DiffuseReflectance\": \"0.7 0.5 0.3\", \"SpecularReflectance\": \"0.4 0.4 0.4\", \"PhongExponent\": \"30\"},"
                " {\"_id\": \"2\", \"_type\": \"mirror\", \"MirrorReflectance\": \"0.8 0.8 0.8\", \"Roughness\": \"%.2f\"},"
                " {\"_id\": \"3\", \"_type\": \"conductor\", \"MirrorReflectance\": \"1 0.86 0.57\","
                " \"RefractionIndex\": \"0.37\", \"AbsorptionIndex\": \"2.82\", \"Roughness\": \"%.2f\"},"
                " {\"_id\": \"4\", \"_type\": \"dielectric\", \"AmbientReflectance\": \"0 0 0\","
                " \"DiffuseReflectance\": \"0 0 0\", \"SpecularReflectance\": \"0 0 0\", \"RefractionIndex\": \"1.5\","
                " \"AbsorptionCoefficient\": \"0.2 0.1 0.05\"}]},",
                next(&st) % 2 ? uniform(&st, 0.05, 0.5) : 0.0, next(&st) % 2 ? uniform(&st, 0.05, 0.5) : 0.0);
    at = append(text, at, CAP, " \"VertexData\": {\"_data\": \"0 -1 0");
    for (int i = 1; i < NV; i++)
        at = append(text, at, CAP, "  %.2f %.2f %.2f", uniform(&st, -2, 2), uniform(&st, -0.8, 2), uniform(&st, -3, 1));
    at = append(text, at, CAP, "\"}, \"Objects\": {\"Plane\": {\"Material\": \"1\", \"Point\": \"1\", \"Normal\": \"0 1 0\"},"
                               " \"Mesh\": {\"Material\": \"%u\", \"Faces\": {\"_data\": \"", 1 + next(&st) % 4);
    for (int i = 0; i < 6; i++)
        at = append(text, at, CAP, "%s%u %u %u", i ? " " : "", 2 + next(&st) % (NV - 1), 2 + next(&st) % (NV - 1),
                    2 + next(&st) % (NV - 1));
    at = append(text, at, CAP, "\"}}, \"Sphere\": [");
    for (int i = 0; i < NS; i++) {
        at = append(text, at, CAP, "%s{\"Material\": \"%u\", \"Center\": \"%u\", \"Radius\": \"%.2f\"", i ? ", " : "",
                    1 + next(&st) % 4, 2 + next(&st) % (NV - 1), uniform(&st, 0.2, 0.7));
        at = append(text, at, CAP, next(&st) % 3 ? "}" : ", \"MotionBlur\": \"0.3 0 0\"}");
    }
    append(text, at, CAP, "]}}}");
    return fixture_write(fixture_dir(), "random.json", text, strlen(text));
}

static void wavefront_traces_the_recursive_rays_of_random_scenes(void **state)
{
    (void)state;
    for (unsigned seed = 1; seed <= 12; seed++)
        same_rays_and_picture(random_scene(seed), 16, 16, 1 + (int)(seed % 3), 0);
}

/* Every material the course's Blinn-Phong with a specular term, so that
 * the wavefront works out its hits' direct light in lanes: two point
 * lights and an area light; one material's ks is 0 in two channels. */
static const char specular_text[] =
    "{\"Scene\": {\"MaxRecursionDepth\": \"3\", \"Cameras\": {\"Camera\": {\"Position\": \"0 0.5 5\","
    " \"Gaze\": \"0 -0.1 -1\", \"Up\": \"0 1 0\", \"NearPlane\": \"-1 1 -1 1\", \"NearDistance\": \"1.5\","
    " \"ImageResolution\": \"24 24\", \"NumSamples\": \"4\", \"ImageName\": \"s.png\"}},"
    " \"Lights\": {\"AmbientLight\": \"20 20 20\", \"PointLight\": [{\"_id\": \"1\", \"Position\": \"2 4 3\","
    " \"Intensity\": \"3000 2000 1000\"}, {\"_id\": \"2\", \"Position\": \"-3 2 -1\", \"Intensity\": \"900 900 900\"}],"
    " \"AreaLight\": {\"Position\": \"0 3 0\", \"Normal\": \"0 -1 0\", \"Size\": \"1.5\", \"Radiance\": \"2000 2000 2000\"}},"
    " \"Materials\": {\"Material\": [{\"_id\": \"1\", \"AmbientReflectance\": \"1 1 1\","
    " \"DiffuseReflectance\": \"0.7 0.5 0.3\", \"SpecularReflectance\": \"0.4 0.4 0.4\", \"PhongExponent\": \"30\"},"
    " {\"_id\": \"2\", \"AmbientReflectance\": \"0.2 0.2 0.2\", \"DiffuseReflectance\": \"0.1 0.6 0.2\","
    " \"SpecularReflectance\": \"0 0 0.9\", \"PhongExponent\": \"3.5\"}]},"
    " \"VertexData\": {\"_data\": \"0 -1 0  -1 0 -1  1 0.3 -1.5  1.5 0.8 0  -1.2 0.4 0.5\"},"
    " \"Objects\": {\"Plane\": {\"Material\": \"1\", \"Point\": \"1\", \"Normal\": \"0 1 0\"},"
    " \"Mesh\": {\"Material\": \"2\", \"Faces\": {\"_data\": \"2 3 4\"}},"
    " \"Sphere\": [{\"Material\": \"1\", \"Center\": \"4\", \"Radius\": \"0.6\"},"
    " {\"Material\": \"2\", \"Center\": \"5\", \"Radius\": \"0.4\"}]}}}";

static void wavefront_traces_the_recursive_rays_of_specular_hits_lit_in_lanes(void **state)
{
    (void)state;
    same_rays_and_picture(fixture_write(fixture_dir(), "spec.json", specular_text, strlen(specular_text)), 24, 24, 1,
                          3); /* primary, shadow, area shadow */
}

static float between(unsigned *st, float lo, float hi) { return (float)uniform(st, lo, hi); }
static rtl_vec3 unit_dir(unsigned *st)
{
    return v3_normalize(v3(between(st, -1, 1), between(st, -1, 1), between(st, -1, 1)));
}

/* rtl_direct_lanes_run gives each lane the segment and light
 * rtl_light_from queues for its hit, bit for bit, and the same lanes in
 * front, on every instruction set the CPU has: random hits, some with no
 * specular term, light points on both sides and far and near. */
static void direct_light_lanes_are_the_scalar_light_bit_for_bit(void **state)
{
    (void)state;
    struct rtl_scene sc = {.shadow_eps = 1e-3f};
    const rtl_tracer tr = {.scene = &sc, .stage = RTL_STAGE_GLOSSY, .offset = RTL_OFFSET_FIXED};
    unsigned st = 7;
    for (int round = 0; round < 64; round++) {
        rtl_direct_lanes in;
        rtl_surface s[RTL_DIRECT_LANES];
        rtl_bsdf b[RTL_DIRECT_LANES];
        memset(s, 0, sizeof s);
        rtl_vec3 at[RTL_DIRECT_LANES], e[RTL_DIRECT_LANES], w[RTL_DIRECT_LANES];
        in.eps = sc.shadow_eps, in.ks_on = 0;
        for (int k = 0; k < RTL_DIRECT_LANES; k++) {
            s[k].p = v3(between(&st, -5, 5), between(&st, -5, 5), between(&st, -5, 5));
            s[k].ng = unit_dir(&st), s[k].n = v3_normalize(v3_madd(s[k].ng, unit_dir(&st), 0.3f));
            s[k].wo = unit_dir(&st), s[k].time = between(&st, 0, 1);
            b[k] = (rtl_bsdf){.brdf = &rtl_bsdf_blinn_phong, .exponent = between(&st, 1, 200), .lobe_ks = next(&st) % 4 != 0,
                              .kd = v3(between(&st, 0, 1), between(&st, 0, 1), between(&st, 0, 1)),
                              .ks = v3(between(&st, 0, 1), between(&st, 0, 1), between(&st, 0, 1))};
            at[k] = v3_madd(s[k].p, unit_dir(&st), between(&st, 0.01f, 20));
            e[k] = v3(between(&st, 0, 5000), between(&st, 0, 5000), between(&st, 0, 5000));
            w[k] = v3(between(&st, 0, 1), between(&st, 0, 1), between(&st, 0, 1));
            const rtl_vec3 v[9] = {s[k].p, s[k].n, s[k].ng, s[k].wo, b[k].kd, b[k].ks, w[k], at[k], e[k]};
            rtl_real(*to[9])[RTL_DIRECT_LANES] = {in.p, in.n, in.ng, in.wo, in.kd, in.ks, in.weight, in.at, in.intensity};
            for (int j = 0; j < 9; j++)
                to[j][0][k] = v[j].x, to[j][1][k] = v[j].y, to[j][2][k] = v[j].z;
            in.exponent[k] = b[k].exponent, in.ks_on |= (unsigned)b[k].lobe_ks << k;
        }
        for (int isa = 0; isa < RTL_ISA_COUNT; isa++) {
            if (!rtl_cpu_has((rtl_isa)isa))
                continue;
            rtl_direct_out out;
            unsigned lanes = next(&st) & 0xffffu, front = rtl_direct_lanes_run(isa, &in, lanes, &out);
            for (int k = 0; k < RTL_DIRECT_LANES; k++) {
                rtl_queues q = {0};
                const rtl_shading h = {&tr, &q, &s[k], &b[k], 0, w[k], 1, NULL, 0, 0};
                rtl_light_from(&h, at[k], e[k], RTL_RAY_SHADOW, 0, 1, 0, NULL);
                assert_int_equal(front >> k & 1, (lanes >> k & 1) && q.shadows.n == 1);
                if (front >> k & 1) {
                    const rtl_shadow *sh = &q.shadows.at[0];
                    const float got[9] = {out.o[0][k], out.o[1][k], out.o[2][k], out.d[0][k], out.d[1][k],
                                          out.d[2][k], out.light[0][k], out.light[1][k], out.light[2][k]};
                    const float want[9] = {sh->seg.o.x, sh->seg.o.y, sh->seg.o.z, sh->seg.d.x, sh->seg.d.y,
                                           sh->seg.d.z, sh->light.x, sh->light.y, sh->light.z};
                    for (int j = 0; j < 9; j++)
                        if (memcmp(&got[j], &want[j], sizeof got[j]))
                            fail_msg("%s round %d lane %d: value %d is %.9g, alone %.9g", rtl_isa_name((rtl_isa)isa),
                                     round, k, j, got[j], want[j]);
                }
                rtl_queues_free(&q);
            }
        }
    }
}

/* The log would be vacuous if the wavefront fell back to the recursive
 * path: its camera rays come in packets, which a one-ray-at-a-time render
 * never asks for, so the box tests it counts differ. */
static void wavefront_is_taken_on_a_structure_with_packets(void **state)
{
    (void)state;
    rtl_scene *s = rtl_scene_load(DEMO);
    assert_non_null(s);
    rtl_settings *st = rtl_settings_new();
    rtl_settings_set(st, "accel", "bvh-wide");
    assert_int_equal(rtl_scene_commit(s, st), RTL_ERROR_NONE);
    rtl_settings_release(st);
    uint64_t boxes[2];
    for (int k = 0; k < 2; k++) {
        rtl_render_params p = {.threads = 1, .stats = 1, .cull = RTL_CULL_PRIMARY, .stage = RTL_STAGE_GLOSSY,
                               .max_depth = -1, .spp = 1, .seed = 1, .render = k ? RTL_RENDER_WAVEFRONT : RTL_RENDER_RECURSIVE};
        rtl_image *img = rtl_image_alloc(40, 30);
        rtl_counters c = {0};
        assert_int_equal(rtl_render_camera(s, s->ctx, 0, &p, img, &c), RTL_ERROR_NONE);
        boxes[k] = c.box_tests;
        rtl_image_release(img);
    }
    assert_true(boxes[0] != boxes[1]);
    rtl_scene_release(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_glass_mirrors_and_point_lights),
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_lens_motion_and_area_light_samples),
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_area_light_points_drawn_together),
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_moving_transformed_instances),
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_random_scenes),
        cmocka_unit_test(wavefront_traces_the_recursive_rays_of_specular_hits_lit_in_lanes),
        cmocka_unit_test(direct_light_lanes_are_the_scalar_light_bit_for_bit),
        cmocka_unit_test(wavefront_is_taken_on_a_structure_with_packets),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
