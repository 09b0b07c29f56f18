#include "parse/scene_json.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "materials/bsdf.h"
#include "parse/brdfs.h"
#include "parse/json_read.h"
#include "parse/objects.h"
#include "parse/textures.h"
#include "parse/ply.h"
#include "parse/transforms.h"
#include "util/error.h"
#include "util/file.h"

/* Defaults for keys a scene may leave out; docs/scene-format.md explains
 * each (they are the values that reproduce the course's reference images). */
#define DEFAULT_MAX_DEPTH 6
#define DEFAULT_SHADOW_EPS RTL_R(1e-3)
#define DEFAULT_ISECT_EPS RTL_R(1e-6)
#define DEFAULT_PHONG RTL_R(1.0)
#define MAX_SCENE_BYTES ((size_t)1 << 30)
#define MAX_IMAGE_SIDE 32768
#define MAX_IMAGE_PIXELS ((long long)1 << 28)
#define MAX_SAMPLES 1048576

/* ---- scene parameters, cameras, lights -------------------------------- */

static int parse_parameters(rtl_json *p, const cJSON *sc)
{
    struct rtl_scene *s = p->s;
    const rtl_real shadow = DEFAULT_SHADOW_EPS, isect = DEFAULT_ISECT_EPS;
    const rtl_vec3 black = v3(0, 0, 0);
    s->max_depth = DEFAULT_MAX_DEPTH;
    const cJSON *md = rtl_json_key(sc, "MaxRecursionDepth");
    long long depth;
    if (md && !rtl_json_get_ints(p, md, "Scene.MaxRecursionDepth", &depth, 1, 0, 1000))
        return 0;
    if (md)
        s->max_depth = (int)depth;
    return rtl_json_get_vec3(p, sc, "Scene", "BackgroundColor", &s->background, &black) &&
           rtl_json_get_float(p, sc, "Scene", "ShadowRayEpsilon", &s->shadow_eps, &shadow) &&
           rtl_json_get_float(p, sc, "Scene", "IntersectionTestEpsilon", &s->isect_eps, &isect);
}

/* _id, ImageResolution and ImageName: what the camera produces. */
static int parse_camera_image(const rtl_json *p, const cJSON *c, const char *path, rtl_camera *cam, long long res[2])
{
    const cJSON *id = rtl_json_key(c, "_id");
    char buf[64];
    const char *text = id ? rtl_json_scalar_text(id, buf, sizeof buf) : NULL;
    snprintf(cam->id, sizeof cam->id, "%s", text ? text : "");
    rtl_json_path sub;
    rtl_json_join(sub, path, "ImageResolution");
    const cJSON *ri = rtl_json_key(c, "ImageResolution");
    if (!ri)
        return rtl_json_fail(p, sub, "missing required key");
    if (!rtl_json_get_ints(p, ri, sub, res, 2, 1, MAX_IMAGE_SIDE))
        return 0;
    if (res[0] * res[1] > MAX_IMAGE_PIXELS)
        return rtl_json_fail(p, sub, "%lldx%lld pixels is more than the limit of %lld", res[0], res[1],
                             MAX_IMAGE_PIXELS);
    const char *image = rtl_json_string(p, c, path, "ImageName", 1);
    if (!image)
        return 0;
    rtl_json_join(sub, path, "ImageName");
    if (!rtl_camera_set_image_name(cam, image))
        return rtl_json_fail(p, sub, "'%s' leaves no usable file name", image);
    return 1;
}

/* The gaze form's window (left right bottom top). */
static int near_plane(const rtl_json *p, const cJSON *c, const char *path, rtl_real lrbt[4])
{
    rtl_json_path sub;
    rtl_json_join(sub, path, "NearPlane");
    const cJSON *np = rtl_json_key(c, "NearPlane");
    double d[4];
    if (!np)
        return rtl_json_fail(p, sub, "missing required key");
    if (!rtl_json_numbers(p, np, sub, d, 4))
        return 0;
    if (!(d[0] < d[1] && d[2] < d[3]))
        return rtl_json_fail(p, sub, "expected left < right and bottom < top");
    for (int i = 0; i < 4; i++)
        lrbt[i] = (rtl_real)d[i];
    return 1;
}

