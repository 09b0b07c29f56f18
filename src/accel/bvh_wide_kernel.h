/* bvh-wide's traversal, included by bvh_wide_kernels.c once per
 * instruction set under its `#pragma GCC target`, with
 *   KERNEL(name)   this set's name for a function (name_sse, name_avx2, ...)
 *   WIDE_AVX       1: a node's 8 boxes in one 256-bit vector; 0: two SSE halves
 * No include guard: it is meant to be included more than once. */

/* ---- one node: the entry distance of each child box ------------------- */

/* Entry distances into t (INFINITY-free: only the mask says which hit) and
 * a bit per child whose box the ray meets within [tmin, tmax]. The
 * arithmetic is rtl_slab()'s, lane for lane: (plane - o) * inv, and
 * max/min in the order that skips a NaN (MAXPS returns its second operand
 * then, as rtl_maxf does). */
static inline unsigned KERNEL(node_hits)(const rtl_wide_node *n, const rtl_wide_ray *w, float tmin, float tmax,
                                         float *t)
{
#if WIDE_AVX
    __m256 nx = _mm256_load_ps(n->b[0 + w->neg[0]]), fx = _mm256_load_ps(n->b[1 - w->neg[0]]);
    __m256 ny = _mm256_load_ps(n->b[2 + w->neg[1]]), fy = _mm256_load_ps(n->b[3 - w->neg[1]]);
    __m256 nz = _mm256_load_ps(n->b[4 + w->neg[2]]), fz = _mm256_load_ps(n->b[5 - w->neg[2]]);
    __m256 ox = _mm256_set1_ps(w->o[0]), oy = _mm256_set1_ps(w->o[1]), oz = _mm256_set1_ps(w->o[2]);
    __m256 ix = _mm256_set1_ps(w->inv[0]), iy = _mm256_set1_ps(w->inv[1]), iz = _mm256_set1_ps(w->inv[2]);
    __m256 t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(nx, ox), ix), _mm256_set1_ps(tmin));
    t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(ny, oy), iy), t0);
    t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(nz, oz), iz), t0);
    __m256 t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(fx, ox), ix), _mm256_set1_ps(tmax));
    t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(fy, oy), iy), t1);
    t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(fz, oz), iz), t1);
    _mm256_storeu_ps(t, t0);
    return (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ));
#else
    unsigned mask = 0;
    for (int h = 0; h < RTL_WIDE; h += 4) {
        __m128 nx = _mm_load_ps(n->b[0 + w->neg[0]] + h), fx = _mm_load_ps(n->b[1 - w->neg[0]] + h);
        __m128 ny = _mm_load_ps(n->b[2 + w->neg[1]] + h), fy = _mm_load_ps(n->b[3 - w->neg[1]] + h);
        __m128 nz = _mm_load_ps(n->b[4 + w->neg[2]] + h), fz = _mm_load_ps(n->b[5 - w->neg[2]] + h);
        __m128 ox = _mm_set1_ps(w->o[0]), oy = _mm_set1_ps(w->o[1]), oz = _mm_set1_ps(w->o[2]);
        __m128 ix = _mm_set1_ps(w->inv[0]), iy = _mm_set1_ps(w->inv[1]), iz = _mm_set1_ps(w->inv[2]);
        __m128 t0 = _mm_max_ps(_mm_mul_ps(_mm_sub_ps(nx, ox), ix), _mm_set1_ps(tmin));
        t0 = _mm_max_ps(_mm_mul_ps(_mm_sub_ps(ny, oy), iy), t0);
        t0 = _mm_max_ps(_mm_mul_ps(_mm_sub_ps(nz, oz), iz), t0);
        __m128 t1 = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(fx, ox), ix), _mm_set1_ps(tmax));
        t1 = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(fy, oy), iy), t1);
        t1 = _mm_min_ps(_mm_mul_ps(_mm_sub_ps(fz, oz), iz), t1);
        _mm_storeu_ps(t + h, t0);
        mask |= (unsigned)_mm_movemask_ps(_mm_cmple_ps(t0, t1)) << h;
    }
    return mask;
#endif
}

/* ---- one packet: Moller-Trumbore on 4 triangles ----------------------- */

