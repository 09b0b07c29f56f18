/* The geometry a render traces: the scene's objects laid out for ray
 * queries under the settings that change the layout. Accelerators and
 * shading read only this, never the file's description (scene.h).
 *
 * Primitive ids are one number space, so hit records and tie-breaks need
 * no tagged unions, and they do not depend on the layout:
 *   [0, ntris)                          triangles, instance by instance
 *   [ntris, ntris + nspheres)           spheres
 *   [ntris + nspheres, nprims)          planes
 *
 * Layout (rtl_geometry_build):
 *  - a Mesh or Triangle that nothing instances is baked: its triangles
 *    stored in world space, drawn by one instance without a transform;
 *  - a mesh that MeshInstances share is stored once in its own space and
 *    drawn by one instance per Mesh/MeshInstance, each with its transform;
 *  - "flatten" bakes every instance: world-space copies, one mesh each;
 *  - a sphere under a similarity (rotation, uniform scale, translation)
 *    is baked into a sphere; any other transform makes it an ellipsoid,
 *    intersected in its own space; planes are always baked.
 * An object without a transformation pays nothing either way. */
#ifndef RTL_GEOMETRY_H
#define RTL_GEOMETRY_H

#include <stddef.h>
#include <stdint.h>

#include "geometry/plane.h"
#include "geometry/sphere.h"
#include "geometry/triangle.h"
#include "scene/instance.h"

struct rtl_scene;

typedef struct rtl_mesh {
    uint32_t first, count; /* stored triangles */
    uint8_t smooth;        /* interpolate vertex normals */
    uint8_t loose;         /* a file's Triangle, not a Mesh (mesh-aabb boxes meshes only) */
} rtl_mesh;

typedef struct rtl_tri_info {
    uint32_t vi[3]; /* vertex indices (0-based) */
    uint32_t ni[3]; /* smooth meshes: indices into normals */
    uint32_t mesh;  /* index into meshes */
} rtl_tri_info;

/* A triangle's corners' texture coordinates: indices into the scene's uv
 * pairs, UINT32_MAX for none. */
typedef struct rtl_tri_uv {
    uint32_t ti[3];
} rtl_tri_uv;

typedef struct rtl_geometry {
    rtl_real isect_eps; /* the scene's IntersectionTestEpsilon, for Moller-Trumbore */

    rtl_vec3 *vertices;
    uint32_t nvertices;
    rtl_vec3 *normals; /* smooth meshes' vertex normals in their mesh's space (unit unless baked by M^-T) */
    uint32_t nnormals;

    rtl_tri_geom *tris; /* Moller-Trumbore form of each stored triangle */
    /* Each stored triangle's unit geometric normal, normalize(e1 x e2):
     * the world normal of an untransformed one, made once, not at every
     * hit, whose square root and division were the longest chain of a
     * Cornell box hit's set-up (render/trace.c). */
    rtl_vec3 *tri_normals;
    rtl_tri_info *tri_info;
    rtl_tri_uv *tri_uv; /* NULL: no texture coordinates in the scene */
    uint32_t nstored;
    rtl_mesh *meshes;
    uint32_t nmeshes;
    rtl_instance *instances; /* in primitive id order */
    uint32_t ninstances;
    rtl_xform *xforms;
    uint32_t nxforms;
    uint32_t ntris; /* triangle ids */

    rtl_sphere_geom *spheres;  /* in their own space when sphere_xform >= 0 */
    int32_t *sphere_xform;
    uint32_t *sphere_material;
    uint32_t nspheres;
    rtl_plane_geom *planes;
    uint32_t *plane_material;
    uint32_t nplanes;

    /* Textured scenes only (NULL otherwise): the scene object behind each
     * instance, sphere and plane, and each object's own frame (its whole
     * transformation, whether or not the layout baked it), where
     * textures are looked up. */
    uint32_t *instance_object, *sphere_object, *plane_object;
    rtl_xform *frames;
} rtl_geometry;

/* What changes the layout: the "instances" setting, and the teaching bugs
 * that live in the geometry (rtl_bug bits of RTL_BUGS_GEOMETRY). */
typedef struct rtl_geometry_options {
    int flatten;
    unsigned bugs;
} rtl_geometry_options;

/* Lays out the scene's objects; NULL after rtl_fail() (no memory, or a
 * transform that composes into a singular matrix). */
rtl_geometry *rtl_geometry_build(const struct rtl_scene *scene, const rtl_geometry_options *opt);
void rtl_geometry_free(rtl_geometry *g);

static inline uint32_t rtl_geometry_nprims(const rtl_geometry *g) { return g->ntris + g->nspheres + g->nplanes; }

/* The instance that draws triangle id (id < ntris). */
uint32_t rtl_geometry_instance_of(const rtl_geometry *g, uint32_t id);

/* The stored triangle behind triangle id of instance inst. */
static inline uint32_t rtl_instance_stored(const rtl_geometry *g, const rtl_instance *inst, uint32_t id)
{
    return g->meshes[inst->mesh].first + (id - inst->first);
}

/* Whether anything moves (a transform with MotionBlur): rays need times. */
int rtl_geometry_moving(const rtl_geometry *g);

/* Bytes of the arrays above, for --stats. */
double rtl_geometry_bytes(const rtl_geometry *g);

#endif
