#include "scene/scene.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/milestones.h"
#include "textures/mipmap.h"
#include "util/alloc.h"

/* An object's own list: "t1 r2 s3" is S3·R2·T1, the first named applied
 * first; the reversed-transforms bug multiplies the other way round. */
static rtl_mat4 own_matrix(const struct rtl_scene *s, const rtl_object *o, unsigned bugs)
{
    rtl_mat4 m = rtl_mat4_identity();
    for (uint32_t i = 0; i < o->xf_count; i++) {
        const rtl_mat4 *t = &s->transforms[s->xf_list[o->xf_first + i]];
        m = bugs & RTL_BUG_REVERSED_TRANSFORMS ? rtl_mat4_mul(&m, t) : rtl_mat4_mul(t, &m);
    }
    return m;
}

rtl_mat4 rtl_scene_object_matrix(const struct rtl_scene *s, uint32_t o, unsigned bugs)
{
    /* An instance's transform is applied after its base's, down the chain
     * until a _resetTransform (the parser has ruled out cycles). */
    rtl_mat4 m = rtl_mat4_identity();
    for (;;) {
        const rtl_object *obj = &s->objects[o];
        rtl_mat4 own = own_matrix(s, obj, bugs);
        m = rtl_mat4_mul(&m, &own);
        int reset = obj->reset && !(bugs & RTL_BUG_IGNORE_RESET);
        if (obj->kind != RTL_OBJ_INSTANCE || reset)
            return m;
        o = (uint32_t)obj->base;
    }
}

static rtl_vec3 face_normal(const struct rtl_scene *s, const rtl_tri_info *ti)
{
    rtl_vec3 a = s->vertices[ti->vi[0]];
    return v3_cross(v3_sub(s->vertices[ti->vi[1]], a), v3_sub(s->vertices[ti->vi[2]], a));
}

/* Smooth shading: a vertex's normal is the sum of the unnormalised face
 * normals (length = twice the area) of its mesh's triangles that use it,
 * i.e. an area-weighted average. Meshes that share a vertex each get their
 * own normal there, which is what the course's reference images show
 * (akif_uslu/low_poly_smooth differs visibly otherwise). */
static void mesh_normals(struct rtl_scene *s, const rtl_mesh *mesh, uint32_t *slot)
{
    uint32_t end = mesh->first + mesh->count;
    for (uint32_t t = mesh->first; t < end; t++) {
        rtl_tri_info *ti = &s->tri_info[t];
        rtl_vec3 n = face_normal(s, ti);
        for (int k = 0; k < 3; k++) {
            uint32_t v = ti->vi[k];
            if (slot[v] == UINT32_MAX) {
                slot[v] = s->nnormals++;
                s->normals[slot[v]] = v3(0, 0, 0);
            }
            ti->ni[k] = slot[v];
            s->normals[slot[v]] = v3_add(s->normals[slot[v]], n);
        }
    }
    for (uint32_t t = mesh->first; t < end; t++)
        for (int k = 0; k < 3; k++) {
            uint32_t *sl = &slot[s->tri_info[t].vi[k]];
            if (*sl != UINT32_MAX)
                s->normals[*sl] = v3_normalize(s->normals[*sl]);
            *sl = UINT32_MAX;
        }
}

int rtl_scene_smooth_normals(struct rtl_scene *s)
{
    size_t corners = 0;
    for (uint32_t m = 0; m < s->nmeshes; m++)
        if (s->meshes[m].smooth)
            corners += 3 * (size_t)s->meshes[m].count;
    if (!corners)
        return 1;
    uint32_t *slot = rtl_alloc_large((size_t)s->nvertices * sizeof *slot);
    s->normals = rtl_alloc_large(corners * sizeof *s->normals);
    if (!slot || !s->normals) {
        free(slot);
        return 0;
    }
    memset(slot, 0xff, (size_t)s->nvertices * sizeof *slot);
    for (uint32_t m = 0; m < s->nmeshes; m++)
        if (s->meshes[m].smooth)
            mesh_normals(s, &s->meshes[m], slot);
    free(slot);
    return 1;
}

rtl_vec3 *rtl_scene_cross_normals(const struct rtl_scene *s)
{
    rtl_vec3 *n = rtl_calloc_large(s->nvertices ? s->nvertices : 1, sizeof *n);
    if (!n)
        return NULL;
    for (uint32_t t = 0; t < s->nstored; t++) {
        const rtl_tri_info *ti = &s->tri_info[t];
        if (!s->meshes[ti->mesh].smooth)
            continue;
        rtl_vec3 f = face_normal(s, ti);
        for (int k = 0; k < 3; k++)
            n[ti->vi[k]] = v3_add(n[ti->vi[k]], f);
    }
    for (uint32_t v = 0; v < s->nvertices; v++)
        n[v] = v3_normalize(n[v]);
    return n;
}

int rtl_scene_unsupported_add(struct rtl_scene *s, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    char **grown = realloc(s->unsupported, (size_t)(s->nunsupported + 1) * sizeof *grown);
    if (!grown)
        return 0;
    s->unsupported = grown;
    if (!(s->unsupported[s->nunsupported] = strdup(line)))
        return 0;
    s->nunsupported++;
    return 1;
}

void rtl_scene_destroy(struct rtl_scene *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->nunsupported; i++)
        free(s->unsupported[i]);
    free(s->unsupported);
    free(s->cameras);
    /* Through each kind's table, not lights/light.c: the scene module sits
     * below the kinds (their parsers read into it). */
    for (int i = 0; i < s->nlights; i++)
        if (s->lights[i].type && s->lights[i].type->release)
            s->lights[i].type->release(&s->lights[i]);
    free(s->lights);
    free(s->object_light);
    free(s->materials);
    free(s->vertices);
    free(s->tri_info);
    free(s->uv);
    free(s->tri_uv);
    for (int i = 0; i < s->nimages; i++)
        rtl_mipmap_free(s->images[i]);
    free(s->images);
    free(s->image_ids);
    free(s->textures);
    free(s->normals);
    free(s->meshes);
    free(s->spheres);
    free(s->planes);
    free(s->objects);
    free(s->transforms);
    free(s->xf_list);
    free(s);
}
