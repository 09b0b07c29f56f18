/* The loaded scene: what the parser produces and every later stage reads.
 *
 * Primitive ids are one number space, so hit records and accelerator
 * statistics need no tagged unions:
 *   [0, ntris)                          triangles (of meshes, then loose ones)
 *   [ntris, ntris + nspheres)           spheres
 *   [ntris + nspheres, nprims)          planes
 * Each primitive knows its object; the object knows its material. */
#ifndef RTL_SCENE_H
#define RTL_SCENE_H

#include <stdatomic.h>
#include <stdint.h>

#include "camera/camera.h"
#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "materials/material.h"

typedef enum rtl_object_kind { RTL_OBJ_MESH, RTL_OBJ_TRIANGLE, RTL_OBJ_SPHERE, RTL_OBJ_PLANE } rtl_object_kind;

typedef struct rtl_object {
    rtl_object_kind kind;
    uint32_t material; /* index into materials */
    uint32_t first;    /* first primitive id */
    uint32_t count;    /* primitives */
    int smooth;        /* meshes: interpolate vertex normals */
} rtl_object;

typedef struct rtl_tri_info {
    uint32_t vi[3];  /* vertex indices (0-based) */
    uint32_t ni[3];  /* smooth meshes: indices into normals */
    uint32_t object; /* index into objects */
} rtl_tri_info;

typedef struct rtl_point_light {
    rtl_vec3 position, intensity;
} rtl_point_light;

#include "accel/accel.h"

typedef struct rtl_stat {
    char name[40];
    double value;
} rtl_stat;

struct rtl_scene {
    char path[4096];

    /* Scene-wide parameters */
    int max_depth;
    rtl_vec3 background;
    float shadow_eps, isect_eps;
    rtl_vec3 ambient_light;

    rtl_camera *cameras;
    int ncameras;
    rtl_point_light *lights;
    int nlights;
    rtl_material *materials;
    int nmaterials;

    rtl_vec3 *vertices;
    uint32_t nvertices;
    /* Smooth-mesh vertex normals, one per (mesh, vertex) pair: a vertex
     * two meshes share gets a normal in each, from that mesh's faces. */
    rtl_vec3 *normals;
    uint32_t nnormals;
    rtl_vec3 *cross_normals; /* one per vertex over all smooth meshes: the cross-mesh-normals bug; on demand */

    rtl_object *objects;
    uint32_t nobjects;

    rtl_tri_geom *tris;
    rtl_tri_info *tri_info;
    uint32_t ntris;
    rtl_sphere_geom *spheres;
    uint32_t *sphere_object;
    uint32_t nspheres;
    rtl_plane_geom *planes;
    uint32_t *plane_object;
    uint32_t nplanes;

    char **warnings;
    int nwarnings;

    double parse_ms, build_ms;

    /* The committed accelerator and the settings it was built with. */
    rtl_accel *accel;
    char accel_key[128];

    /* Statistics of the accelerator and of the last render with stats on. */
    rtl_counters render_counters;
    int have_render_counters;
    rtl_stat stats[32];
    int nstats;

    atomic_long progress_done, progress_total;
    atomic_int cancel;
};

static inline uint32_t rtl_scene_nprims(const struct rtl_scene *s) { return s->ntris + s->nspheres + s->nplanes; }

/* The object (hence material and shading mode) a primitive belongs to. */
static inline uint32_t rtl_prim_object(const struct rtl_scene *s, uint32_t prim)
{
    if (prim < s->ntris)
        return s->tri_info[prim].object;
    prim -= s->ntris;
    if (prim < s->nspheres)
        return s->sphere_object[prim];
    return s->plane_object[prim - s->nspheres];
}

/* Fills tris from tri_info and vertices, and the smooth vertex normals.
 * Called once by the parser when all geometry is in; 0 on no memory. */
int rtl_scene_finish_geometry(struct rtl_scene *s);

/* Fills cross_normals (once): each vertex's normal averaged over the faces
 * of every smooth mesh that uses it. Returns 0 on no memory. */
int rtl_scene_cross_normals(struct rtl_scene *s);

/* Adds one line to the scene's warnings (copied). Returns 0 on no memory. */
int rtl_scene_warn(struct rtl_scene *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Frees everything the scene owns, including its accelerator. */
void rtl_scene_destroy(struct rtl_scene *s);

#endif
