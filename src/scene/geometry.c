/* Lays out a scene's objects for rendering (see geometry.h for the rules).
 * Runs at commit, once per layout the settings ask for. */
#include "scene/geometry.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geometry/aabb.h"
#include "render/milestones.h"
#include "scene/scene.h"
#include "util/alloc.h"
#include "util/error.h"

/* A baked transformed mesh whose instances nothing shares could instead
 * keep its transform and be intersected in its own space; docs/
 * performance.md measures both (build with -Dc_args=-DRTL_BAKE=0 for the
 * other) and baking is the faster. */
#ifndef RTL_BAKE
#define RTL_BAKE 1
#endif

typedef struct growable {
    rtl_vec3 *data;
    uint32_t n, cap;
} growable;

static int push(growable *g, rtl_vec3 v, uint32_t *index)
{
    if (g->n == g->cap) {
        uint32_t cap = g->cap ? g->cap * 2 : 1024;
        rtl_vec3 *d = rtl_grow_large(g->data, (size_t)g->n * sizeof *d, (size_t)cap * sizeof *d);
        if (!d)
            return 0;
        g->data = d, g->cap = cap;
    }
    *index = g->n;
    g->data[g->n++] = v;
    return 1;
}

typedef struct builder {
    const struct rtl_scene *s;
    const rtl_geometry_options *opt;
    rtl_geometry *g;
    growable vertices, normals;
    const rtl_vec3 *src_normals; /* the scene's per-mesh normals, or the cross-mesh bug's per-vertex ones */
    uint32_t nsrc_normals;
    rtl_vec3 *cross;             /* the latter, owned */
    uint32_t *vslot, *nslot; /* per source vertex / normal: its copy in the mesh being baked, or UINT32_MAX */
    double world_size;       /* largest world coordinate any ray or object reaches, for xform errors */
} builder;

/* The normal index a corner of scene triangle ti reads (source space). */
static uint32_t src_normal(const builder *b, const rtl_tri_info *ti, int k)
{
    return b->opt->bugs & RTL_BUG_CROSS_MESH_NORMALS ? ti->vi[k] : ti->ni[k];
}

static rtl_mat4 normal_matrix(const rtl_mat4 *m, const rtl_mat4 *inv, unsigned bugs)
{
    rtl_mat4 n = bugs & RTL_BUG_NORMALS_BY_M ? *m : rtl_mat4_transpose(inv);
    n.m[0][3] = n.m[1][3] = n.m[2][3] = 0.0; /* directions only */
    n.m[3][0] = n.m[3][1] = n.m[3][2] = 0.0, n.m[3][3] = 1.0;
    return n;
}

/* Copies scene mesh sm into a new geometry mesh: as it is (m NULL: block
 * 0 of vertices and normals holds the scene's own), or baked by m. */
