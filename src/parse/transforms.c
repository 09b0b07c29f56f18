#include "parse/transforms.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct kind {
    const char *name;
    char letter;
    int nnumbers;
} kind;

static const kind kinds[] = {{"Translation", 't', 3}, {"Scaling", 's', 3}, {"Rotation", 'r', 4}, {"Composite", 'c', 16}};
enum { NKINDS = sizeof kinds / sizeof kinds[0] };

/* One definition's _data as a matrix; the errors a matrix can have are
 * named here, where the numbers are. */
static int to_matrix(const rtl_json *p, const kind *k, const double *d, const char *path, rtl_mat4 *m)
{
    switch (k->letter) {
    case 't': *m = rtl_mat4_translate(d[0], d[1], d[2]); break;
    case 's':
        if (d[0] == 0.0 || d[1] == 0.0 || d[2] == 0.0)
            return rtl_json_fail(p, path, "a zero scale makes the matrix singular");
        *m = rtl_mat4_scale(d[0], d[1], d[2]);
        break;
    case 'r':
        if (d[1] == 0.0 && d[2] == 0.0 && d[3] == 0.0)
            return rtl_json_fail(p, path, "the rotation axis is zero");
        *m = rtl_mat4_rotate(d[0], d[1], d[2], d[3]);
        break;
    default:
        for (int i = 0; i < 16; i++)
            m->m[i / 4][i % 4] = d[i];
        if (!rtl_mat4_is_affine(m))
            return rtl_json_fail(p, path, "the last row must be 0 0 0 1 (projective transforms are not supported)");
    }
    return rtl_check_transform(p, path, m);
}

int rtl_check_transform(const rtl_json *p, const char *path, const rtl_mat4 *m)
{
    rtl_mat4 inv;
    if (!rtl_mat4_invert(m, &inv))
        return rtl_json_fail(p, path, "the matrix is singular");
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            if (!(fabs(m->m[i][j]) < RTL_REAL_MAX && fabs(inv.m[i][j]) < RTL_REAL_MAX))
                return rtl_json_fail(p, path, "the matrix or its inverse overflows single precision");
    return 1;
}

static int parse_one(rtl_json *p, const kind *k, const cJSON *item, const char *path)
{
    static const char *const known[] = {"_id", "_data", NULL};
    struct rtl_scene *s = p->s;
    if (!rtl_json_expect_object(p, item, path) || !rtl_json_check_keys(p, item, path, k->name, known))
        return 0;
    rtl_json_path sub;
    rtl_json_join(sub, path, "_id");
    char buf[40];
    const cJSON *id = rtl_json_key(item, "_id");
    const char *text = id ? rtl_json_scalar_text(id, buf, sizeof buf) : NULL;
    if (!id)
        return rtl_json_fail(p, sub, "missing required key");
    if (!text || strlen(text) > 32)
        return rtl_json_fail(p, sub, "expected a short string or number");
    double d[16];
    rtl_json_join(sub, path, "_data");
    if (!rtl_json_get_numbers(p, item, path, "_data", d, k->nnumbers, NULL) ||
        !to_matrix(p, k, d, sub, &s->transforms[s->ntransforms]))
        return 0;
    snprintf(p->xf_id[s->ntransforms++], sizeof p->xf_id[0], "%c%s", k->letter, text);
    return 1;
}

int rtl_parse_transformations(rtl_json *p, const cJSON *sc)
{
    static const char *const known[] = {"Translation", "Scaling", "Rotation", "Composite", NULL};
    const cJSON *xf = rtl_json_key(sc, "Transformations");
    if (!xf)
        return 1;
    if (!rtl_json_expect_object(p, xf, "Scene.Transformations") ||
        !rtl_json_check_keys(p, xf, "Scene.Transformations", "Transformations", known))
        return 0;
    int total = 0;
    for (int k = 0; k < NKINDS; k++)
        total += rtl_json_count(rtl_json_key(xf, kinds[k].name));
    struct rtl_scene *s = p->s;
    if (total && (!(s->transforms = malloc((size_t)total * sizeof *s->transforms)) ||
                  !(p->xf_id = malloc((size_t)total * sizeof *p->xf_id))))
        return rtl_json_oom(p, "Scene.Transformations");
    for (int k = 0; k < NKINDS; k++) {
        const cJSON *list = rtl_json_key(xf, kinds[k].name);
        int i = 0;
        RTL_JSON_EACH(list, item)
        {
            rtl_json_path path;
            rtl_json_item_path(path, "Scene.Transformations", kinds[k].name, list, i++);
            if (!parse_one(p, &kinds[k], item, path))
                return 0;
        }
    }
    return 1;
}

