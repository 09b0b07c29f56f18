/* The loaded scene: what the file describes, resolved (ids to indices,
 * PLY files read, instances to their meshes), each object in its own space
 * with its transformations still a list. The layout a render traces is
 * built from this at commit (scene/geometry.h), so that settings which
 * change it (instances flatten, the transformation bugs) need no reload;
 * it and everything else renders make belong to the scene's render
 * context (render/context.h), not to the scene. */
#ifndef RTL_SCENE_H
#define RTL_SCENE_H

#include <stdint.h>

#include "camera/camera.h"
#include "lights/light.h"
#include "materials/material.h"
#include "math/mat4.h"
#include "scene/geometry.h"
#include "textures/texture.h"

enum { RTL_OBJECT_TEXTURES = 4 };

typedef enum rtl_object_kind {
    RTL_OBJ_MESH,
    RTL_OBJ_TRIANGLE,
    RTL_OBJ_INSTANCE, /* a MeshInstance */
    RTL_OBJ_SPHERE,
    RTL_OBJ_PLANE
} rtl_object_kind;

/* One object of the file, in primitive id order: meshes, triangles,
 * mesh instances, spheres, planes. */
typedef struct rtl_object {
    rtl_object_kind kind;
    uint32_t material;
    /* MESH, TRIANGLE, INSTANCE: the mesh it draws (an instance's: its
     * base's, followed to a Mesh); SPHERE, PLANE: index into spheres,
     * planes. */
    uint32_t shape;
    uint32_t first;             /* MESH, TRIANGLE, INSTANCE: primitive id of its first triangle */
    uint32_t xf_first, xf_count; /* its Transformations: xf_list[xf_first ..], first applied first */
    int32_t base;               /* INSTANCE: the object it instances; -1 otherwise */
    uint8_t reset;              /* INSTANCE: _resetTransform */
    rtl_vec3 motion;            /* MotionBlur: world translation over the exposure (zero: none) */
    /* Textures: indices into the scene's textures, at most one of each
     * role (an instance without its own: its base's). */
    int16_t texture[RTL_OBJECT_TEXTURES];
    uint8_t ntextures;
    uint8_t file_kind; /* its element in the file (parse/objects.c's kinds: Mesh, LightMesh, ...) */
} rtl_object;

static inline int rtl_object_moves(const rtl_object *o) { return o->motion.x != 0 || o->motion.y != 0 || o->motion.z != 0; }

struct rtl_scene {
    char path[4096];

    /* Scene-wide parameters */
    int max_depth;
    rtl_vec3 background;
    rtl_real shadow_eps, isect_eps;
    rtl_vec3 ambient_light;

    rtl_camera *cameras; /* in world space: their transformations applied */
    int ncameras;
    rtl_light *lights; /* likewise; every kind in one table (lights/light.h) */
    int nlights;
    int light_dims; /* the sampler dimensions a bounce's lights draw (rtl_lights_index) */
    int ninfinite;  /* lights an escaped ray sees */
    /* Per object, the index of the light it is (an emitter's), else -1;
     * NULL in a scene without emitters. What a ray that meets an emitter
     * asks for its light's pdf (multiple importance sampling). */
    int32_t *object_light;
    rtl_material *materials;
    int nmaterials;

    /* The objects as the file has them, each in its own space. */
    rtl_vec3 *vertices;
    uint32_t nvertices;
    rtl_tri_info *tri_info; /* the meshes' triangles (vi into vertices, ni into normals) */
    uint32_t nstored;
    /* Smooth meshes' vertex normals, one per (mesh, vertex) pair: a vertex
     * two meshes share gets a normal in each, from that mesh's faces. */
    rtl_vec3 *normals;
    uint32_t nnormals;
    rtl_mesh *meshes;
    uint32_t nmeshes;
    rtl_sphere_geom *spheres;
    uint32_t nspheres;
    rtl_plane_geom *planes;
    uint32_t nplanes;
    /* TexCoordData, then the PLY files' (u v pairs), and per stored
     * triangle the indices of its corners' (NULL while no triangle has
     * any; UINT32_MAX for one without). */
    rtl_real *uv;
    uint32_t nuv;
    rtl_tri_uv *tri_uv;
    rtl_object *objects;
    uint32_t nobjects;
    /* Textures.Images, each read once and its pyramid built, and
     * Textures.TextureMap. background_texture: the replace_background one
     * (-1: none). */
    struct rtl_mipmap **images;
    char (*image_ids)[64];
    int nimages;
    rtl_texture *textures;
    int ntextures;
    int background_texture;
    rtl_mat4 *transforms; /* Scene.Transformations, each a matrix */
    uint32_t ntransforms;
    uint32_t *xf_list; /* the objects' Transformations lists, as indices into transforms */
    uint32_t nxf_list;
    uint32_t ntris; /* triangle ids: every Mesh, Triangle and MeshInstance's triangles */

    /* Elements and attributes the renderer does not implement, one line
     * each; a render refuses the scene while there are any, unless the
     * allow-unsupported setting is on. */
    char **unsupported;
    int nunsupported;

    double parse_ms;
    double ply_saved_ms; /* PLY reading the sequence's cache saved (rtl_scene_load_next) */
    int reused;        /* the render context came from the previous scene */
    double reused_ms;  /* the layout and build time that saved */
    struct rtl_file_cache *file_cache; /* of a sequence of scenes (rtl_scene_load_next) */

    /* What commits and renders made of the scene (render/context.h). The
     * API creates, hands over and frees it; the parser and the scene
     * module never touch it. */
    struct rtl_context *ctx;

    /* precision double: the same file loaded by librtlab_double (an
     * rtld_scene handle, api/precision.h), made on the first double commit;
     * twin_active while the last commit was the twin's, whose timings,
     * statistics and progress the getters then report. */
    void *twin;
    int twin_active;
};

/* Whether any object carries a texture. */
static inline int rtl_scene_textured(const struct rtl_scene *s)
{
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].ntextures)
            return 1;
    return 0;
}

static inline uint32_t rtl_scene_nprims(const struct rtl_scene *s) { return s->ntris + s->nspheres + s->nplanes; }

/* The matrix that takes object o (a mesh, triangle, instance, sphere or
 * plane) from its own space to the world: its Transformations composed,
 * first applied first, then for an instance its base's unless
 * _resetTransform. bugs (rtl_bug bits) may compose it the wrong way. */
rtl_mat4 rtl_scene_object_matrix(const struct rtl_scene *s, uint32_t o, unsigned bugs);

/* Computes the smooth meshes' vertex normals (once, by the parser when
 * all geometry is in); 0 on no memory. */
int rtl_scene_smooth_normals(struct rtl_scene *s);

/* One normal per vertex over the faces of every smooth mesh that uses it
 * (the cross-mesh-normals bug); malloc'ed, NULL on no memory. */
rtl_vec3 *rtl_scene_cross_normals(const struct rtl_scene *s);

/* Adds one line to the scene's unsupported list (copied). 0 on no memory. */
int rtl_scene_unsupported_add(struct rtl_scene *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Frees everything the scene owns except its render context and PLY cache
 * (the API's). */
void rtl_scene_destroy(struct rtl_scene *s);

#endif