static int add_mesh(builder *b, const rtl_mesh *sm, const rtl_mat4 *m, const rtl_mat4 *inv)
{
    const struct rtl_scene *s = b->s;
    rtl_geometry *g = b->g;
    uint32_t gm = g->nmeshes++, first = g->nstored;
    g->meshes[gm] = (rtl_mesh){first, sm->count, sm->smooth, sm->loose};
    rtl_mat4 nm = m ? normal_matrix(m, inv, b->opt->bugs) : rtl_mat4_identity();
    int flip = m && rtl_mat4_det3(m) < 0.0;
    for (uint32_t t = 0; t < sm->count; t++) {
        const rtl_tri_info *ti = &s->tri_info[sm->first + t];
        rtl_tri_info out = {{0, 0, 0}, {0, 0, 0}, gm};
        for (int k = 0; k < 3; k++) {
            uint32_t v = ti->vi[k], n = src_normal(b, ti, k);
            out.vi[k] = v, out.ni[k] = sm->smooth ? n : 0;
            if (!m)
                continue;
            if (b->vslot[v] == UINT32_MAX && !push(&b->vertices, rtl_mat4_point(m, s->vertices[v]), &b->vslot[v]))
                return 0;
            out.vi[k] = b->vslot[v];
            /* Normals go by M^-T and are not renormalised: interpolation
             * is then linear in them, so that shading normalises the same
             * vector as an instance that carries the object's normal out. */
            if (sm->smooth) {
                if (b->nslot[n] == UINT32_MAX && !push(&b->normals, rtl_mat4_dir(&nm, b->src_normals[n]), &b->nslot[n]))
                    return 0;
                out.ni[k] = b->nslot[n];
            }
        }
        /* A mirroring transform reverses the winding; swap it back, so that
         * the front stays the side M^-T carries the object's normal to. */
        rtl_tri_uv uv = s->tri_uv ? s->tri_uv[sm->first + t] : (rtl_tri_uv){{0, 0, 0}};
        if (flip) {
            uint32_t tv = out.vi[1], tn = out.ni[1], tt = uv.ti[1];
            out.vi[1] = out.vi[2], out.ni[1] = out.ni[2], uv.ti[1] = uv.ti[2];
            out.vi[2] = tv, out.ni[2] = tn, uv.ti[2] = tt;
        }
        if (g->tri_uv)
            g->tri_uv[g->nstored] = uv;
        g->tri_info[g->nstored++] = out;
    }
    if (m)
        for (uint32_t t = 0; t < sm->count; t++) {
            const rtl_tri_info *ti = &s->tri_info[sm->first + t];
            for (int k = 0; k < 3; k++) {
                b->vslot[ti->vi[k]] = UINT32_MAX;
                b->nslot[src_normal(b, ti, k)] = UINT32_MAX;
            }
        }
    return 1;
}

static rtl_xform make_xform(const builder *b, const rtl_mat4 *m, const rtl_mat4 *inv, rtl_vec3 motion)
{
    rtl_mat4 nm = normal_matrix(m, inv, b->opt->bugs);
    double cond = rtl_mat4_norm3(m) * rtl_mat4_norm3(inv);
    double shift = fmax(fabs(m->m[0][3]), fmax(fabs(m->m[1][3]), fabs(m->m[2][3])));
    /* Rounding o and d into the object's space moves a point by a few
     * ulps of the largest coordinate involved, magnified by the condition
     * number; 1e-5 is some 80 ulps of rtl_real. */
    int moving = motion.x != 0 || motion.y != 0 || motion.z != 0;
    return (rtl_xform){rtl_affine_from(inv), rtl_affine_from(m), rtl_affine_from(&nm),
                       (rtl_real)(1e-5 * cond * (b->world_size + shift)), motion, moving};
}

static uint32_t add_xform(builder *b, const rtl_mat4 *m, const rtl_mat4 *inv, rtl_vec3 motion)
{
    b->g->xforms[b->g->nxforms] = make_xform(b, m, inv, motion);
    return b->g->nxforms++;
}

/* The largest coordinate of object o's shape under m, and of the cameras:
 * how far from the origin rays start and hits lie. */
static double shape_size(const struct rtl_scene *s, const rtl_object *o, const rtl_mat4 *m, const rtl_aabb *mesh_box)
{
    rtl_aabb b;
    if (o->kind == RTL_OBJ_SPHERE) {
        const rtl_sphere_geom *sp = &s->spheres[o->shape];
        b = (rtl_aabb){v3_sub(sp->c, v3(sp->r, sp->r, sp->r)), v3_add(sp->c, v3(sp->r, sp->r, sp->r))};
    } else if (o->kind == RTL_OBJ_PLANE) {
        b = (rtl_aabb){s->planes[o->shape].p, s->planes[o->shape].p};
    } else {
        b = mesh_box[o->shape];
    }
    if (!(b.lo.x <= b.hi.x))
        return 0.0;
    double most = 0.0;
    for (int c = 0; c < 8; c++) {
        rtl_vec3 p = rtl_mat4_point(m, v3(c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z));
        most = fmax(most, fmax(fabs(p.x), fmax(fabs(p.y), fabs(p.z))));
    }
    return most;
}

