/* Scene.Objects: meshes (inline faces or PLY files), loose triangles,
 * mesh instances, spheres and planes, with their materials and
 * transformation lists; then each instance followed to the mesh it draws,
 * and triangle ids numbered in object order. */
#include "parse/objects.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "materials/bsdf.h"
#include "parse/ply.h"
#include "parse/textures.h"
#include "parse/transforms.h"
#include "util/alloc.h"
#include "util/error.h"

/* A 1-based reference into VertexData, returned 0-based. */
static int vertex_ref(const rtl_json *p, const cJSON *obj, const char *base, const char *k, uint32_t *out)
{
    rtl_json_path path;
    rtl_json_join(path, base, k);
    const cJSON *item = rtl_json_key(obj, k);
    if (!item)
        return rtl_json_fail(p, path, "missing required key");
    if (p->s->nvertices == 0)
        return rtl_json_fail(p, path, "refers to a vertex but VertexData is empty");
    long long i;
    if (!rtl_json_get_ints(p, item, path, &i, 1, 1, p->s->nvertices))
        return 0;
    *out = (uint32_t)(i - 1);
    return 1;
}

static int material_ref(const rtl_json *p, const cJSON *obj, const char *base, const cJSON **ids, uint32_t *out)
{
    rtl_json_path path;
    rtl_json_join(path, base, "Material");
    const cJSON *item = rtl_json_key(obj, "Material");
    if (!item)
        return rtl_json_fail(p, path, "missing required key");
    char want[64], have[64];
    const char *w = rtl_json_number_text(p, item, path, want, sizeof want);
    if (!w)
        return 0;
    for (int i = 0; i < p->s->nmaterials; i++) {
        const char *h = ids[i] ? rtl_json_scalar_text(ids[i], have, sizeof have) : NULL;
        if (h && !strcmp(h, w)) {
            *out = (uint32_t)i;
            return 1;
        }
    }
    return rtl_json_fail(p, path, "material '%s' is not defined (the scene defines %d)", w, p->s->nmaterials);
}

/* Room for extra more triangles: at least that, and at least double. */
static int reserve_tris(rtl_json *p, const char *path, size_t extra)
{
    struct rtl_scene *s = p->s;
    if (s->nstored + extra <= p->tri_cap)
        return 1;
    if (s->nstored + extra >= UINT32_MAX / 4)
        return rtl_json_fail(p, path, "too many triangles");
    size_t cap = p->tri_cap ? p->tri_cap * 2 : 1024;
    if (cap < s->nstored + extra)
        cap = s->nstored + extra;
    rtl_tri_info *g = rtl_grow_large(s->tri_info, s->nstored * sizeof *g, cap * sizeof *g);
    if (!g)
        return rtl_json_oom(p, path);
    s->tri_info = g;
    if (s->tri_uv) {
        rtl_tri_uv *u = rtl_grow_large(s->tri_uv, s->nstored * sizeof *u, cap * sizeof *u);
        if (!u)
            return rtl_json_oom(p, path);
        memset(u + s->nstored, 0xff, (cap - s->nstored) * sizeof *u);
        s->tri_uv = u;
    }
    p->tri_cap = cap;
    return 1;
}

/* A texture coordinate index if the scene has that many pairs, else none. */
static uint32_t uv_ref(const rtl_json *p, long long i) { return i >= 0 && i < p->s->nuv ? (uint32_t)i : UINT32_MAX; }

/* vi: 0-based vertex indices; ti: 0-based texture coordinate indices. */
static int push_tri(rtl_json *p, const char *path, const uint32_t vi[3], const uint32_t ti[3], uint32_t mesh)
{
    if (!reserve_tris(p, path, 1))
        return 0;
    struct rtl_scene *s = p->s;
    s->tri_info[s->nstored] = (rtl_tri_info){{vi[0], vi[1], vi[2]}, {0, 0, 0}, mesh};
    if (!rtl_parse_tri_uv(p, path, s->nstored, ti))
        return 0;
    s->nstored++;
    return 1;
}

/* Faces._vertexOffset and _textureOffset: added to every index of the
 * faces into VertexData and TexCoordData. */