/* The lanes of pk that rtl_tri_intersect() would accept with tmax, and
 * their t, u, v: the scalar test's operations in the scalar test's order
 * (a dot product is (x + y) + z), so each lane rounds as the scalar test
 * does, and its comparisons as written there (a NaN u or v passes them,
 * a NaN t fails). */
static inline unsigned KERNEL(packet_mt)(const rtl_wide_packet *pk, const rtl_ray *r, float tmin, float tmax, float eps,
                                         int cull, float *t_out, float *u_out, float *v_out)
{
    __m128 dx = _mm_set1_ps(r->d.x), dy = _mm_set1_ps(r->d.y), dz = _mm_set1_ps(r->d.z);
    __m128 e1x = _mm_load_ps(pk->e1[0]), e1y = _mm_load_ps(pk->e1[1]), e1z = _mm_load_ps(pk->e1[2]);
    __m128 e2x = _mm_load_ps(pk->e2[0]), e2y = _mm_load_ps(pk->e2[1]), e2z = _mm_load_ps(pk->e2[2]);
    __m128 px = _mm_sub_ps(_mm_mul_ps(dy, e2z), _mm_mul_ps(dz, e2y));
    __m128 py = _mm_sub_ps(_mm_mul_ps(dz, e2x), _mm_mul_ps(dx, e2z));
    __m128 pz = _mm_sub_ps(_mm_mul_ps(dx, e2y), _mm_mul_ps(dy, e2x));
    __m128 det = _mm_add_ps(_mm_add_ps(_mm_mul_ps(e1x, px), _mm_mul_ps(e1y, py)), _mm_mul_ps(e1z, pz));
    __m128 zero = _mm_setzero_ps();
    __m128 ok = _mm_cmpneq_ps(det, zero);
    if (cull)
        ok = _mm_andnot_ps(_mm_cmplt_ps(det, zero), ok);
    if (!_mm_movemask_ps(ok))
        return 0;
    __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), det);
    __m128 sx = _mm_sub_ps(_mm_set1_ps(r->o.x), _mm_load_ps(pk->v0[0]));
    __m128 sy = _mm_sub_ps(_mm_set1_ps(r->o.y), _mm_load_ps(pk->v0[1]));
    __m128 sz = _mm_sub_ps(_mm_set1_ps(r->o.z), _mm_load_ps(pk->v0[2]));
    __m128 u = _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(sx, px), _mm_mul_ps(sy, py)), _mm_mul_ps(sz, pz)), inv);
    __m128 lo = _mm_set1_ps(-eps), hi = _mm_set1_ps(1.0f + eps);
    ok = _mm_andnot_ps(_mm_or_ps(_mm_cmplt_ps(u, lo), _mm_cmpgt_ps(u, hi)), ok);
    __m128 qx = _mm_sub_ps(_mm_mul_ps(sy, e1z), _mm_mul_ps(sz, e1y));
    __m128 qy = _mm_sub_ps(_mm_mul_ps(sz, e1x), _mm_mul_ps(sx, e1z));
    __m128 qz = _mm_sub_ps(_mm_mul_ps(sx, e1y), _mm_mul_ps(sy, e1x));
    __m128 v = _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(dx, qx), _mm_mul_ps(dy, qy)), _mm_mul_ps(dz, qz)), inv);
    ok = _mm_andnot_ps(_mm_or_ps(_mm_cmplt_ps(v, lo), _mm_cmpgt_ps(_mm_add_ps(u, v), hi)), ok);
    __m128 t = _mm_mul_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(e2x, qx), _mm_mul_ps(e2y, qy)), _mm_mul_ps(e2z, qz)), inv);
    ok = _mm_and_ps(ok, _mm_and_ps(_mm_cmpgt_ps(t, _mm_set1_ps(tmin)), _mm_cmplt_ps(t, _mm_set1_ps(tmax))));
    _mm_storeu_ps(t_out, t);
    _mm_storeu_ps(u_out, u);
    _mm_storeu_ps(v_out, v);
    return (unsigned)_mm_movemask_ps(ok);
}

/* ---- closest hit ------------------------------------------------------ */

static void KERNEL(walk_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                 const rtl_wide_ray *w, rtl_wide_closest *c);