static int alloc_arrays(rtl_geometry *g, const struct rtl_scene *s, uint32_t nstored, uint32_t nmeshes)
{
    size_t nobj = s->nobjects ? s->nobjects : 1;
    g->tri_info = rtl_alloc_large((size_t)(nstored ? nstored : 1) * sizeof *g->tri_info);
    g->meshes = malloc((size_t)(nmeshes ? nmeshes : 1) * sizeof *g->meshes);
    g->instances = malloc(nobj * sizeof *g->instances);
    g->xforms = malloc(nobj * sizeof *g->xforms);
    g->spheres = malloc((s->nspheres ? s->nspheres : 1) * sizeof *g->spheres);
    g->sphere_xform = malloc((s->nspheres ? s->nspheres : 1) * sizeof *g->sphere_xform);
    g->sphere_material = malloc((s->nspheres ? s->nspheres : 1) * sizeof *g->sphere_material);
    g->planes = malloc((s->nplanes ? s->nplanes : 1) * sizeof *g->planes);
    g->plane_material = malloc((s->nplanes ? s->nplanes : 1) * sizeof *g->plane_material);
    int ok = g->tri_info && g->meshes && g->instances && g->xforms && g->spheres && g->sphere_xform &&
             g->sphere_material && g->planes && g->plane_material;
    if (s->tri_uv)
        ok = ok && (g->tri_uv = rtl_alloc_large((size_t)(nstored ? nstored : 1) * sizeof *g->tri_uv));
    /* Which object a hit is on: what textures and emitters' lights look up. */
    int textured = rtl_scene_textured(s);
    if (textured || s->object_light)
        ok = ok && (g->instance_object = malloc(nobj * sizeof *g->instance_object)) &&
             (g->sphere_object = malloc(nobj * sizeof *g->sphere_object)) &&
             (g->plane_object = malloc(nobj * sizeof *g->plane_object));
    if (textured)
        ok = ok && (g->frames = malloc(nobj * sizeof *g->frames));
    return ok;
}

/* Whether each object is baked, and how much the layout will hold: a
 * baked object gets a mesh of its own, a shared mesh one for all its users. */
static int plan(builder *b, const uint32_t *users, uint8_t *baked, uint32_t *nstored, uint32_t *nmeshes)
{
    const struct rtl_scene *s = b->s;
    uint8_t *counted = calloc(s->nmeshes ? s->nmeshes : 1, 1);
    if (!counted)
        return 0;
    *nstored = *nmeshes = 0;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind > RTL_OBJ_INSTANCE || !s->meshes[obj->shape].count)
            continue;
        /* A moving object keeps its transform: where it stands depends on
         * the ray's time, so no world-space copy can stand for it. */
        baked[o] = !rtl_object_moves(obj) &&
                   (b->opt->flatten || obj->kind == RTL_OBJ_TRIANGLE || (RTL_BAKE && users[obj->shape] <= 1));
        if (!baked[o] && counted[obj->shape]++)
            continue;
        *nstored += s->meshes[obj->shape].count;
        (*nmeshes)++;
    }
    free(counted);
    return 1;
}

/* How many Mesh and MeshInstance objects draw each scene mesh, and the
 * largest world coordinate of the objects and cameras (for xform errors). */
static void survey(builder *b, const rtl_mat4 *mats, const rtl_aabb *mesh_box, uint32_t *users)
{
    const struct rtl_scene *s = b->s;
    for (uint32_t o = 0; o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        if (obj->kind == RTL_OBJ_MESH || obj->kind == RTL_OBJ_INSTANCE)
            users[obj->shape]++;
        double moved = fmax(fabs(obj->motion.x), fmax(fabs(obj->motion.y), fabs(obj->motion.z)));
        b->world_size = fmax(b->world_size, shape_size(s, obj, &mats[o], mesh_box) + moved);
    }
    for (int c = 0; c < s->ncameras; c++) {
        rtl_vec3 e = s->cameras[c].e;
        b->world_size = fmax(b->world_size, fmax(fabs(e.x), fmax(fabs(e.y), fabs(e.z))));
    }
}