static int face_offsets(rtl_json *p, const cJSON *faces, const char *path, long long *vo, long long *to)
{
    rtl_json_path sub;
    const cJSON *v = rtl_json_key(faces, "_vertexOffset"), *t = rtl_json_key(faces, "_textureOffset");
    *vo = *to = 0;
    rtl_json_join(sub, path, "_vertexOffset");
    if (v && !rtl_json_get_ints(p, v, sub, vo, 1, 0, UINT32_MAX / 4))
        return 0;
    rtl_json_join(sub, path, "_textureOffset");
    return !t || rtl_json_get_ints(p, t, sub, to, 1, 0, UINT32_MAX / 4);
}

static int faces_inline(rtl_json *p, const cJSON *faces, const char *path, uint32_t mesh)
{
    rtl_json_path sub;
    rtl_json_join(sub, path, "_data");
    const char *s = rtl_json_string(p, faces, path, "_data", 1);
    if (!s)
        return 0;
    long long vo, to;
    if (!face_offsets(p, faces, path, &vo, &to))
        return 0;
    uint32_t vi[3], ti[3];
    int k = 0, r;
    size_t n = 0;
    double d;
    while ((r = rtl_json_next_number(&s, &d)) != 0) {
        n++;
        if (r < 0)
            return rtl_json_fail(p, sub, "value %zu is non-numeric", n);
        if (d != floor(d) || d < 1 || d + (double)vo > p->s->nvertices)
            return rtl_json_fail(p, sub, "vertex index %g%s out of range (1..%u)", d + (double)vo,
                                 vo ? " (with _vertexOffset)" : "", p->s->nvertices);
        vi[k] = (uint32_t)((long long)d + vo - 1);
        ti[k++] = uv_ref(p, (long long)d + to - 1);
        if (k == 3) {
            if (!push_tri(p, sub, vi, ti, mesh))
                return 0;
            k = 0;
        }
    }
    if (k)
        return rtl_json_fail(p, sub, "%zu indices is not a whole number of triangles", n);
    return 1;
}

/* A PLY file's vertices after the scene's; the first file's array is
 * taken over rather than copied where rtl_vec3 is its three floats (not
 * in the double core, which converts them). */
static int append_vertices(rtl_json *p, const char *path, rtl_ply_mesh *m, struct rtl_scene *s)
{
    uint32_t n = m->nvertices;
    if (n > UINT32_MAX / 4 - s->nvertices)
        return rtl_json_fail(p, path, "too many vertices");
    if (!s->vertices && sizeof(rtl_vec3) == 3 * sizeof *m->xyz) {
        s->vertices = (rtl_vec3 *)m->xyz;
        m->xyz = NULL;
        s->nvertices = n;
        return 1;
    }
    rtl_vec3 *g = rtl_grow_large(s->vertices, (size_t)s->nvertices * sizeof *g, ((size_t)s->nvertices + n) * sizeof *g);
    if (!g)
        return rtl_json_oom(p, path);
    s->vertices = g;
    for (uint32_t i = 0; i < n; i++)
        g[s->nvertices + i] = v3(m->xyz[3 * i], m->xyz[3 * i + 1], m->xyz[3 * i + 2]);
    s->nvertices += n;
    return 1;
}

static int faces_ply(rtl_json *p, const char *file, const char *path, uint32_t mesh)
{
    char full[8192];
    if (file[0] == '/')
        snprintf(full, sizeof full, "%s", file);
    else
        snprintf(full, sizeof full, "%s/%s", p->base_dir, file);
    rtl_ply_mesh m;
    double saved;
    if (rtl_ply_read_cached(p->file_cache, full, &m, &saved)) {
        char inner[1024];
        snprintf(inner, sizeof inner, "%s", rtl_get_error_message());
        rtl_error code = rtl_get_error();
        rtl_fail(code, "%s: %s._plyFile: %s", p->name, path, inner);
        return 0;
    }
    struct rtl_scene *s = p->s;
    s->ply_saved_ms += saved;
    uint32_t base = s->nvertices, uv = 0;
    int ok = (!m.uv || rtl_parse_uv_append(p, path, m.uv, m.nvertices, &uv)) && append_vertices(p, path, &m, s) &&
             reserve_tris(p, path, m.ntris);
    rtl_tri_info *out = ok ? s->tri_info + s->nstored : NULL;
    for (uint32_t t = 0; ok && t < m.ntris; t++) {
        const uint32_t *v = &m.tris[3 * t];
        out[t] = (rtl_tri_info){{base + v[0], base + v[1], base + v[2]}, {0, 0, 0}, mesh};
        if (m.uv)
            ok = rtl_parse_tri_uv(p, path, s->nstored + t, (const uint32_t[3]){uv + v[0], uv + v[1], uv + v[2]});
    }
    if (ok)
        s->nstored += m.ntris;
    rtl_ply_free(&m);
    return ok;
}