/* The transform a token such as "r2" names, or -1 after a failure. */
static long lookup(const rtl_json *p, const char *token, const char *path)
{
    const kind *k = NULL;
    for (int i = 0; i < NKINDS && !k; i++)
        k = kinds[i].letter == token[0] ? &kinds[i] : NULL;
    if (!k || !token[1])
        return rtl_json_fail(p, path, "'%.40s' is not a transformation (t, r, s or c followed by an _id)", token), -1;
    long found = -1;
    for (uint32_t i = 0; i < p->s->ntransforms; i++) {
        if (strcmp(p->xf_id[i], token))
            continue;
        if (found >= 0)
            return rtl_json_fail(p, path, "'%s' is ambiguous: two %ss have _id %s", token, k->name, token + 1), -1;
        found = (long)i;
    }
    if (found < 0)
        rtl_json_fail(p, path, "'%.40s' is not defined (no %s with _id %.32s in Scene.Transformations)", token, k->name,
                      token + 1);
    return found;
}

/* Calls add(ctx, index) for each transform obj's list names, in order. */
static int each_named(rtl_json *p, const cJSON *obj, const char *base, int (*add)(rtl_json *, void *, uint32_t),
                      void *ctx)
{
    rtl_json_path path;
    rtl_json_join(path, base, "Transformations");
    const cJSON *list = rtl_json_key(obj, "Transformations");
    if (!list)
        return 1;
    if (!cJSON_IsString(list))
        return rtl_json_fail(p, path, "expected a string such as \"t1 r2\"");
    for (const char *c = list->valuestring; *c;) {
        while (*c == ' ' || *c == '\t' || *c == '\n' || *c == '\r')
            c++;
        size_t n = strcspn(c, " \t\n\r");
        if (!n)
            break;
        char token[48];
        snprintf(token, sizeof token, "%.*s", (int)(n < 47 ? n : 47), c);
        long i = lookup(p, token, path);
        if (i < 0 || !add(p, ctx, (uint32_t)i))
            return 0;
        c += n;
    }
    return 1;
}

static int append(rtl_json *p, void *ctx, uint32_t index)
{
    (void)ctx;
    struct rtl_scene *s = p->s;
    if (s->nxf_list == p->xf_cap) {
        size_t cap = p->xf_cap ? 2 * p->xf_cap : 64;
        uint32_t *grown = realloc(s->xf_list, cap * sizeof *grown);
        if (!grown)
            return rtl_json_oom(p, "Scene.Objects");
        s->xf_list = grown, p->xf_cap = cap;
    }
    s->xf_list[s->nxf_list++] = index;
    return 1;
}

int rtl_parse_transform_list(rtl_json *p, const cJSON *obj, const char *path, uint32_t *first, uint32_t *count)
{
    *first = p->s->nxf_list;
    int ok = each_named(p, obj, path, append, NULL);
    *count = p->s->nxf_list - *first;
    return ok;
}

static int compose(rtl_json *p, void *ctx, uint32_t index)
{
    rtl_mat4 *m = ctx;
    *m = rtl_mat4_mul(&p->s->transforms[index], m);
    return 1;
}

int rtl_parse_transform_matrix(rtl_json *p, const cJSON *obj, const char *path, rtl_mat4 *m)
{
    *m = rtl_mat4_identity();
    rtl_json_path sub;
    rtl_json_join(sub, path, "Transformations");
    return each_named(p, obj, path, compose, m) && rtl_check_transform(p, sub, m);
}

void rtl_parse_transforms_free(rtl_json *p)
{
    free(p->xf_id);
    p->xf_id = NULL;
}
