#include "parse/scene_json.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "parse/ply.h"
#include "util/error.h"
#include "util/file.h"

/* Defaults for keys a scene may leave out; docs/scene-format.md explains
 * each (they are the values that reproduce the course's reference images). */
#define DEFAULT_MAX_DEPTH 6
#define DEFAULT_SHADOW_EPS 1e-3f
#define DEFAULT_ISECT_EPS 1e-6f
#define DEFAULT_PHONG 1.0f
#define MAX_SCENE_BYTES ((size_t)1 << 30)
#define MAX_IMAGE_SIDE 32768
#define MAX_IMAGE_PIXELS ((long long)1 << 28)

typedef struct parser {
    const char *name;     /* the scene file, for messages */
    const char *base_dir; /* PLY paths are relative to it */
    struct rtl_scene *s;
    size_t tri_cap; /* capacity of s->tri_info */
    char ignored[64][96]; /* ignored key paths already warned about */
    int nignored;
} parser;

typedef char path_buf[256];

static int fail(const parser *p, const char *path, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(const parser *p, const char *path, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: %s: %s", p->name, path, msg);
    return 0;
}

static int oom(const parser *p, const char *path) { return fail(p, path, "out of memory"), 0; }

/* ---- structure -------------------------------------------------------- */

static const cJSON *key(const cJSON *obj, const char *k)
{
    const cJSON *item = cJSON_GetObjectItemCaseSensitive(obj, k);
    return cJSON_IsNull(item) ? NULL : item;
}

/* Any collection of the format may be one object or an array of them. */
static int count_of(const cJSON *item) { return !item ? 0 : cJSON_IsArray(item) ? cJSON_GetArraySize(item) : 1; }

/* out = base + "." + k, cut to fit: paths only ever go into messages. */
static void join(path_buf out, const char *base, const char *k)
{
    size_t cap = sizeof(path_buf), n = strnlen(base, cap - 1);
    memmove(out, base, n);
    if (n + 1 < cap)
        out[n++] = '.';
    size_t m = strnlen(k, cap - 1 - n);
    memcpy(out + n, k, m);
    out[n + m] = '\0';
}

/* Warns once per key path (indices dropped) about keys nothing reads. */
static void warn_unknown_keys(parser *p, const cJSON *obj, const char *path, const char *const *known)
{
    for (const cJSON *c = obj->child; c; c = c->next) {
        int found = 0;
        for (const char *const *k = known; *k && !found; k++)
            found = c->string && !strcmp(c->string, *k);
        if (found)
            continue;
        char generic[96];
        size_t n = 0;
        for (const char *q = path; *q && n + 1 < sizeof generic; q++) {
            if (*q == '[')
                while (*q && *q != ']')
                    q++;
            else
                generic[n++] = *q;
            if (!*q)
                break;
        }
        snprintf(generic + n, sizeof generic - n, ".%s", c->string ? c->string : "?");
        int seen = 0;
        for (int i = 0; i < p->nignored && !seen; i++)
            seen = !strcmp(p->ignored[i], generic);
        if (seen)
            continue;
        if (p->nignored < (int)(sizeof p->ignored / sizeof p->ignored[0]))
            strcpy(p->ignored[p->nignored++], generic);
        rtl_scene_warn(p->s, "%s: %s.%s: ignored (not used by the renderer)", p->name, path, c->string);
    }
}

static int expect_object(const parser *p, const cJSON *item, const char *path)
{
    return cJSON_IsObject(item) ? 1 : fail(p, path, "expected an object");
}

/* ---- numbers ---------------------------------------------------------- */

/* Next whitespace-separated token of *s as a double: 1 parsed, 0 at the
 * end, -1 for a token that is not a finite number. */
static int next_number(const char **s, double *out)
{
    while (**s == ' ' || **s == '\t' || **s == '\n' || **s == '\r')
        (*s)++;
    if (!**s)
        return 0;
    char *end;
    errno = 0;
    *out = strtod(*s, &end);
    int ok = end != *s && (*end == '\0' || *end == ' ' || *end == '\t' || *end == '\n' || *end == '\r');
    while (**s && **s != ' ' && **s != '\t' && **s != '\n' && **s != '\r')
        (*s)++;
    return ok && isfinite(*out) ? 1 : -1;
}

/* A string item, or a number item written into buf; NULL for anything else. */
static const char *scalar_text(const cJSON *item, char *buf, size_t cap)
{
    if (cJSON_IsString(item))
        return item->valuestring;
    if (cJSON_IsNumber(item)) {
        snprintf(buf, cap, "%.17g", item->valuedouble);
        return buf;
    }
    return NULL;
}

static const char *number_text(const parser *p, const cJSON *item, const char *path, char *buf, size_t cap)
{
    const char *s = scalar_text(item, buf, cap);
    if (!s)
        fail(p, path, "expected a string of numbers");
    return s;
}

/* Exactly n finite numbers. */
static int numbers(const parser *p, const cJSON *item, const char *path, double *out, int n)
{
    char buf[64];
    const char *s = number_text(p, item, path, buf, sizeof buf);
    if (!s)
        return 0;
    int got = 0, r;
    double d;
    while ((r = next_number(&s, &d)) != 0) {
        if (r < 0)
            return fail(p, path, "non-numeric or non-finite value in \"%.40s\"", item->valuestring ? item->valuestring : buf);
        if (got < n)
            out[got] = d;
        got++;
    }
    return got == n ? 1 : fail(p, path, "expected %d number%s, found %d", n, n == 1 ? "" : "s", got);
}

/* n numbers at obj[k]; when the key is absent, dflt (NULL: it is required). */
static int get_numbers(const parser *p, const cJSON *obj, const char *base, const char *k, double *out, int n,
                       const double *dflt)
{
    path_buf path;
    join(path, base, k);
    const cJSON *item = key(obj, k);
    if (item)
        return numbers(p, item, path, out, n);
    if (!dflt)
        return fail(p, path, "missing required key");
    memcpy(out, dflt, (size_t)n * sizeof *out);
    return 1;
}

static int get_vec3(const parser *p, const cJSON *obj, const char *base, const char *k, rtl_vec3 *out,
                    const rtl_vec3 *dflt)
{
    double d[3], def[3] = {dflt ? dflt->x : 0, dflt ? dflt->y : 0, dflt ? dflt->z : 0};
    if (!get_numbers(p, obj, base, k, d, 3, dflt ? def : NULL))
        return 0;
    *out = v3((float)d[0], (float)d[1], (float)d[2]);
    return 1;
}

static int get_float(const parser *p, const cJSON *obj, const char *base, const char *k, float *out,
                     const float *dflt)
{
    double d, def = dflt ? *dflt : 0;
    if (!get_numbers(p, obj, base, k, &d, 1, dflt ? &def : NULL))
        return 0;
    *out = (float)d;
    return 1;
}

/* Whole numbers in [lo, hi]: an index or a count, never "1.5". */
static int get_ints(const parser *p, const cJSON *item, const char *path, long long *out, int n, long long lo,
                    long long hi)
{
    double d[4];
    if (!numbers(p, item, path, d, n))
        return 0;
    for (int i = 0; i < n; i++) {
        if (d[i] != floor(d[i]))
            return fail(p, path, "expected a whole number, found %g", d[i]);
        if (d[i] < (double)lo || d[i] > (double)hi)
            return fail(p, path, "%g out of range (%lld..%lld)", d[i], lo, hi);
        out[i] = (long long)d[i];
    }
    return 1;
}

/* A 1-based reference into VertexData, returned 0-based. */
static int vertex_ref(const parser *p, const cJSON *obj, const char *base, const char *k, uint32_t *out)
{
    path_buf path;
    join(path, base, k);
    const cJSON *item = key(obj, k);
    if (!item)
        return fail(p, path, "missing required key");
    if (p->s->nvertices == 0)
        return fail(p, path, "refers to a vertex but VertexData is empty");
    long long i;
    if (!get_ints(p, item, path, &i, 1, 1, p->s->nvertices))
        return 0;
    *out = (uint32_t)(i - 1);
    return 1;
}

static const char *string_of(const parser *p, const cJSON *obj, const char *base, const char *k, int required)
{
    path_buf path;
    join(path, base, k);
    const cJSON *item = key(obj, k);
    if (!item) {
        if (required)
            fail(p, path, "missing required key");
        return NULL;
    }
    if (!cJSON_IsString(item)) {
        fail(p, path, "expected a string");
        return NULL;
    }
    return item->valuestring;
}

/* ---- scene parameters, cameras, lights, materials --------------------- */

static int parse_parameters(parser *p, const cJSON *sc)
{
    struct rtl_scene *s = p->s;
    const float shadow = DEFAULT_SHADOW_EPS, isect = DEFAULT_ISECT_EPS;
    const rtl_vec3 black = v3(0, 0, 0);
    s->max_depth = DEFAULT_MAX_DEPTH;
    const cJSON *md = key(sc, "MaxRecursionDepth");
    long long depth;
    if (md && !get_ints(p, md, "Scene.MaxRecursionDepth", &depth, 1, 0, 1000))
        return 0;
    if (md)
        s->max_depth = (int)depth;
    return get_vec3(p, sc, "Scene", "BackgroundColor", &s->background, &black) &&
           get_float(p, sc, "Scene", "ShadowRayEpsilon", &s->shadow_eps, &shadow) &&
           get_float(p, sc, "Scene", "IntersectionTestEpsilon", &s->isect_eps, &isect);
}

static int parse_camera(parser *p, const cJSON *c, const char *path, rtl_camera *cam)
{
    static const char *const known[] = {"_id",          "_type",     "Position",        "Gaze",
                                        "Up",           "NearPlane", "NearDistance",    "ImageResolution",
                                        "ImageName",    "GazePoint", "FovY",            NULL};
    if (!expect_object(p, c, path))
        return 0;
    warn_unknown_keys(p, c, path, known);
    const cJSON *id = key(c, "_id");
    snprintf(cam->id, sizeof cam->id, "%s", cJSON_IsString(id) ? id->valuestring : "");
    path_buf sub;
    long long res[2] = {0, 0};
    join(sub, path, "ImageResolution");
    const cJSON *ri = key(c, "ImageResolution");
    if (!ri)
        return fail(p, sub, "missing required key");
    if (!get_ints(p, ri, sub, res, 2, 1, MAX_IMAGE_SIDE))
        return 0;
    if (res[0] * res[1] > MAX_IMAGE_PIXELS)
        return fail(p, sub, "%lldx%lld pixels is more than the limit of %lld", res[0], res[1], MAX_IMAGE_PIXELS);
    const char *image = string_of(p, c, path, "ImageName", 1);
    if (!image)
        return 0;
    join(sub, path, "ImageName");
    if (!rtl_camera_set_image_name(cam, image))
        return fail(p, sub, "'%s' leaves no usable file name", image);

    rtl_vec3 pos = v3(0, 0, 0), up = pos;
    float dist = 0;
    if (!get_vec3(p, c, path, "Position", &pos, NULL) || !get_vec3(p, c, path, "Up", &up, NULL) ||
        !get_float(p, c, path, "NearDistance", &dist, NULL))
        return 0;
    if (!(dist > 0))
        return join(sub, path, "NearDistance"), fail(p, sub, "must be positive");
    const char *type = string_of(p, c, path, "_type", 0);
    int ok;
    if (type && !strcmp(type, "lookAt")) {
        rtl_vec3 at = v3(0, 0, 0);
        float fovy = 0;
        if (!get_vec3(p, c, path, "GazePoint", &at, NULL) || !get_float(p, c, path, "FovY", &fovy, NULL))
            return 0;
        if (!(fovy > 0 && fovy < 180))
            return join(sub, path, "FovY"), fail(p, sub, "must be between 0 and 180 degrees");
        ok = rtl_camera_init_look_at(cam, pos, at, up, fovy, dist, (int)res[0], (int)res[1]);
    } else if (type) {
        return join(sub, path, "_type"), fail(p, sub, "unknown camera type '%s' (valid: lookAt)", type);
    } else {
        rtl_vec3 gaze;
        double lrbt[4];
        join(sub, path, "NearPlane");
        const cJSON *np = key(c, "NearPlane");
        if (!get_vec3(p, c, path, "Gaze", &gaze, NULL))
            return 0;
        if (!np)
            return fail(p, sub, "missing required key");
        if (!numbers(p, np, sub, lrbt, 4))
            return 0;
        if (!(lrbt[0] < lrbt[1] && lrbt[2] < lrbt[3]))
            return fail(p, sub, "expected left < right and bottom < top");
        const float f[4] = {(float)lrbt[0], (float)lrbt[1], (float)lrbt[2], (float)lrbt[3]};
        ok = rtl_camera_init_gaze(cam, pos, gaze, up, f, dist, (int)res[0], (int)res[1]);
    }
    return ok ? 1 : fail(p, path, "gaze and up must be non-zero and not parallel");
}

static int parse_cameras(parser *p, const cJSON *sc)
{
    const cJSON *cams = key(sc, "Cameras");
    const cJSON *list = cams ? key(cams, "Camera") : NULL;
    int n = count_of(list);
    if (cams && !expect_object(p, cams, "Scene.Cameras"))
        return 0;
    if (n == 0)
        return fail(p, "Scene.Cameras.Camera", "missing required key (a scene needs a camera)");
    if (!(p->s->cameras = calloc((size_t)n, sizeof *p->s->cameras)))
        return oom(p, "Scene.Cameras");
    int i = 0;
    for (const cJSON *c = cJSON_IsArray(list) ? list->child : list; c; c = cJSON_IsArray(list) ? c->next : NULL) {
        path_buf path;
        snprintf(path, sizeof path, cJSON_IsArray(list) ? "Scene.Cameras.Camera[%d]" : "Scene.Cameras.Camera", i);
        if (!parse_camera(p, c, path, &p->s->cameras[i]))
            return 0;
        p->s->ncameras = ++i;
    }
    return 1;
}

static int parse_lights(parser *p, const cJSON *sc)
{
    static const char *const known_lights[] = {"AmbientLight", "PointLight", NULL};
    static const char *const known_point[] = {"_id", "Position", "Intensity", NULL};
    struct rtl_scene *s = p->s;
    const rtl_vec3 black = v3(0, 0, 0);
    const cJSON *lights = key(sc, "Lights");
    if (!lights) {
        s->ambient_light = black;
        return 1;
    }
    if (!expect_object(p, lights, "Scene.Lights"))
        return 0;
    warn_unknown_keys(p, lights, "Scene.Lights", known_lights);
    if (!get_vec3(p, lights, "Scene.Lights", "AmbientLight", &s->ambient_light, &black))
        return 0;
    const cJSON *list = key(lights, "PointLight");
    int n = count_of(list);
    if (n && !(s->lights = calloc((size_t)n, sizeof *s->lights)))
        return oom(p, "Scene.Lights");
    int i = 0;
    for (const cJSON *l = cJSON_IsArray(list) ? list->child : list; l; l = cJSON_IsArray(list) ? l->next : NULL) {
        path_buf path;
        snprintf(path, sizeof path, cJSON_IsArray(list) ? "Scene.Lights.PointLight[%d]" : "Scene.Lights.PointLight",
                 i);
        if (!expect_object(p, l, path))
            return 0;
        warn_unknown_keys(p, l, path, known_point);
        if (!get_vec3(p, l, path, "Position", &s->lights[i].position, NULL) ||
            !get_vec3(p, l, path, "Intensity", &s->lights[i].intensity, NULL))
            return 0;
        s->nlights = ++i;
    }
    return 1;
}

static int parse_material(parser *p, const cJSON *m, const char *path, rtl_material *mat)
{
    static const char *const known[] = {"_id",           "_type",           "AmbientReflectance",
                                        "DiffuseReflectance", "SpecularReflectance", "PhongExponent",
                                        "MirrorReflectance",  "RefractionIndex",     "AbsorptionIndex",
                                        "AbsorptionCoefficient", NULL};
    const rtl_vec3 black = v3(0, 0, 0);
    const float phong = DEFAULT_PHONG, one = 1.0f, zero = 0.0f;
    if (!expect_object(p, m, path))
        return 0;
    warn_unknown_keys(p, m, path, known);
    const char *type = string_of(p, m, path, "_type", 0);
    if (!type && key(m, "_type"))
        return 0;
    if (!type)
        mat->kind = RTL_MAT_BLINN_PHONG;
    else if (!strcmp(type, "mirror"))
        mat->kind = RTL_MAT_MIRROR;
    else if (!strcmp(type, "conductor"))
        mat->kind = RTL_MAT_CONDUCTOR;
    else if (!strcmp(type, "dielectric"))
        mat->kind = RTL_MAT_DIELECTRIC;
    else {
        path_buf sub;
        join(sub, path, "_type");
        return fail(p, sub, "unknown material type '%s' (valid: mirror, conductor, dielectric; none for Blinn-Phong)",
                    type);
    }
    return get_vec3(p, m, path, "AmbientReflectance", &mat->ambient, &black) &&
           get_vec3(p, m, path, "DiffuseReflectance", &mat->diffuse, &black) &&
           get_vec3(p, m, path, "SpecularReflectance", &mat->specular, &black) &&
           get_vec3(p, m, path, "MirrorReflectance", &mat->mirror, &black) &&
           get_float(p, m, path, "PhongExponent", &mat->phong_exponent, &phong) &&
           get_float(p, m, path, "RefractionIndex", &mat->refraction_index, &one) &&
           get_float(p, m, path, "AbsorptionIndex", &mat->absorption_index, &zero) &&
           get_vec3(p, m, path, "AbsorptionCoefficient", &mat->absorption, &black);
}

/* Materials keep their file order; objects refer to them by _id, which
 * material_ref() resolves against this table. */
static int parse_materials(parser *p, const cJSON *sc, const cJSON **ids)
{
    const cJSON *mats = key(sc, "Materials");
    const cJSON *list = mats ? key(mats, "Material") : NULL;
    if (mats && !expect_object(p, mats, "Scene.Materials"))
        return 0;
    int n = count_of(list);
    if (n && !(p->s->materials = calloc((size_t)n, sizeof *p->s->materials)))
        return oom(p, "Scene.Materials");
    int i = 0;
    for (const cJSON *m = cJSON_IsArray(list) ? list->child : list; m; m = cJSON_IsArray(list) ? m->next : NULL) {
        path_buf path;
        snprintf(path, sizeof path, cJSON_IsArray(list) ? "Scene.Materials.Material[%d]" : "Scene.Materials.Material",
                 i);
        if (!parse_material(p, m, path, &p->s->materials[i]))
            return 0;
        ids[i] = key(m, "_id");
        p->s->nmaterials = ++i;
    }
    return 1;
}

static int material_ref(const parser *p, const cJSON *obj, const char *base, const cJSON **ids, uint32_t *out)
{
    path_buf path;
    join(path, base, "Material");
    const cJSON *item = key(obj, "Material");
    if (!item)
        return fail(p, path, "missing required key");
    char want[64], have[64];
    const char *w = number_text(p, item, path, want, sizeof want);
    if (!w)
        return 0;
    for (int i = 0; i < p->s->nmaterials; i++) {
        const char *h = ids[i] ? scalar_text(ids[i], have, sizeof have) : NULL;
        if (h && !strcmp(h, w)) {
            *out = (uint32_t)i;
            return 1;
        }
    }
    return fail(p, path, "material '%s' is not defined (the scene defines %d)", w, p->s->nmaterials);
}

/* ---- geometry --------------------------------------------------------- */

static int parse_vertices(parser *p, const cJSON *sc)
{
    const cJSON *vd = key(sc, "VertexData");
    if (!vd)
        return 1;
    static const char *const known[] = {"_data", "_type", NULL};
    if (!expect_object(p, vd, "Scene.VertexData"))
        return 0;
    warn_unknown_keys(p, vd, "Scene.VertexData", known);
    const char *type = string_of(p, vd, "Scene.VertexData", "_type", 0);
    if (type && strcmp(type, "xyz"))
        return fail(p, "Scene.VertexData._type", "unknown vertex type '%s' (valid: xyz)", type);
    const char *data = string_of(p, vd, "Scene.VertexData", "_data", 1);
    if (!data)
        return 0;
    size_t cap = 0, n = 0;
    double d;
    int r;
    const char *s = data;
    float *xyz = NULL;
    while ((r = next_number(&s, &d)) != 0) {
        if (r < 0) {
            free(xyz);
            return fail(p, "Scene.VertexData._data", "value %zu is non-numeric or non-finite", n + 1);
        }
        if (n == cap) {
            cap = cap ? cap * 2 : 3 * 1024;
            float *g = realloc(xyz, cap * sizeof *g);
            if (!g)
                return free(xyz), oom(p, "Scene.VertexData._data");
            xyz = g;
        }
        xyz[n++] = (float)d;
    }
    if (n % 3) {
        free(xyz);
        return fail(p, "Scene.VertexData._data", "%zu numbers is not a whole number of xyz vertices", n);
    }
    if (n / 3 > UINT32_MAX / 4) {
        free(xyz);
        return fail(p, "Scene.VertexData._data", "too many vertices");
    }
    p->s->vertices = (rtl_vec3 *)xyz; /* rtl_vec3 is three packed floats */
    p->s->nvertices = (uint32_t)(n / 3);
    return 1;
}

static int push_tri(parser *p, const char *path, uint32_t a, uint32_t b, uint32_t c, uint32_t object)
{
    struct rtl_scene *s = p->s;
    if (s->ntris == p->tri_cap) {
        if (p->tri_cap >= UINT32_MAX / 4)
            return fail(p, path, "too many triangles");
        size_t cap = p->tri_cap ? p->tri_cap * 2 : 1024;
        rtl_tri_info *g = realloc(s->tri_info, cap * sizeof *g);
        if (!g)
            return oom(p, path);
        s->tri_info = g;
        p->tri_cap = cap;
    }
    s->tri_info[s->ntris++] = (rtl_tri_info){{a, b, c}, {0, 0, 0}, object};
    return 1;
}

static int faces_inline(parser *p, const cJSON *faces, const char *path, uint32_t object)
{
    path_buf sub;
    join(sub, path, "_data");
    const char *s = string_of(p, faces, path, "_data", 1);
    if (!s)
        return 0;
    long long idx[3];
    int k = 0, r;
    size_t n = 0;
    double d;
    while ((r = next_number(&s, &d)) != 0) {
        n++;
        if (r < 0)
            return fail(p, sub, "value %zu is non-numeric", n);
        if (d != floor(d) || d < 1 || d > p->s->nvertices)
            return fail(p, sub, "vertex index %g out of range (1..%u)", d, p->s->nvertices);
        idx[k++] = (long long)d;
        if (k == 3) {
            if (!push_tri(p, sub, (uint32_t)idx[0] - 1, (uint32_t)idx[1] - 1, (uint32_t)idx[2] - 1, object))
                return 0;
            k = 0;
        }
    }
    if (k)
        return fail(p, sub, "%zu indices is not a whole number of triangles", n);
    return 1;
}

static int append_vertices(parser *p, const char *path, const float *xyz, uint32_t n)
{
    struct rtl_scene *s = p->s;
    if (n > UINT32_MAX / 4 - s->nvertices)
        return fail(p, path, "too many vertices");
    rtl_vec3 *g = realloc(s->vertices, ((size_t)s->nvertices + n) * sizeof *g);
    if (!g)
        return oom(p, path);
    s->vertices = g;
    memcpy(s->vertices + s->nvertices, xyz, (size_t)n * sizeof *g);
    s->nvertices += n;
    return 1;
}

static int faces_ply(parser *p, const char *file, const char *path, uint32_t object)
{
    char full[8192];
    if (file[0] == '/')
        snprintf(full, sizeof full, "%s", file);
    else
        snprintf(full, sizeof full, "%s/%s", p->base_dir, file);
    rtl_ply_mesh m;
    if (rtl_ply_read(full, &m)) {
        char inner[1024];
        snprintf(inner, sizeof inner, "%s", rtl_get_error_message());
        rtl_error code = rtl_get_error();
        rtl_fail(code, "%s: %s._plyFile: %s", p->name, path, inner);
        return 0;
    }
    uint32_t base = p->s->nvertices;
    int ok = append_vertices(p, path, m.xyz, m.nvertices);
    for (uint32_t t = 0; ok && t < m.ntris; t++)
        ok = push_tri(p, path, base + m.tris[3 * t], base + m.tris[3 * t + 1], base + m.tris[3 * t + 2], object);
    rtl_ply_free(&m);
    return ok;
}

static int parse_mesh(parser *p, const cJSON *m, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "_shadingMode", "Material", "Faces", NULL};
    static const char *const known_faces[] = {"_data", "_type", "_plyFile", NULL};
    if (!expect_object(p, m, path))
        return 0;
    warn_unknown_keys(p, m, path, known);
    obj->kind = RTL_OBJ_MESH;
    if (!material_ref(p, m, path, ids, &obj->material))
        return 0;
    const char *mode = string_of(p, m, path, "_shadingMode", 0);
    path_buf sub;
    join(sub, path, "_shadingMode");
    if (mode && strcmp(mode, "smooth") && strcmp(mode, "flat"))
        return fail(p, sub, "unknown shading mode '%s' (valid: smooth, flat)", mode);
    obj->smooth = mode && !strcmp(mode, "smooth");
    join(sub, path, "Faces");
    const cJSON *faces = key(m, "Faces");
    if (!faces)
        return fail(p, sub, "missing required key");
    if (!expect_object(p, faces, sub))
        return 0;
    warn_unknown_keys(p, faces, sub, known_faces);
    const char *type = string_of(p, faces, sub, "_type", 0);
    if (type && strcmp(type, "triangle")) {
        path_buf t;
        join(t, sub, "_type");
        return fail(p, t, "unknown face type '%s' (valid: triangle)", type);
    }
    obj->first = p->s->ntris;
    const char *ply = string_of(p, faces, sub, "_plyFile", 0);
    uint32_t self = (uint32_t)(obj - p->s->objects);
    int ok = ply ? faces_ply(p, ply, sub, self) : faces_inline(p, faces, sub, self);
    obj->count = p->s->ntris - obj->first;
    return ok;
}