/* A Mesh, Triangle or MeshInstance: an instance of its own baked copy, or
 * of the mesh it shares (stored once: shared[mesh] is its geometry mesh). */
static int place_triangles(builder *b, const rtl_object *obj, const rtl_mat4 *m, const rtl_mat4 *inv, int baked,
                           uint32_t *shared)
{
    rtl_geometry *g = b->g;
    const rtl_mesh *sm = &b->s->meshes[obj->shape];
    int identity = rtl_mat4_is_identity(m) && !rtl_object_moves(obj), ok = 1;
    if (!sm->count)
        return 1;
    rtl_instance in = {0, obj->material, obj->first, -1};
    if (g->instance_object)
        g->instance_object[g->ninstances] = (uint32_t)(obj - b->s->objects);
    if (baked) {
        in.mesh = g->nmeshes;
        ok = add_mesh(b, sm, identity ? NULL : m, inv);
    } else {
        if (shared[obj->shape] == UINT32_MAX) {
            shared[obj->shape] = g->nmeshes;
            ok = add_mesh(b, sm, NULL, NULL);
        }
        in.mesh = shared[obj->shape];
        in.xform = identity ? -1 : (int32_t)add_xform(b, m, inv, obj->motion);
    }
    g->instances[g->ninstances++] = in;
    return ok;
}

/* A sphere under a similarity stays a sphere; under anything else it is an
 * ellipsoid, kept in its own space with its transform, and so is a moving
 * sphere. */
static void place_sphere(builder *b, const rtl_object *obj, const rtl_mat4 *m, const rtl_mat4 *inv)
{
    rtl_geometry *g = b->g;
    rtl_sphere_geom sp = b->s->spheres[obj->shape];
    int32_t x = -1;
    if (rtl_object_moves(obj)) {
        x = (int32_t)add_xform(b, m, inv, obj->motion);
    } else if (!rtl_mat4_is_identity(m)) {
        double scale = rtl_mat4_similarity_scale(m);
        if (scale > 0.0)
            sp = (rtl_sphere_geom){rtl_mat4_point(m, sp.c), (rtl_real)(scale * sp.r)};
        else
            x = (int32_t)add_xform(b, m, inv, v3(0, 0, 0));
    }
    if (g->sphere_object)
        g->sphere_object[g->nspheres] = (uint32_t)(obj - b->s->objects);
    g->spheres[g->nspheres] = sp;
    g->sphere_xform[g->nspheres] = x;
    g->sphere_material[g->nspheres++] = obj->material;
}

static void place_plane(builder *b, const rtl_object *obj, const rtl_mat4 *m, const rtl_mat4 *inv)
{
    rtl_geometry *g = b->g;
    rtl_plane_geom pl = b->s->planes[obj->shape];
    if (!rtl_mat4_is_identity(m)) {
        rtl_mat4 nm = normal_matrix(m, inv, b->opt->bugs);
        pl = (rtl_plane_geom){rtl_mat4_point(m, pl.p), v3_normalize(rtl_mat4_dir(&nm, pl.n))};
    }
    if (g->plane_object)
        g->plane_object[g->nplanes] = (uint32_t)(obj - b->s->objects);
    g->planes[g->nplanes] = pl;
    g->plane_material[g->nplanes++] = obj->material;
}