static inline void KERNEL(keep)(rtl_wide_closest *c, float t, float u, float v, uint32_t id, uint32_t inst)
{
    if (rtl_hit_better(t, id, c->found, c->hit)) {
        *c->hit = (rtl_hit){t, u, v, id, inst};
        c->found = 1;
        c->tmax = t;
    }
}

static void KERNEL(packet_closest)(const rtl_wide_packet *pk, const rtl_geometry *g, const rtl_wide_ray *w,
                                   rtl_wide_closest *c)
{
    float tmax = c->found ? rtl_next_up(c->tmax) : c->tmax;
    c->prims += pk->count;
    if (w->q->watertight) {
        for (uint32_t k = 0; k < pk->count; k++) {
            float th, u, v;
            if (rtl_prim_tri_watertight(g, pk->stored[k], w->r, w->q, tmax, &th, &u, &v))
                KERNEL(keep)(c, th, u, v, pk->id[k] + w->id_delta, w->inst != RTL_NO_INST ? w->inst : pk->inst[k]);
        }
        return;
    }
    float th[RTL_PACKET], u[RTL_PACKET], v[RTL_PACKET];
    unsigned hits = KERNEL(packet_mt)(pk, w->r, w->q->tmin, tmax, g->isect_eps, w->q->cull, th, u, v);
    for (; hits; hits &= hits - 1) {
        int k = __builtin_ctz(hits);
        KERNEL(keep)(c, th[k], u[k], v[k], pk->id[k] + w->id_delta, w->inst != RTL_NO_INST ? w->inst : pk->inst[k]);
    }
}

static void KERNEL(leaf_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                 const rtl_wide_ray *w, const rtl_wide_leaf *lf, rtl_wide_closest *c)
{
    for (uint32_t p = lf->first_packet; p < lf->first_packet + lf->npackets; p++)
        KERNEL(packet_closest)(&t->packets[p], g, w, c);
    for (uint32_t o = lf->first_object; o < lf->first_object + lf->nobjects; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        if (ob->tree < 0) {
            c->prims++;
            if (rtl_sphere_closest(g, ob->index, w->r, w->q, c->found, c->hit))
                c->found = 1, c->tmax = c->hit->t;
            continue;
        }
        /* An instance under a transform: its mesh's tree, in its space. */
        const rtl_instance *in = &g->instances[ob->index];
        const rtl_ray *r = w->r;
        const rtl_query *q = w->q;
        rtl_local l;
        rtl_instance_space(g, in->xform, &r, &q, &l);
        rtl_wide_ray mw = rtl_wide_ray_make(r, q, in->first - g->meshes[in->mesh].first, ob->index);
        KERNEL(walk_closest)(wd, &wd->meshes[ob->tree], g, &mw, c);
    }
}

typedef struct KERNEL(entry) {
    uint32_t ref;
    float t;
} KERNEL(entry);

/* Nearest child first: the hit children sorted by entry distance, the
 * nearest taken, the others pushed farthest first; entries that lie
 * beyond the closest hit when popped are skipped. */
static void KERNEL(walk_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                 const rtl_wide_ray *w, rtl_wide_closest *c)
{
    KERNEL(entry) stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    uint32_t ref = t->root;
    float tmin = w->q->tmin;
    for (;;) {
        if (ref == RTL_WIDE_EMPTY) {
        } else if (ref & RTL_WIDE_LEAF) {
            KERNEL(leaf_closest)(wd, t, g, w, &t->leaves[ref & ~RTL_WIDE_LEAF], c);
        } else {
            const rtl_wide_node *n = &t->nodes[ref];
            float tn[RTL_WIDE];
            unsigned hits = KERNEL(node_hits)(n, w, tmin, c->tmax, tn);
            c->boxes += RTL_WIDE;
            if (hits) {
                KERNEL(entry) e[RTL_WIDE];
                int ne = 0;
                for (; hits; hits &= hits - 1) {
                    int k = __builtin_ctz(hits), j = ne++;
                    for (; j > 0 && e[j - 1].t > tn[k]; j--)
                        e[j] = e[j - 1];
                    e[j] = (KERNEL(entry)){n->child[k], tn[k]};
                }
                for (int i = ne - 1; i > 0; i--)
                    stack[sp++] = e[i];
                ref = e[0].ref;
                continue;
            }
        }
        do {
            if (sp == 0)
                return;
            --sp;
        } while (stack[sp].t > c->tmax);
        ref = stack[sp].ref;
    }
}