/* NumSamples, and the thin lens (ApertureSize, FocusDistance): what
 * sampled rendering reads of a camera. */
static int parse_lens(rtl_json *p, const cJSON *c, const char *path, rtl_camera *cam)
{
    rtl_json_path sub;
    const cJSON *ns = rtl_json_key(c, "NumSamples");
    long long n = 1;
    rtl_json_join(sub, path, "NumSamples");
    if (ns && !rtl_json_get_ints(p, ns, sub, &n, 1, 1, MAX_SAMPLES))
        return 0;
    cam->num_samples = (int)n;
    const rtl_real zero = RTL_R(0.0);
    if (!rtl_json_get_float(p, c, path, "ApertureSize", &cam->aperture, &zero) ||
        !rtl_json_get_float(p, c, path, "FocusDistance", &cam->focus, &zero))
        return 0;
    if (!(cam->aperture >= 0))
        return rtl_json_join(sub, path, "ApertureSize"), rtl_json_fail(p, sub, "must not be negative");
    if (cam->aperture > 0 && !(cam->focus > 0))
        return rtl_json_join(sub, path, "FocusDistance"),
               rtl_json_fail(p, sub, "%s (an aperture needs a focus distance)",
                             rtl_json_key(c, "FocusDistance") ? "must be positive" : "missing required key");
    return 1;
}

/* One Tonemap: TMO, TMOOptions "key burn", Saturation (1), Gamma (2.2),
 * Extension ("_" + the operator's name in lower case + ".png"). */
static int parse_tonemap(rtl_json *p, const cJSON *t, const char *path, rtl_tonemap *tm)
{
    static const char *const known[] = {"TMO", "TMOOptions", "Saturation", "Gamma", "Extension", NULL};
    if (!rtl_json_expect_object(p, t, path) || !rtl_json_check_keys(p, t, path, "Tonemap", known))
        return 0;
    const char *tmo = rtl_json_string(p, t, path, "TMO", 1), *ext = rtl_json_string(p, t, path, "Extension", 0);
    if (!tmo)
        return 0;
    rtl_json_path sub;
    int k = 0;
    while (k < RTL_TMOS && strcmp(rtl_tmo_names[k], tmo))
        k++;
    if (k == RTL_TMOS)
        return rtl_json_join(sub, path, "TMO"),
               rtl_json_fail(p, sub, "unknown tone map '%s' (valid: Photographic, Filmic, ACES)", tmo);
    tm->tmo = (rtl_tmo)k;
    double opt[2];
    const cJSON *o = rtl_json_key(t, "TMOOptions");
    rtl_json_join(sub, path, "TMOOptions");
    if (!o)
        return rtl_json_fail(p, sub, "missing required key (the key and the burn percentage, \"0.18 1\")");
    if (!rtl_json_numbers(p, o, sub, opt, 2))
        return 0;
    if (!(opt[0] > 0) || !(opt[1] >= 0 && opt[1] <= 100))
        return rtl_json_fail(p, sub, "the key must be positive and the burn percentage in 0..100");
    tm->key = (rtl_real)opt[0], tm->burn = (rtl_real)opt[1];
    const rtl_real one = RTL_R(1.0), gamma = RTL_R(2.2);
    if (!rtl_json_get_float(p, t, path, "Saturation", &tm->saturation, &one) ||
        !rtl_json_get_float(p, t, path, "Gamma", &tm->gamma, &gamma))
        return 0;
    if (!(tm->gamma > 0))
        return rtl_json_join(sub, path, "Gamma"), rtl_json_fail(p, sub, "must be positive");
    if (ext && (strchr(ext, '/') || strlen(ext) >= sizeof tm->extension || !strchr(ext, '.')))
        return rtl_json_join(sub, path, "Extension"),
               rtl_json_fail(p, sub, "'%s' is not a file suffix (as \"_phot.png\")", ext);
    if (ext)
        snprintf(tm->extension, sizeof tm->extension, "%s", ext);
    else {
        snprintf(tm->extension, sizeof tm->extension, "_%s.png", rtl_tmo_names[k]);
        for (char *c = tm->extension; *c; c++)
            *c = (char)(*c >= 'A' && *c <= 'Z' ? *c - 'A' + 'a' : *c);
    }
    return 1;
}