static int parse_triangle(parser *p, const cJSON *t, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Indices", NULL};
    if (!expect_object(p, t, path))
        return 0;
    warn_unknown_keys(p, t, path, known);
    obj->kind = RTL_OBJ_TRIANGLE;
    path_buf sub;
    join(sub, path, "Indices");
    const cJSON *ind = key(t, "Indices");
    long long i[3];
    if (!material_ref(p, t, path, ids, &obj->material))
        return 0;
    if (!ind)
        return fail(p, sub, "missing required key");
    if (p->s->nvertices == 0)
        return fail(p, sub, "refers to a vertex but VertexData is empty");
    if (!get_ints(p, ind, sub, i, 3, 1, p->s->nvertices))
        return 0;
    obj->first = p->s->ntris;
    obj->count = 1;
    return push_tri(p, sub, (uint32_t)i[0] - 1, (uint32_t)i[1] - 1, (uint32_t)i[2] - 1,
                    (uint32_t)(obj - p->s->objects));
}

static int parse_sphere(parser *p, const cJSON *sp, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Center", "Radius", NULL};
    if (!expect_object(p, sp, path))
        return 0;
    warn_unknown_keys(p, sp, path, known);
    struct rtl_scene *s = p->s;
    uint32_t c = 0;
    float r = 0;
    obj->kind = RTL_OBJ_SPHERE;
    if (!material_ref(p, sp, path, ids, &obj->material) || !vertex_ref(p, sp, path, "Center", &c) ||
        !get_float(p, sp, path, "Radius", &r, NULL))
        return 0;
    if (!(r > 0)) {
        path_buf sub;
        join(sub, path, "Radius");
        return fail(p, sub, "must be positive");
    }
    obj->first = s->nspheres;
    obj->count = 1;
    s->spheres[s->nspheres] = (rtl_sphere_geom){s->vertices[c], r};
    s->sphere_object[s->nspheres++] = (uint32_t)(obj - s->objects);
    return 1;
}