/* The next scene mesh, which a Mesh or Triangle object fills. */
static rtl_mesh *new_mesh(rtl_json *p, rtl_object *obj, int loose)
{
    struct rtl_scene *s = p->s;
    obj->shape = s->nmeshes;
    rtl_mesh *m = &s->meshes[s->nmeshes++];
    *m = (rtl_mesh){s->nstored, 0, 0, (uint8_t)loose};
    return m;
}

static int parse_faces(rtl_json *p, const cJSON *m, const char *path, uint32_t mesh)
{
    static const char *const known[] = {"_data", "_type", "_plyFile", "_vertexOffset", "_textureOffset", NULL};
    rtl_json_path sub;
    rtl_json_join(sub, path, "Faces");
    const cJSON *faces = rtl_json_key(m, "Faces");
    if (!faces)
        return rtl_json_fail(p, sub, "missing required key");
    if (!rtl_json_expect_object(p, faces, sub) || !rtl_json_check_keys(p, faces, sub, "Faces", known))
        return 0;
    const char *type = rtl_json_string(p, faces, sub, "_type", 0);
    if (type && strcmp(type, "triangle")) {
        rtl_json_path t;
        rtl_json_join(t, sub, "_type");
        return rtl_json_fail(p, t, "unknown face type '%s' (valid: triangle)", type);
    }
    const char *ply = rtl_json_string(p, faces, sub, "_plyFile", 0);
    return ply ? faces_ply(p, ply, sub, mesh) : faces_inline(p, faces, sub, mesh);
}

/* Where an object stands: its Transformations, and the translation
 * MotionBlur adds over the exposure (none when absent). */
static int placement(rtl_json *p, const cJSON *o, const char *path, rtl_object *obj)
{
    const rtl_vec3 still = v3(0, 0, 0);
    return rtl_parse_transform_list(p, o, path, &obj->xf_first, &obj->xf_count) &&
           rtl_json_get_vec3(p, o, path, "MotionBlur", &obj->motion, &still);
}

/* An emitter's (LightMesh, LightSphere) material: its Material's (black
 * without one) with its Radiance as emission, a copy of its own. */
static int emitter_material(rtl_json *p, const cJSON *o, const char *path, const cJSON **ids, rtl_object *obj)
{
    struct rtl_scene *s = p->s;
    rtl_vec3 radiance;
    if (!rtl_json_get_vec3(p, o, path, "Radiance", &radiance, NULL))
        return 0;
    rtl_json_path sub;
    if (!(radiance.x >= 0 && radiance.y >= 0 && radiance.z >= 0))
        return rtl_json_join(sub, path, "Radiance"), rtl_json_fail(p, sub, "must not be negative");
    if (rtl_json_key(o, "MotionBlur"))
        return rtl_json_join(sub, path, "MotionBlur"),
               rtl_json_fail(p, sub, "not supported: a moving emitter (its light is sampled where it stands)");
    rtl_material m = {.brdf = rtl_brdf_at(0)};
    if (rtl_json_key(o, "Material")) {
        uint32_t i;
        if (!material_ref(p, o, path, ids, &i))
            return 0;
        m = s->materials[i];
    }
    m.emission = radiance;
    rtl_material *grown = realloc(s->materials, ((size_t)s->nmaterials + 1) * sizeof *grown);
    if (!grown)
        return rtl_json_oom(p, path);
    s->materials = grown;
    s->materials[s->nmaterials] = m;
    obj->material = (uint32_t)s->nmaterials++;
    return 1;
}

static int mesh_body(rtl_json *p, const cJSON *m, const char *path, rtl_object *obj)
{
    obj->kind = RTL_OBJ_MESH;
    const char *mode = rtl_json_string(p, m, path, "_shadingMode", 0);
    rtl_json_path sub;
    rtl_json_join(sub, path, "_shadingMode");
    if (mode && strcmp(mode, "smooth") && strcmp(mode, "flat"))
        return rtl_json_fail(p, sub, "unknown shading mode '%s' (valid: smooth, flat)", mode);
    rtl_mesh *mesh = new_mesh(p, obj, 0);
    mesh->smooth = mode && !strcmp(mode, "smooth");
    int ok = parse_faces(p, m, path, obj->shape);
    mesh->count = p->s->nstored - mesh->first;
    return ok && rtl_parse_object_textures(p, m, path, obj);
}