static int parse_tonemaps(rtl_json *p, const cJSON *c, const char *path, rtl_camera *cam)
{
    const cJSON *list = rtl_json_key(c, "Tonemap");
    int n = rtl_json_count(list), i = 0;
    rtl_json_path sub;
    rtl_json_join(sub, path, "Tonemap");
    if (n > RTL_CAMERA_TONEMAPS)
        return rtl_json_fail(p, sub, "%d tone maps (rtlab writes at most %d a camera)", n, RTL_CAMERA_TONEMAPS);
    RTL_JSON_EACH(list, t)
    {
        rtl_json_path item;
        rtl_json_item_path(item, path, "Tonemap", list, i);
        if (!parse_tonemap(p, t, item, &cam->tonemaps[i]))
            return 0;
        cam->ntonemaps = ++i;
    }
    return 1;
}

/* RendererParams: words joined by spaces (or a list of them), each
 * switching one estimator on. */
static int parse_renderer_params(rtl_json *p, const cJSON *v, const char *path, rtl_path_options *o)
{
    static const char *const words[] = {"ImportanceSampling", "NextEventEstimation", "MIS_BALANCE", "MIS_POWER",
                                        "RussianRoulette", NULL};
    char text[256] = "";
    if (cJSON_IsString(v))
        snprintf(text, sizeof text, "%s", v->valuestring);
    else if (cJSON_IsArray(v)) {
        RTL_JSON_EACH(v, w)
        {
            if (!cJSON_IsString(w))
                return rtl_json_fail(p, path, "expected words (\"NextEventEstimation ImportanceSampling\")");
            snprintf(text + strlen(text), sizeof text - strlen(text), "%s ", w->valuestring);
        }
    } else if (!cJSON_IsNull(v))
        return rtl_json_fail(p, path, "expected words (\"NextEventEstimation ImportanceSampling\")");
    for (char *w = text, *end; *w; w = end) {
        w += strspn(w, " \t\n,");
        if (!*w)
            break;
        end = w + strcspn(w, " \t\n,");
        if (*end)
            *end++ = '\0';
        int k = 0;
        while (words[k] && strcmp(words[k], w))
            k++;
        switch (k) {
        case 0: o->importance = 1; break;
        case 1: o->nee = 1; break;
        case 2: o->mis = RTL_MIS_BALANCE; break;
        case 3: o->mis = RTL_MIS_POWER; break;
        case 4: o->roulette = 1; break;
        default:
            return rtl_json_fail(p, path,
                                 "unknown '%s' (valid: ImportanceSampling, NextEventEstimation, MIS_BALANCE, "
                                 "MIS_POWER, RussianRoulette)", w);
        }
    }
    return 1;
}

/* Renderer (RayTracing, the default, or PathTracing) and the path
 * tracer's keys, which only a path-tracing camera may have. */