static int parse_plane(parser *p, const cJSON *pl, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Point", "Normal", NULL};
    if (!expect_object(p, pl, path))
        return 0;
    warn_unknown_keys(p, pl, path, known);
    struct rtl_scene *s = p->s;
    uint32_t pt = 0;
    rtl_vec3 n = v3(0, 0, 0);
    obj->kind = RTL_OBJ_PLANE;
    if (!material_ref(p, pl, path, ids, &obj->material) || !vertex_ref(p, pl, path, "Point", &pt) ||
        !get_vec3(p, pl, path, "Normal", &n, NULL))
        return 0;
    if (v3_len(n) == 0.0f) {
        path_buf sub;
        join(sub, path, "Normal");
        return fail(p, sub, "must be non-zero");
    }
    obj->first = s->nplanes;
    obj->count = 1;
    s->planes[s->nplanes] = (rtl_plane_geom){s->vertices[pt], v3_normalize(n)};
    s->plane_object[s->nplanes++] = (uint32_t)(obj - s->objects);
    return 1;
}

typedef int (*object_parser)(parser *, const cJSON *, const char *, const cJSON **, rtl_object *);

static int parse_objects(parser *p, const cJSON *sc, const cJSON **ids)
{
    static const char *const kinds[] = {"Mesh", "Triangle", "Sphere", "Plane", NULL};
    static const object_parser parsers[] = {parse_mesh, parse_triangle, parse_sphere, parse_plane};
    struct rtl_scene *s = p->s;
    const cJSON *objs = key(sc, "Objects");
    if (!objs)
        return 1;
    if (!expect_object(p, objs, "Scene.Objects"))
        return 0;
    warn_unknown_keys(p, objs, "Scene.Objects", kinds);
    int total = 0;
    for (int k = 0; kinds[k]; k++)
        total += count_of(key(objs, kinds[k]));
    int nsph = count_of(key(objs, "Sphere")), npl = count_of(key(objs, "Plane"));
    if ((total && !(s->objects = calloc((size_t)total, sizeof *s->objects))) ||
        (nsph && (!(s->spheres = calloc((size_t)nsph, sizeof *s->spheres)) ||
                  !(s->sphere_object = calloc((size_t)nsph, sizeof *s->sphere_object)))) ||
        (npl && (!(s->planes = calloc((size_t)npl, sizeof *s->planes)) ||
                 !(s->plane_object = calloc((size_t)npl, sizeof *s->plane_object)))))
        return oom(p, "Scene.Objects");
    /* Meshes first, then loose triangles, so triangle ids follow file order. */
    for (int k = 0; kinds[k]; k++) {
        const cJSON *list = key(objs, kinds[k]);
        int i = 0;
        for (const cJSON *o = cJSON_IsArray(list) ? list->child : list; o;
             o = cJSON_IsArray(list) ? o->next : NULL, i++) {
            path_buf path;
            if (cJSON_IsArray(list))
                snprintf(path, sizeof path, "Scene.Objects.%s[%d]", kinds[k], i);
            else
                snprintf(path, sizeof path, "Scene.Objects.%s", kinds[k]);
            if (!parsers[k](p, o, path, ids, &s->objects[s->nobjects]))
                return 0;
            s->nobjects++;
        }
    }
    return 1;
}