static int KERNEL(closest)(const rtl_wide *wd, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q,
                           rtl_hit *hit)
{
    rtl_wide_closest c = {hit, 0, q->tmax, 0, 0};
    rtl_wide_ray w = rtl_wide_ray_make(r, q, 0, RTL_NO_INST);
    KERNEL(walk_closest)(wd, &wd->world, g, &w, &c);
    RTL_COUNT(q->counters, box_tests, c.boxes);
    RTL_COUNT(q->counters, prim_tests, c.prims);
    return c.found;
}

/* ---- any hit: no order, the first hit ends it ---------------------------- */

static int KERNEL(walk_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g, const rtl_wide_ray *w,
                            uint64_t *boxes, uint64_t *prims);

static int KERNEL(packet_any)(const rtl_wide_packet *pk, const rtl_geometry *g, const rtl_wide_ray *w)
{
    if (w->q->watertight) {
        for (uint32_t k = 0; k < pk->count; k++) {
            float th, u, v;
            if (rtl_prim_tri_watertight(g, pk->stored[k], w->r, w->q, w->q->tmax, &th, &u, &v))
                return 1;
        }
        return 0;
    }
    float th[RTL_PACKET], u[RTL_PACKET], v[RTL_PACKET];
    return KERNEL(packet_mt)(pk, w->r, w->q->tmin, w->q->tmax, g->isect_eps, w->q->cull, th, u, v) != 0;
}

static int KERNEL(leaf_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g, const rtl_wide_ray *w,
                            const rtl_wide_leaf *lf, uint64_t *boxes, uint64_t *prims)
{
    for (uint32_t p = lf->first_packet; p < lf->first_packet + lf->npackets; p++) {
        *prims += t->packets[p].count;
        if (KERNEL(packet_any)(&t->packets[p], g, w))
            return 1;
    }
    for (uint32_t o = lf->first_object; o < lf->first_object + lf->nobjects; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        if (ob->tree < 0) {
            ++*prims;
            if (rtl_sphere_any(g, ob->index, w->r, w->q))
                return 1;
            continue;
        }
        const rtl_instance *in = &g->instances[ob->index];
        const rtl_ray *r = w->r;
        const rtl_query *q = w->q;
        rtl_local l;
        rtl_instance_space(g, in->xform, &r, &q, &l);
        rtl_wide_ray mw = rtl_wide_ray_make(r, q, 0, ob->index);
        if (KERNEL(walk_any)(wd, &wd->meshes[ob->tree], g, &mw, boxes, prims))
            return 1;
    }
    return 0;
}

static int KERNEL(walk_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g, const rtl_wide_ray *w,
                            uint64_t *boxes, uint64_t *prims)
{
    uint32_t stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    uint32_t ref = t->root;
    float tmin = w->q->tmin, tmax = w->q->tmax;
    for (;;) {
        if (ref == RTL_WIDE_EMPTY) {
        } else if (ref & RTL_WIDE_LEAF) {
            if (KERNEL(leaf_any)(wd, t, g, w, &t->leaves[ref & ~RTL_WIDE_LEAF], boxes, prims))
                return 1;
        } else {
            const rtl_wide_node *n = &t->nodes[ref];
            float tn[RTL_WIDE];
            unsigned hits = KERNEL(node_hits)(n, w, tmin, tmax, tn);
            *boxes += RTL_WIDE;
            if (hits) {
                ref = n->child[__builtin_ctz(hits)];
                for (hits &= hits - 1; hits; hits &= hits - 1)
                    stack[sp++] = n->child[__builtin_ctz(hits)];
                continue;
            }
        }
        if (sp == 0)
            return 0;
        ref = stack[--sp];
    }
}

static int KERNEL(any)(const rtl_wide *wd, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    uint64_t boxes = 0, prims = 0;
    rtl_wide_ray w = rtl_wide_ray_make(r, q, 0, RTL_NO_INST);
    int hit = KERNEL(walk_any)(wd, &wd->world, g, &w, &boxes, &prims);
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return hit;
}