static int parse_mesh(rtl_json *p, const cJSON *m, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "_shadingMode", "Material", "Faces", "Transformations", "MotionBlur",
                                        "Textures", NULL};
    return rtl_json_expect_object(p, m, path) && rtl_json_check_keys(p, m, path, "Mesh", known) &&
           material_ref(p, m, path, ids, &obj->material) && placement(p, m, path, obj) && mesh_body(p, m, path, obj);
}

/* A LightMesh: a mesh that emits Radiance from both sides (as the
 * course's AreaLight does), and lights the scene (lights/emitter.c). */
static int parse_light_mesh(rtl_json *p, const cJSON *m, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "_shadingMode", "Material", "Faces", "Transformations", "Radiance",
                                        "Textures", NULL};
    return rtl_json_expect_object(p, m, path) && rtl_json_check_keys(p, m, path, "LightMesh", known) &&
           emitter_material(p, m, path, ids, obj) && placement(p, m, path, obj) && mesh_body(p, m, path, obj);
}

static int parse_triangle(rtl_json *p, const cJSON *t, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Indices", "Transformations", "MotionBlur", "Textures", NULL};
    if (!rtl_json_expect_object(p, t, path) || !rtl_json_check_keys(p, t, path, "Triangle", known) ||
        !material_ref(p, t, path, ids, &obj->material) ||
        !placement(p, t, path, obj))
        return 0;
    obj->kind = RTL_OBJ_TRIANGLE;
    rtl_json_path sub;
    rtl_json_join(sub, path, "Indices");
    const cJSON *ind = rtl_json_key(t, "Indices");
    long long i[3];
    if (!ind)
        return rtl_json_fail(p, sub, "missing required key");
    if (p->s->nvertices == 0)
        return rtl_json_fail(p, sub, "refers to a vertex but VertexData is empty");
    if (!rtl_json_get_ints(p, ind, sub, i, 3, 1, p->s->nvertices))
        return 0;
    rtl_mesh *mesh = new_mesh(p, obj, 1);
    mesh->count = 1;
    const uint32_t vi[3] = {(uint32_t)i[0] - 1, (uint32_t)i[1] - 1, (uint32_t)i[2] - 1};
    const uint32_t ti[3] = {uv_ref(p, i[0] - 1), uv_ref(p, i[1] - 1), uv_ref(p, i[2] - 1)};
    return push_tri(p, sub, vi, ti, obj->shape) && rtl_parse_object_textures(p, t, path, obj);
}

/* A MeshInstance's base and reset are read here and resolved once every
 * object is in (a base may come later in the file). */
static int parse_instance(rtl_json *p, const cJSON *mi, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "_baseMeshId", "_resetTransform", "Material", "Transformations",
                                        "MotionBlur", "Textures", NULL};
    if (!rtl_json_expect_object(p, mi, path) || !rtl_json_check_keys(p, mi, path, "MeshInstance", known) ||
        !placement(p, mi, path, obj) || !rtl_parse_object_textures(p, mi, path, obj))
        return 0;
    obj->kind = RTL_OBJ_INSTANCE;
    obj->material = UINT32_MAX; /* the base's, unless given */
    if (rtl_json_key(mi, "Material") && !material_ref(p, mi, path, ids, &obj->material))
        return 0;
    rtl_json_path sub;
    rtl_json_join(sub, path, "_baseMeshId");
    char buf[64];
    const cJSON *base = rtl_json_key(mi, "_baseMeshId");
    if (!base)
        return rtl_json_fail(p, sub, "missing required key");
    if (!rtl_json_scalar_text(base, buf, sizeof buf))
        return rtl_json_fail(p, sub, "expected the _id of a Mesh or MeshInstance");
    rtl_json_join(sub, path, "_resetTransform");
    const cJSON *reset = rtl_json_key(mi, "_resetTransform");
    if (reset && !cJSON_IsBool(reset) && !(cJSON_IsString(reset) && (!strcmp(reset->valuestring, "true") ||
                                                                      !strcmp(reset->valuestring, "false"))))
        return rtl_json_fail(p, sub, "expected \"true\" or \"false\"");
    obj->reset = cJSON_IsTrue(reset) || (cJSON_IsString(reset) && !strcmp(reset->valuestring, "true"));
    return 1;
}