static int parse_renderer(rtl_json *p, const cJSON *c, const char *path, rtl_camera *cam)
{
    rtl_json_path sub;
    const char *r = rtl_json_string(p, c, path, "Renderer", 0);
    if (!r && rtl_json_key(c, "Renderer"))
        return 0;
    rtl_json_join(sub, path, "Renderer");
    if (r && strcmp(r, "RayTracing") && strcmp(r, "PathTracing"))
        return rtl_json_fail(p, sub, "unknown renderer '%s' (valid: RayTracing, PathTracing)", r);
    cam->path_tracing = r && !strcmp(r, "PathTracing");
    static const char *const keys[] = {"RendererParams", "MinRecursionDepth", "SplittingFactor", "SampleMaxVal", NULL};
    for (const char *const *k = keys; !cam->path_tracing && *k; k++)
        if (rtl_json_key(c, *k))
            return rtl_json_join(sub, path, *k), rtl_json_fail(p, sub, "only a PathTracing camera's (Renderer)");
    rtl_path_options *o = &cam->path;
    *o = (rtl_path_options){.splitting = 1};
    const cJSON *params = rtl_json_key(c, "RendererParams");
    rtl_json_join(sub, path, "RendererParams");
    if (params && !parse_renderer_params(p, params, sub, o))
        return 0;
    long long n = 0;
    const cJSON *v = rtl_json_key(c, "MinRecursionDepth");
    rtl_json_join(sub, path, "MinRecursionDepth");
    if (v && !rtl_json_get_ints(p, v, sub, &n, 1, 0, 1000))
        return 0;
    o->min_depth = (int)n;
    n = 1;
    v = rtl_json_key(c, "SplittingFactor");
    rtl_json_join(sub, path, "SplittingFactor");
    if (v && !rtl_json_get_ints(p, v, sub, &n, 1, 1, 1024))
        return 0;
    o->splitting = (int)n;
    const rtl_real none = RTL_R(0.0);
    if (!rtl_json_get_float(p, c, path, "SampleMaxVal", &o->max_val, &none))
        return 0;
    if (!(o->max_val >= 0))
        return rtl_json_join(sub, path, "SampleMaxVal"), rtl_json_fail(p, sub, "must not be negative");
    return 1;
}

static int parse_camera(rtl_json *p, const cJSON *c, const char *path, rtl_camera *cam)
{
    static const char *const known[] = {"_id",       "_type",           "Position",  "Gaze", "Up",   "NearPlane",
                                        "NearDistance", "ImageResolution", "ImageName", "GazePoint", "FovY",
                                        "Transformations", "NumSamples", "ApertureSize", "FocusDistance", "Tonemap",
                                        "Renderer", "RendererParams", "MinRecursionDepth", "SplittingFactor",
                                        "SampleMaxVal", NULL};
    long long res[2] = {0, 0};
    if (!rtl_json_expect_object(p, c, path) || !rtl_json_check_keys(p, c, path, "Camera", known) ||
        !parse_camera_image(p, c, path, cam, res))
        return 0;
    rtl_vec3 pos = v3(0, 0, 0), up = pos, at = pos, gaze = pos;
    rtl_real dist = 0, fovy = 0, lrbt[4];
    rtl_mat4 m;
    rtl_json_path sub;
    if (!rtl_json_get_vec3(p, c, path, "Position", &pos, NULL) || !rtl_json_get_vec3(p, c, path, "Up", &up, NULL) ||
        !rtl_json_get_float(p, c, path, "NearDistance", &dist, NULL) || !rtl_parse_transform_matrix(p, c, path, &m))
        return 0;
    if (!(dist > 0))
        return rtl_json_join(sub, path, "NearDistance"), rtl_json_fail(p, sub, "must be positive");
    /* A camera's transformations move its position (and gaze point) as
     * points and its gaze and up as directions. */
    pos = rtl_mat4_point(&m, pos), up = rtl_mat4_dir(&m, up);
    const char *type = rtl_json_string(p, c, path, "_type", 0);
    int ok;
    if (type && !strcmp(type, "lookAt")) {
        if (!rtl_json_get_vec3(p, c, path, "GazePoint", &at, NULL) ||
            !rtl_json_get_float(p, c, path, "FovY", &fovy, NULL))
            return 0;
        if (!(fovy > 0 && fovy < 180))
            return rtl_json_join(sub, path, "FovY"), rtl_json_fail(p, sub, "must be between 0 and 180 degrees");
        ok = rtl_camera_init_look_at(cam, pos, rtl_mat4_point(&m, at), up, fovy, dist, (int)res[0], (int)res[1]);
    } else if (type || (!type && rtl_json_key(c, "_type"))) {
        rtl_json_join(sub, path, "_type");
        return type ? rtl_json_fail(p, sub, "unknown camera type '%s' (valid: lookAt)", type) : 0;
    } else {
        if (!rtl_json_get_vec3(p, c, path, "Gaze", &gaze, NULL) || !near_plane(p, c, path, lrbt))
            return 0;
        ok = rtl_camera_init_gaze(cam, pos, rtl_mat4_dir(&m, gaze), up, lrbt, dist, (int)res[0], (int)res[1]);
    }
    if (!ok)
        return rtl_json_fail(p, path, "gaze and up must be non-zero and not parallel");
    return parse_lens(p, c, path, cam) && parse_tonemaps(p, c, path, cam) && parse_renderer(p, c, path, cam);
}