/* 0 on no memory; -1 (after rtl_fail) when an object's matrix is singular. */
static int lay_out(builder *b, const rtl_mat4 *mats, const rtl_aabb *mesh_box)
{
    const struct rtl_scene *s = b->s;
    size_t nm = s->nmeshes ? s->nmeshes : 1;
    uint32_t *users = calloc(nm, sizeof *users), *shared = malloc(nm * sizeof *shared), nstored, nmeshes;
    uint8_t *baked = calloc(s->nobjects ? s->nobjects : 1, 1);
    int ok = users && shared && baked;
    if (ok) {
        survey(b, mats, mesh_box, users);
        memset(shared, 0xff, nm * sizeof *shared);
        ok = plan(b, users, baked, &nstored, &nmeshes) && alloc_arrays(b->g, s, nstored, nmeshes);
    }
    for (uint32_t o = 0; ok > 0 && o < s->nobjects; o++) {
        const rtl_object *obj = &s->objects[o];
        rtl_mat4 inv = rtl_mat4_identity();
        if (!rtl_mat4_is_identity(&mats[o]) && !rtl_mat4_invert(&mats[o], &inv)) {
            rtl_fail(RTL_ERROR_INVALID_SCENE, "%s: object %u: its transformations compose into a singular matrix",
                     s->path, o);
            ok = -1;
        } else if (obj->kind <= RTL_OBJ_INSTANCE) {
            if (b->g->frames)
                b->g->frames[o] = make_xform(b, &mats[o], &inv, obj->motion);
            ok = place_triangles(b, obj, &mats[o], &inv, baked[o], shared);
        } else if (obj->kind == RTL_OBJ_SPHERE) {
            if (b->g->frames)
                b->g->frames[o] = make_xform(b, &mats[o], &inv, obj->motion);
            place_sphere(b, obj, &mats[o], &inv);
        } else {
            if (b->g->frames)
                b->g->frames[o] = make_xform(b, &mats[o], &inv, obj->motion);
            place_plane(b, obj, &mats[o], &inv);
        }
    }
    free(users);
    free(shared);
    free(baked);
    return ok;
}

/* Object-space bounds of each scene mesh's vertices (unpadded). */
static rtl_aabb *mesh_boxes(const struct rtl_scene *s)
{
    rtl_aabb *box = malloc((s->nmeshes ? s->nmeshes : 1) * sizeof *box);
    for (uint32_t m = 0; box && m < s->nmeshes; m++) {
        box[m] = rtl_aabb_empty();
        for (uint32_t t = s->meshes[m].first; t < s->meshes[m].first + s->meshes[m].count; t++)
            for (int k = 0; k < 3; k++)
                box[m] = rtl_aabb_grow(box[m], s->vertices[s->tri_info[t].vi[k]]);
    }
    return box;
}

/* Block 0 of vertices and normals: the scene's own, which meshes stored as
 * they are refer to by the scene's indices. */
static int copy_sources(builder *b)
{
    const struct rtl_scene *s = b->s;
    if (b->opt->bugs & RTL_BUG_CROSS_MESH_NORMALS) {
        if (!(b->cross = rtl_scene_cross_normals(s)))
            return 0;
        b->src_normals = b->cross, b->nsrc_normals = s->nvertices;
    } else {
        b->src_normals = s->normals, b->nsrc_normals = s->nnormals;
    }
    size_t nv = (size_t)s->nvertices + 1, nn = (size_t)b->nsrc_normals + 1;
    if (!(b->vslot = malloc(nv * sizeof *b->vslot)) || !(b->nslot = malloc(nn * sizeof *b->nslot)))
        return 0;
    memset(b->vslot, 0xff, nv * sizeof *b->vslot);
    memset(b->nslot, 0xff, nn * sizeof *b->nslot);
    uint32_t i;
    for (uint32_t v = 0; v < s->nvertices; v++)
        if (!push(&b->vertices, s->vertices[v], &i))
            return 0;
    for (uint32_t n = 0; n < b->nsrc_normals; n++)
        if (!push(&b->normals, b->src_normals[n], &i))
            return 0;
    return 1;
}