static int sphere_body(rtl_json *p, const cJSON *sp, const char *path, rtl_object *obj)
{
    struct rtl_scene *s = p->s;
    uint32_t c = 0;
    rtl_real r = 0;
    if (!vertex_ref(p, sp, path, "Center", &c) || !rtl_json_get_float(p, sp, path, "Radius", &r, NULL) ||
        !placement(p, sp, path, obj))
        return 0;
    if (!(r > 0)) {
        rtl_json_path sub;
        rtl_json_join(sub, path, "Radius");
        return rtl_json_fail(p, sub, "must be positive");
    }
    obj->kind = RTL_OBJ_SPHERE;
    obj->shape = s->nspheres;
    s->spheres[s->nspheres++] = (rtl_sphere_geom){s->vertices[c], r};
    return rtl_parse_object_textures(p, sp, path, obj);
}

static int parse_sphere(rtl_json *p, const cJSON *sp, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Center", "Radius", "Transformations", "MotionBlur",
                                        "Textures", NULL};
    return rtl_json_expect_object(p, sp, path) && rtl_json_check_keys(p, sp, path, "Sphere", known) &&
           material_ref(p, sp, path, ids, &obj->material) && sphere_body(p, sp, path, obj);
}

/* A LightSphere: a sphere that emits Radiance, and lights the scene. */
static int parse_light_sphere(rtl_json *p, const cJSON *sp, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Center", "Radius", "Transformations", "Radiance",
                                        "Textures", NULL};
    return rtl_json_expect_object(p, sp, path) && rtl_json_check_keys(p, sp, path, "LightSphere", known) &&
           emitter_material(p, sp, path, ids, obj) && sphere_body(p, sp, path, obj);
}

static int parse_plane(rtl_json *p, const cJSON *pl, const char *path, const cJSON **ids, rtl_object *obj)
{
    static const char *const known[] = {"_id", "Material", "Point", "Normal", "Transformations", "Textures", NULL};
    struct rtl_scene *s = p->s;
    uint32_t pt = 0;
    rtl_vec3 n = v3(0, 0, 0);
    if (!rtl_json_expect_object(p, pl, path) || !rtl_json_check_keys(p, pl, path, "Plane", known) ||
        !material_ref(p, pl, path, ids, &obj->material) || !vertex_ref(p, pl, path, "Point", &pt) ||
        !rtl_json_get_vec3(p, pl, path, "Normal", &n, NULL) ||
        !rtl_parse_transform_list(p, pl, path, &obj->xf_first, &obj->xf_count))
        return 0;
    if (v3_len(n) == RTL_R(0.0)) {
        rtl_json_path sub;
        rtl_json_join(sub, path, "Normal");
        return rtl_json_fail(p, sub, "must be non-zero");
    }
    obj->kind = RTL_OBJ_PLANE;
    obj->shape = s->nplanes;
    s->planes[s->nplanes++] = (rtl_plane_geom){s->vertices[pt], v3_normalize(n)};
    return rtl_parse_object_textures(p, pl, path, obj);
}

/* ---- objects ---------------------------------------------------------- */

typedef int (*object_parser)(rtl_json *, const cJSON *, const char *, const cJSON **, rtl_object *);

/* In primitive id order (an emitter beside its kind: LightMesh after
 * Mesh, LightSphere after Sphere); each object keeps its place here
 * (rtl_object.file_kind). */
static const char *const kinds[] = {"Mesh", "LightMesh", "Triangle", "MeshInstance", "Sphere", "LightSphere", "Plane", NULL};
static const object_parser parsers[] = {parse_mesh,   parse_light_mesh,   parse_triangle, parse_instance,
                                        parse_sphere, parse_light_sphere, parse_plane};

/* Object o's place in the file, e.g. "Scene.Objects.MeshInstance[2]". */
static void object_path(const rtl_json *p, uint32_t o, rtl_json_path out)
{
    int k = (int)p->s->objects[o].file_kind;
    uint32_t i = o - p->kind_first[k];
    if (p->kind_array[k])
        snprintf(out, sizeof(rtl_json_path), "Scene.Objects.%s[%u]", kinds[k], i);
    else
        snprintf(out, sizeof(rtl_json_path), "Scene.Objects.%s", kinds[k]);
}

