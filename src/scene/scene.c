#include "scene/scene.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "accel/accel.h"

/* Smooth shading: a vertex's normal is the sum of the unnormalised face
 * normals (length = twice the area) of its mesh's triangles that use it,
 * i.e. an area-weighted average. Meshes that share a vertex each get their
 * own normal there, which is what the course's reference images show
 * (akif_uslu/low_poly_smooth differs visibly otherwise). */
static void mesh_normals(struct rtl_scene *s, const rtl_object *mesh, uint32_t *slot)
{
    uint32_t end = mesh->first + mesh->count;
    for (uint32_t t = mesh->first; t < end; t++) {
        rtl_tri_info *ti = &s->tri_info[t];
        rtl_vec3 n = rtl_tri_normal(&s->tris[t]);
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

int rtl_scene_finish_geometry(struct rtl_scene *s)
{
    for (uint32_t t = 0; t < s->ntris; t++) {
        const uint32_t *vi = s->tri_info[t].vi;
        s->tris[t] = rtl_tri_geom_make(s->vertices[vi[0]], s->vertices[vi[1]], s->vertices[vi[2]]);
    }
    size_t corners = 0;
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].smooth)
            corners += 3 * (size_t)s->objects[o].count;
    if (!corners)
        return 1;
    uint32_t *slot = malloc((size_t)s->nvertices * sizeof *slot);
    s->normals = malloc(corners * sizeof *s->normals);
    if (!slot || !s->normals) {
        free(slot);
        return 0;
    }
    memset(slot, 0xff, (size_t)s->nvertices * sizeof *slot);
    for (uint32_t o = 0; o < s->nobjects; o++)
        if (s->objects[o].smooth)
            mesh_normals(s, &s->objects[o], slot);
    free(slot);
    return 1;
}

int rtl_scene_cross_normals(struct rtl_scene *s)
{
    if (s->cross_normals || !s->nvertices)
        return 1;
    if (!(s->cross_normals = calloc(s->nvertices, sizeof *s->cross_normals)))
        return 0;
    for (uint32_t t = 0; t < s->ntris; t++) {
        const rtl_tri_info *ti = &s->tri_info[t];
        if (!s->objects[ti->object].smooth)
            continue;
        rtl_vec3 n = rtl_tri_normal(&s->tris[t]);
        for (int k = 0; k < 3; k++)
            s->cross_normals[ti->vi[k]] = v3_add(s->cross_normals[ti->vi[k]], n);
    }
    for (uint32_t v = 0; v < s->nvertices; v++)
        s->cross_normals[v] = v3_normalize(s->cross_normals[v]);
    return 1;
}

int rtl_scene_warn(struct rtl_scene *s, const char *fmt, ...)
{
    char line[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    char **grown = realloc(s->warnings, (size_t)(s->nwarnings + 1) * sizeof *grown);
    if (!grown)
        return 0;
    s->warnings = grown;
    if (!(s->warnings[s->nwarnings] = strdup(line)))
        return 0;
    s->nwarnings++;
    return 1;
}

void rtl_scene_destroy(struct rtl_scene *s)
{
    if (!s)
        return;
    rtl_accel_release(s->accel);
    for (int i = 0; i < s->nwarnings; i++)
        free(s->warnings[i]);
    free(s->warnings);
    free(s->cameras);
    free(s->lights);
    free(s->materials);
    free(s->vertices);
    free(s->normals);
    free(s->cross_normals);
    free(s->objects);
    free(s->tris);
    free(s->tri_info);
    free(s->spheres);
    free(s->sphere_object);
    free(s->planes);
    free(s->plane_object);
    free(s);
}