static int make_tris(rtl_geometry *g)
{
    if (g->nstored && (!(g->tris = rtl_alloc_large((size_t)g->nstored * sizeof *g->tris)) ||
                       !(g->tri_normals = rtl_alloc_large((size_t)g->nstored * sizeof *g->tri_normals))))
        return 0;
    for (uint32_t t = 0; t < g->nstored; t++) {
        const uint32_t *vi = g->tri_info[t].vi;
        g->tris[t] = rtl_tri_geom_make(g->vertices[vi[0]], g->vertices[vi[1]], g->vertices[vi[2]]);
        g->tri_normals[t] = v3_normalize(rtl_tri_normal(&g->tris[t]));
    }
    return 1;
}

rtl_geometry *rtl_geometry_build(const struct rtl_scene *s, const rtl_geometry_options *opt)
{
    rtl_geometry *g = calloc(1, sizeof *g);
    builder b = {.s = s, .opt = opt, .g = g};
    rtl_mat4 *mats = malloc((s->nobjects ? s->nobjects : 1) * sizeof *mats);
    rtl_aabb *boxes = mesh_boxes(s);
    int ok = g && mats && boxes && copy_sources(&b);
    for (uint32_t o = 0; ok && o < s->nobjects; o++)
        mats[o] = rtl_scene_object_matrix(s, o, opt->bugs);
    ok = ok ? lay_out(&b, mats, boxes) : 0;
    if (g) {
        g->isect_eps = s->isect_eps;
        g->ntris = s->ntris;
        g->vertices = b.vertices.data, g->nvertices = b.vertices.n;
        g->normals = b.normals.data, g->nnormals = b.normals.n;
    } else {
        free(b.vertices.data), free(b.normals.data);
    }
    if (ok > 0 && !make_tris(g))
        ok = 0;
    free(mats), free(boxes), free(b.vslot), free(b.nslot), free(b.cross);
    if (ok <= 0) {
        rtl_geometry_free(g);
        if (ok == 0)
            rtl_fail(RTL_ERROR_OUT_OF_MEMORY, "%s: out of memory laying out the geometry", s->path);
        return NULL;
    }
    return g;
}

void rtl_geometry_free(rtl_geometry *g)
{
    if (!g)
        return;
    free(g->vertices);
    free(g->normals);
    free(g->tris);
    free(g->tri_normals);
    free(g->tri_info);
    free(g->tri_uv);
    free(g->instance_object);
    free(g->sphere_object);
    free(g->plane_object);
    free(g->frames);
    free(g->meshes);
    free(g->instances);
    free(g->xforms);
    free(g->spheres);
    free(g->sphere_xform);
    free(g->sphere_material);
    free(g->planes);
    free(g->plane_material);
    free(g);
}

uint32_t rtl_geometry_instance_of(const rtl_geometry *g, uint32_t id)
{
    /* The last instance whose first id is <= id (firsts increase). */
    uint32_t lo = 0, hi = g->ninstances;
    while (hi - lo > 1) {
        uint32_t mid = lo + (hi - lo) / 2;
        if (g->instances[mid].first <= id)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double rtl_geometry_bytes(const rtl_geometry *g)
{
    return (double)g->nvertices * sizeof *g->vertices + (double)g->nnormals * sizeof *g->normals +
           (double)g->nstored * (sizeof *g->tris + sizeof *g->tri_normals + sizeof *g->tri_info) +
           (double)g->nmeshes * sizeof *g->meshes +
           (double)g->ninstances * sizeof *g->instances + (double)g->nxforms * sizeof *g->xforms +
           (double)g->nspheres * (sizeof *g->spheres + sizeof *g->sphere_xform + sizeof *g->sphere_material) +
           (double)g->nplanes * (sizeof *g->planes + sizeof *g->plane_material);
}

int rtl_geometry_moving(const rtl_geometry *g)
{
    for (uint32_t i = 0; i < g->nxforms; i++)
        if (g->xforms[i].moving)
            return 1;
    return 0;
}