static int alloc_objects(rtl_json *p, const cJSON *objs)
{
    struct rtl_scene *s = p->s;
    int total = 0;
    for (int k = 0; kinds[k]; k++)
        total += rtl_json_count(rtl_json_key(objs, kinds[k]));
    int nmesh = rtl_json_count(rtl_json_key(objs, "Mesh")) + rtl_json_count(rtl_json_key(objs, "LightMesh")) +
                rtl_json_count(rtl_json_key(objs, "Triangle"));
    int nsph = rtl_json_count(rtl_json_key(objs, "Sphere")) + rtl_json_count(rtl_json_key(objs, "LightSphere"));
    int npl = rtl_json_count(rtl_json_key(objs, "Plane"));
    if ((total && !(s->objects = calloc((size_t)total, sizeof *s->objects))) ||
        (nmesh && !(s->meshes = calloc((size_t)nmesh, sizeof *s->meshes))) ||
        (nsph && !(s->spheres = calloc((size_t)nsph, sizeof *s->spheres))) ||
        (npl && !(s->planes = calloc((size_t)npl, sizeof *s->planes))))
        return rtl_json_oom(p, "Scene.Objects");
    return 1;
}

/* Follows instance o's bases to the Mesh it draws: its mesh, and its
 * material when it names none; fails on a missing base or a cycle. */
static int resolve_instance(rtl_json *p, const cJSON **obj_ids, const cJSON *const *bases, uint32_t o)
{
    struct rtl_scene *s = p->s;
    rtl_object *obj = &s->objects[o];
    rtl_json_path path, sub;
    object_path(p, o, path);
    rtl_json_join(sub, path, "_baseMeshId");
    char want[64], have[64];
    const char *w = rtl_json_scalar_text(bases[o], want, sizeof want);
    int found = -1;
    for (uint32_t b = 0; b < s->nobjects; b++) {
        const char *h = obj_ids[b] ? rtl_json_scalar_text(obj_ids[b], have, sizeof have) : NULL;
        if (s->objects[b].kind != RTL_OBJ_MESH && s->objects[b].kind != RTL_OBJ_INSTANCE)
            continue;
        if (h && !strcmp(h, w)) {
            if (found >= 0)
                return rtl_json_fail(p, sub, "'%s' is ambiguous: two meshes or mesh instances have that _id", w);
            found = (int)b;
        }
    }
    if (found < 0)
        return rtl_json_fail(p, sub, "no Mesh or MeshInstance has _id '%s'", w);
    obj->base = found;
    return 1;
}

static int resolve_instances(rtl_json *p, const cJSON **obj_ids, const cJSON *const *bases)
{
    struct rtl_scene *s = p->s;
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].kind == RTL_OBJ_INSTANCE && !resolve_instance(p, obj_ids, bases, o))
            return 0;
    /* Down each chain to its Mesh; a chain longer than the objects loops. */
    for (uint32_t o = 0; o < s->nobjects; o++) {
        rtl_object *obj = &s->objects[o];
        if (obj->kind != RTL_OBJ_INSTANCE)
            continue;
        uint32_t b = o, steps = 0, material = obj->material;
        while (s->objects[b].kind == RTL_OBJ_INSTANCE && steps++ <= s->nobjects) {
            b = (uint32_t)s->objects[b].base;
            if (material == UINT32_MAX)
                material = s->objects[b].material;
        }
        if (s->objects[b].kind != RTL_OBJ_MESH) {
            rtl_json_path path, sub;
            object_path(p, o, path);
            rtl_json_join(sub, path, "_baseMeshId");
            return rtl_json_fail(p, sub, "the mesh instances form a cycle: none leads to a Mesh");
        }
        obj->shape = s->objects[b].shape;
        obj->material = material;
        /* Without Textures of its own: the nearest base's. */
        for (uint32_t c = o; !obj->ntextures && c != b; c = (uint32_t)s->objects[c].base) {
            const rtl_object *base = &s->objects[(uint32_t)s->objects[c].base];
            memcpy(obj->texture, base->texture, sizeof obj->texture);
            obj->ntextures = base->ntextures;
        }
        rtl_json_path path;
        object_path(p, o, path);
        if (!rtl_parse_textures_have_uv(p, path, obj))
            return 0;
    }
    return 1;
}