static int parse_cameras(rtl_json *p, const cJSON *sc)
{
    const cJSON *cams = rtl_json_key(sc, "Cameras");
    const cJSON *list = cams ? rtl_json_key(cams, "Camera") : NULL;
    int n = rtl_json_count(list);
    if (cams && (!rtl_json_expect_object(p, cams, "Scene.Cameras") ||
                 !rtl_json_check_keys(p, cams, "Scene.Cameras", "Cameras", (const char *const[]){"Camera", NULL})))
        return 0;
    if (n == 0)
        return rtl_json_fail(p, "Scene.Cameras.Camera", "missing required key (a scene needs a camera)");
    if (!(p->s->cameras = calloc((size_t)n, sizeof *p->s->cameras)))
        return rtl_json_oom(p, "Scene.Cameras");
    int i = 0;
    RTL_JSON_EACH(list, c)
    {
        rtl_json_path path;
        rtl_json_item_path(path, "Scene.Cameras", "Camera", list, i);
        if (!parse_camera(p, c, path, &p->s->cameras[i]))
            return 0;
        p->s->ncameras = ++i;
    }
    return 1;
}

/* Every light under Scene.Lights into one table, kind by kind in the
 * light registry's order (lights/light.h), each kind's elements in the
 * file's order, each read by its kind. */
static int parse_light_table(rtl_json *p, const cJSON *lights)
{
    struct rtl_scene *s = p->s;
    int n = 0;
    for (int t = 0; t < rtl_light_type_count(); t++)
        if (!(rtl_light_type_at(t)->flags & RTL_LIGHT_OBJECT))
            n += rtl_json_count(rtl_json_key(lights, rtl_light_type_at(t)->key));
    if (n && !(s->lights = calloc((size_t)n, sizeof *s->lights)))
        return rtl_json_oom(p, "Scene.Lights");
    for (int t = 0; t < rtl_light_type_count(); t++) {
        const rtl_light_type *type = rtl_light_type_at(t);
        if (type->flags & RTL_LIGHT_OBJECT)
            continue; /* made from objects (parse/objects.c) */
        const cJSON *list = rtl_json_key(lights, type->key);
        int i = 0;
        RTL_JSON_EACH(list, l)
        {
            rtl_json_path path;
            rtl_json_item_path(path, "Scene.Lights", type->key, list, i++);
            rtl_light *light = &s->lights[s->nlights];
            light->type = type;
            if (!type->parse(p, l, path, light))
                return 0;
            s->nlights++;
            s->ninfinite += !!type->escaped;
        }
    }
    s->light_dims = rtl_lights_index(s->lights, s->nlights);
    return 1;
}