/* ---- entry points ----------------------------------------------------- */

static int parse_root(parser *p, const cJSON *root)
{
    static const char *const known[] = {"MaxRecursionDepth", "BackgroundColor", "ShadowRayEpsilon",
                                        "IntersectionTestEpsilon", "Cameras", "Lights", "Materials",
                                        "VertexData", "Objects", NULL};
    const cJSON *sc = key(root, "Scene");
    if (!cJSON_IsObject(root))
        return fail(p, "(top level)", "expected an object");
    if (!sc)
        return fail(p, "Scene", "missing required key");
    if (!expect_object(p, sc, "Scene"))
        return 0;
    warn_unknown_keys(p, sc, "Scene", known);
    const cJSON *mats = key(sc, "Materials");
    int nmat = mats && cJSON_IsObject(mats) ? count_of(key(mats, "Material")) : 0;
    const cJSON **ids = calloc((size_t)nmat + 1, sizeof *ids);
    if (!ids)
        return oom(p, "Scene.Materials");
    int ok = parse_parameters(p, sc) && parse_cameras(p, sc) && parse_lights(p, sc) &&
             parse_materials(p, sc, ids) && parse_vertices(p, sc) && parse_objects(p, sc, ids);
    free(ids);
    return ok;
}

static int fail_json(const parser *p, const char *text)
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

struct rtl_scene *rtl_scene_parse_json(const char *name, const char *text, const char *base_dir)
{
    parser p = {.name = name, .base_dir = base_dir};
    if (!(p.s = calloc(1, sizeof *p.s))) {
        rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory", name);
        return NULL;
    }
    snprintf(p.s->path, sizeof p.s->path, "%s", name);
    cJSON *root = cJSON_Parse(text);
    int ok = root ? parse_root(&p, root) : fail_json(&p, text);
    cJSON_Delete(root);
    if (ok && p.s->ntris) {
        ok = (p.s->tris = malloc((size_t)p.s->ntris * sizeof *p.s->tris)) != NULL;
        if (!ok)
            oom(&p, "Scene.Objects");
    }
    if (ok && !(ok = rtl_scene_finish_geometry(p.s)))
        oom(&p, "Scene.Objects");
    if (!ok) {
        rtl_scene_destroy(p.s);
        return NULL;
    }
    return p.s;
}

struct rtl_scene *rtl_scene_read_json(const char *path)
{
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
    struct rtl_scene *s = rtl_scene_parse_json(path, text, dir);
    free(text);
    return s;
}