/* Triangle ids follow object order; each object's matrix must invert. */
static int number_objects(rtl_json *p)
{
    struct rtl_scene *s = p->s;
    uint64_t next = 0;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        rtl_object *obj = &s->objects[o];
        rtl_json_path path, sub;
        object_path(p, o, path);
        rtl_json_join(sub, path, "Transformations");
        rtl_mat4 m = rtl_scene_object_matrix(s, o, 0);
        if (!rtl_check_transform(p, sub, &m))
            return 0;
        if (obj->kind > RTL_OBJ_INSTANCE)
            continue;
        obj->first = (uint32_t)next;
        next += s->meshes[obj->shape].count;
        if (next > UINT32_MAX / 4)
            return rtl_json_fail(p, path, "too many triangles (meshes and their instances)");
    }
    s->ntris = (uint32_t)next;
    return 1;
}

static int parse_kind(rtl_json *p, const cJSON *objs, int k, const cJSON **mats, const cJSON **obj_ids,
                      const cJSON **bases)
{
    struct rtl_scene *s = p->s;
    const cJSON *list = rtl_json_key(objs, kinds[k]);
    p->kind_first[k] = s->nobjects;
    p->kind_array[k] = cJSON_IsArray(list);
    int i = 0;
    RTL_JSON_EACH(list, o)
    {
        rtl_json_path path;
        rtl_json_item_path(path, "Scene.Objects", kinds[k], list, i++);
        rtl_object *obj = &s->objects[s->nobjects];
        obj->base = -1;
        obj->file_kind = (uint8_t)k;
        if (!parsers[k](p, o, path, mats, obj))
            return 0;
        obj_ids[s->nobjects] = rtl_json_key(o, "_id");
        bases[s->nobjects++] = rtl_json_key(o, "_baseMeshId");
    }
    return 1;
}

static int emits(const rtl_material *m) { return m->emission.x > 0 || m->emission.y > 0 || m->emission.z > 0; }

/* A light in the scene's table for every emitting object: each LightMesh
 * and LightSphere, and each instance that draws a LightMesh with its
 * material (lights/emitter.c); then the lights' sampler dimensions anew. */
static int add_emitters(rtl_json *p)
{
    struct rtl_scene *s = p->s;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_PLANE || !emits(&s->materials[obj->material]))
            continue;
        rtl_light *grown = realloc(s->lights, ((size_t)s->nlights + 1) * sizeof *grown);
        if (!grown)
            return rtl_json_oom(p, "Scene.Objects");
        s->lights = grown;
        if (!s->object_light) {
            if (!(s->object_light = malloc((size_t)s->nobjects * sizeof *s->object_light)))
                return rtl_json_oom(p, "Scene.Objects");
            for (uint32_t k = 0; k < s->nobjects; k++)
                s->object_light[k] = -1;
        }
        s->object_light[o] = s->nlights;
        rtl_light *l = &s->lights[s->nlights];
        memset(l, 0, sizeof *l);
        rtl_mat4 m = rtl_scene_object_matrix(s, o, 0);
        const char *why = NULL;
        int ok = obj->kind == RTL_OBJ_SPHERE ? rtl_light_of_sphere(l, s, o, &m, &why) : rtl_light_of_mesh(l, s, o, &m, &why);
        s->nlights++; /* its release frees what it holds, made or not */
        if (!ok) {
            rtl_json_path path;
            object_path(p, o, path);
            return rtl_json_fail(p, path, "%s", why);
        }
    }
    s->light_dims = rtl_lights_index(s->lights, s->nlights);
    return 1;
}

int rtl_parse_objects(rtl_json *p, const cJSON *sc, const cJSON **mats)
{
    const cJSON *objs = rtl_json_key(sc, "Objects");
    if (!objs)
        return 1;
    if (!rtl_json_expect_object(p, objs, "Scene.Objects") ||
        !rtl_json_check_keys(p, objs, "Scene.Objects", "Objects", kinds) || !alloc_objects(p, objs))
        return 0;
    size_t n = 1;
    for (int k = 0; kinds[k]; k++)
        n += (size_t)rtl_json_count(rtl_json_key(objs, kinds[k]));
    const cJSON **obj_ids = calloc(n, sizeof *obj_ids), **bases = calloc(n, sizeof *bases);
    int ok = obj_ids && bases ? 1 : rtl_json_oom(p, "Scene.Objects");
    for (int k = 0; ok && kinds[k]; k++)
        ok = parse_kind(p, objs, k, mats, obj_ids, bases);
    ok = ok && resolve_instances(p, obj_ids, bases) && number_objects(p) && add_emitters(p);
    free(obj_ids);
    free(bases);
    return ok;
}