static int parse_lights(rtl_json *p, const cJSON *sc)
{
    enum { MAX_KEYS = 16 };
    const char *known[MAX_KEYS + 2] = {"AmbientLight"};
    int nk = 1;
    for (int t = 0; t < rtl_light_type_count() && nk < MAX_KEYS; t++)
        if (!(rtl_light_type_at(t)->flags & RTL_LIGHT_OBJECT))
            known[nk++] = rtl_light_type_at(t)->key;
    known[nk] = NULL;
    struct rtl_scene *s = p->s;
    const rtl_vec3 black = v3(0, 0, 0);
    const cJSON *lights = rtl_json_key(sc, "Lights");
    if (!lights) {
        s->ambient_light = black;
        return 1;
    }
    if (!rtl_json_expect_object(p, lights, "Scene.Lights") ||
        !rtl_json_check_keys(p, lights, "Scene.Lights", "Lights", known) ||
        !rtl_json_get_vec3(p, lights, "Scene.Lights", "AmbientLight", &s->ambient_light, &black))
        return 0;
    return parse_light_table(p, lights);
}

/* ---- materials -------------------------------------------------------- */

/* Roughness: glossy reflection. */
static int parse_roughness(rtl_json *p, const cJSON *m, const char *path, rtl_material *mat)
{
    const rtl_real zero = RTL_R(0.0);
    rtl_json_path sub;
    rtl_json_join(sub, path, "Roughness");
    if (!rtl_json_get_float(p, m, path, "Roughness", &mat->roughness, &zero))
        return 0;
    /* A Blinn-Phong material reflects no rays, so its roughness has
     * nothing to change, as its MirrorReflectance has not. */
    if (!(mat->roughness >= 0))
        return rtl_json_fail(p, sub, "must not be negative");
    return 1;
}

static int parse_material(rtl_json *p, const cJSON *m, const char *path, rtl_material *mat)
{
    static const char *const known[] = {"_id",           "_type",           "AmbientReflectance",
                                        "DiffuseReflectance", "SpecularReflectance", "PhongExponent",
                                        "MirrorReflectance",  "RefractionIndex",     "AbsorptionIndex",
                                        "AbsorptionCoefficient", "Roughness", "_BRDF", NULL};
    const rtl_vec3 black = v3(0, 0, 0);
    const rtl_real phong = DEFAULT_PHONG, one = RTL_R(1.0), zero = RTL_R(0.0);
    if (!rtl_json_expect_object(p, m, path))
        return 0;
    if (!rtl_json_check_keys(p, m, path, "Material", known))
        return 0;
    const char *type = rtl_json_string(p, m, path, "_type", 0);
    if (!type && rtl_json_key(m, "_type"))
        return 0;
    mat->brdf = rtl_brdf_at(0);
    mat->specular = type ? rtl_specular_find(type) : NULL;
    if (type && !mat->specular) {
        char valid[128] = "";
        for (int i = 0; i < rtl_specular_count(); i++)
            snprintf(valid + strlen(valid), sizeof valid - strlen(valid), "%s%s", i ? ", " : "",
                     rtl_specular_at(i)->name);
        rtl_json_path sub;
        rtl_json_join(sub, path, "_type");
        return rtl_json_fail(p, sub, "unknown material type '%s' (valid: %s; none for Blinn-Phong)", type, valid);
    }
    return rtl_json_get_vec3(p, m, path, "AmbientReflectance", &mat->ambient, &black) &&
           rtl_json_get_vec3(p, m, path, "DiffuseReflectance", &mat->diffuse, &black) &&
           rtl_json_get_vec3(p, m, path, "SpecularReflectance", &mat->specular_reflectance, &black) &&
           rtl_json_get_vec3(p, m, path, "MirrorReflectance", &mat->mirror, &black) &&
           rtl_json_get_float(p, m, path, "PhongExponent", &mat->phong_exponent, &phong) &&
           rtl_json_get_float(p, m, path, "RefractionIndex", &mat->refraction_index, &one) &&
           rtl_json_get_float(p, m, path, "AbsorptionIndex", &mat->absorption_index, &zero) &&
           rtl_json_get_vec3(p, m, path, "AbsorptionCoefficient", &mat->absorption, &black) &&
           parse_roughness(p, m, path, mat) && rtl_parse_material_brdf(p, m, path, mat);
}

/* Materials keep their file order; objects refer to them by _id, which
 * material_ref() resolves against this table. */
static int parse_materials(rtl_json *p, const cJSON *sc, const cJSON **ids)
{
    const cJSON *mats = rtl_json_key(sc, "Materials");
    const cJSON *list = mats ? rtl_json_key(mats, "Material") : NULL;
    if (mats && !rtl_json_expect_object(p, mats, "Scene.Materials"))
        return 0;
    int n = rtl_json_count(list);
    if (n && !(p->s->materials = calloc((size_t)n, sizeof *p->s->materials)))
        return rtl_json_oom(p, "Scene.Materials");
    if (mats && !rtl_json_check_keys(p, mats, "Scene.Materials", "Materials", (const char *const[]){"Material", NULL}))
        return 0;
    int i = 0;
    RTL_JSON_EACH(list, m)
    {
        rtl_json_path path;
        rtl_json_item_path(path, "Scene.Materials", "Material", list, i);
        if (!parse_material(p, m, path, &p->s->materials[i]))
            return 0;
        ids[i] = rtl_json_key(m, "_id");
        p->s->nmaterials = ++i;
    }
    return 1;
}

/* ---- geometry --------------------------------------------------------- */

static int parse_vertices(rtl_json *p, const cJSON *sc)
{
    const cJSON *vd = rtl_json_key(sc, "VertexData");
    if (!vd)
        return 1;
    static const char *const known[] = {"_data", "_type", NULL};
    if (!rtl_json_expect_object(p, vd, "Scene.VertexData"))
        return 0;
    if (!rtl_json_check_keys(p, vd, "Scene.VertexData", "VertexData", known))
        return 0;
    const char *type = rtl_json_string(p, vd, "Scene.VertexData", "_type", 0);
    if (type && strcmp(type, "xyz"))
        return rtl_json_fail(p, "Scene.VertexData._type", "unknown vertex type '%s' (valid: xyz)", type);
    const char *data = rtl_json_string(p, vd, "Scene.VertexData", "_data", 1);
    if (!data)
        return 0;
    size_t cap = 0, n = 0;
    double d;
    int r;
    const char *s = data;
    rtl_real *xyz = NULL;
    while ((r = rtl_json_next_number(&s, &d)) != 0) {
        if (r < 0) {
            free(xyz);
            return rtl_json_fail(p, "Scene.VertexData._data", "value %zu is non-numeric or non-finite (a %s holds at most %g)",
                                 n + 1, RTL_REAL_NAME, (double)RTL_REAL_MAX);
        }
        if (n == cap) {
            cap = cap ? cap * 2 : 3 * 1024;
            rtl_real *g = realloc(xyz, cap * sizeof *g);
            if (!g)
                return free(xyz), rtl_json_oom(p, "Scene.VertexData._data");
            xyz = g;
        }
        xyz[n++] = (rtl_real)d;
    }
    if (n % 3) {
        free(xyz);
        return rtl_json_fail(p, "Scene.VertexData._data", "%zu numbers is not a whole number of xyz vertices", n);
    }
    if (n / 3 > UINT32_MAX / 4) {
        free(xyz);
        return rtl_json_fail(p, "Scene.VertexData._data", "too many vertices");
    }
    p->s->vertices = (rtl_vec3 *)xyz; /* rtl_vec3 is three packed floats */
    p->s->nvertices = (uint32_t)(n / 3);
    return 1;
}

/* ---- entry points ----------------------------------------------------- */

static int parse_root(rtl_json *p, const cJSON *root)
{
    static const char *const known[] = {"MaxRecursionDepth", "BackgroundColor", "ShadowRayEpsilon",
                                        "IntersectionTestEpsilon", "Cameras", "Lights", "Materials",
                                        "Transformations", "VertexData", "TexCoordData", "Textures", "Objects", "BRDFs",
                                        NULL};
    const cJSON *sc = rtl_json_key(root, "Scene");
    if (!cJSON_IsObject(root))
        return rtl_json_fail(p, "(top level)", "expected an object");
    if (!sc)
        return rtl_json_fail(p, "Scene", "missing required key");
    if (!rtl_json_expect_object(p, sc, "Scene") || !rtl_json_check_keys(p, sc, "Scene", "Scene", known))
        return 0;
    const cJSON *mats = rtl_json_key(sc, "Materials");
    int nmat = mats && cJSON_IsObject(mats) ? rtl_json_count(rtl_json_key(mats, "Material")) : 0;
    const cJSON **ids = calloc((size_t)nmat + 1, sizeof *ids);
    if (!ids)
        return rtl_json_oom(p, "Scene.Materials");
    /* Lights after textures: an environment names an image. */
    int ok = parse_parameters(p, sc) && rtl_parse_transformations(p, sc) && parse_cameras(p, sc) &&
             rtl_parse_brdfs(p, sc) && parse_materials(p, sc, ids) && parse_vertices(p, sc) &&
             rtl_parse_texcoords(p, sc) &&
             rtl_parse_textures(p, sc) && parse_lights(p, sc) && rtl_parse_objects(p, sc, ids);
    free(ids);
    return ok;
}

static int fail_json(const rtl_json *p, const char *text)
{
    const char *at = cJSON_GetErrorPtr();
    int line = 1, col = 1;
    for (const char *c = text; at && c < at && *c; c++) {
        if (*c == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
    }
    rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: line %d, column %d: invalid JSON", p->name, line, col);
    return 0;
}

static struct rtl_scene *parse_json(const char *name, const char *text, const char *base_dir,
                                     struct rtl_file_cache *cache)
{
    rtl_json p = {.name = name, .base_dir = base_dir, .file_cache = cache};
    /* Aligned: the scene keeps its cross-thread counters on lines of their own. */
    if ((p.s = aligned_alloc(_Alignof(struct rtl_scene), sizeof *p.s)))
        memset(p.s, 0, sizeof *p.s);
    if (!p.s) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory", name);
        return NULL;
    }
    snprintf(p.s->path, sizeof p.s->path, "%s", name);
    cJSON *root = cJSON_Parse(text);
    int ok = root ? parse_root(&p, root) : fail_json(&p, text);
    cJSON_Delete(root);
    rtl_parse_transforms_free(&p);
    free(p.texture_ids);
    if (ok && !(ok = rtl_scene_smooth_normals(p.s)))
        rtl_json_oom(&p, "Scene.Objects");
    if (!ok) {
        rtl_scene_destroy(p.s);
        return NULL;
    }
    rtl_json_finish_unsupported(&p);
    return p.s;
}

struct rtl_scene *rtl_scene_parse_json(const char *name, const char *text, const char *base_dir)
{
    return parse_json(name, text, base_dir, NULL);
}

struct rtl_scene *rtl_scene_read_json(const char *path) { return rtl_scene_read_json_cached(path, NULL); }

struct rtl_scene *rtl_scene_read_json_cached(const char *path, struct rtl_file_cache *cache)
{
    rtl_file_cache_next_scene(cache);
    char *text;
    size_t size;
    if (rtl_read_file(path, MAX_SCENE_BYTES, &text, &size))
        return NULL;
    size_t nul = strlen(text);
    if (nul != size) {
        free(text);
        rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: byte %zu: NUL byte in a JSON file", path, nul);
        return NULL;
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash)
        *slash = '\0';
    else
        strcpy(dir, ".");
    struct rtl_scene *s = parse_json(path, text, dir, cache);
    free(text);
    return s;
}
