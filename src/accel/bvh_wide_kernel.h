/* bvh-wide's traversal, included by bvh_wide_kernels.c once per
 * instruction set under its `#pragma GCC target`, with
 *   KERNEL(name)   this set's name for a function (name_sse, name_avx2, ...)
 *   WIDE_AVX       1: a node's 8 boxes in one 256-bit vector, with FMA;
 *                  0: two SSE halves
 *   WIDE_Q         1: the tree's nodes are compressed (rtl_wide_qnode,
 *                  bvh-wide-q), decoded here; 0: float nodes
 *   WIDE_512       1: AVX-512, whose 16 lanes hold a whole packet of rays
 *                  in the hybrid walk (bvh_wide_packets.h)
 * No include guard: it is meant to be included more than once. */

#if WIDE_AVX
#define VEC __m256
#define VSET1 _mm256_set1_ps
#define VLOAD _mm256_load_ps
#define VMAX _mm256_max_ps
#define VMIN _mm256_min_ps
#define VMUL _mm256_mul_ps
#define VPLANE(b, inv, oi) _mm256_fmsub_ps(b, inv, oi)
#define VHITS(t0, t1) (unsigned)_mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ))
#define VSTORE _mm256_storeu_ps
#define LANES 8
#else
#define VEC __m128
#define VSET1 _mm_set1_ps
#define VLOAD _mm_load_ps
#define VMAX _mm_max_ps
#define VMIN _mm_min_ps
#define VMUL _mm_mul_ps
#define VPLANE(b, inv, oi) _mm_sub_ps(_mm_mul_ps(b, inv), oi)
#define VHITS(t0, t1) (unsigned)_mm_movemask_ps(_mm_cmple_ps(t0, t1))
#define VSTORE _mm_storeu_ps
#define LANES 4
#endif

#if WIDE_Q
#define NODE_T rtl_wide_qnode
#define NODES(t) ((t)->qnodes)
#else
#define NODE_T rtl_wide_node
#define NODES(t) ((t)->nodes)
#endif

/* The bits set in x: the instruction in the AVX2 and AVX-512 kernels,
 * whose feature lists ask for POPCNT (util/cpu.h), else rtl_popcount's
 * arithmetic, not libgcc's call. (rtl_popcount cannot tell: bits.h is
 * compiled outside the kernels' target, and clang defines no macro for
 * a target attribute.) */
static inline int KERNEL(popcount)(unsigned x)
{
#if WIDE_AVX
    return __builtin_popcount(x);
#else
    return rtl_popcount(x);
#endif
}

/* Row r of node n (accel/bvh_wide.h), children h to h + LANES - 1: read,
 * or decoded as the builder checked it, a multiply then an add. */
static inline VEC KERNEL(planes)(const NODE_T *n, int r, int h)
{
#if WIDE_Q
#if WIDE_AVX
    uint64_t bytes;
    memcpy(&bytes, n->q[r] + h, sizeof bytes);
    VEC q = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128((long long)bytes)));
    return _mm256_add_ps(VSET1(n->origin[r >> 1]), _mm256_mul_ps(q, VSET1(n->scale[r >> 1])));
#else
    uint32_t bytes;
    memcpy(&bytes, n->q[r] + h, sizeof bytes);
    const __m128i zero = _mm_setzero_si128();
    __m128i b = _mm_cvtsi32_si128((int)bytes);
    VEC q = _mm_cvtepi32_ps(_mm_unpacklo_epi16(_mm_unpacklo_epi8(b, zero), zero));
    return _mm_add_ps(VSET1(n->origin[r >> 1]), _mm_mul_ps(q, VSET1(n->scale[r >> 1])));
#endif
#else
    return VLOAD(n->b[r] + h);
#endif
}

/* The same for one child k. */
static inline float KERNEL(plane)(const NODE_T *n, int r, int k)
{
#if WIDE_Q
    return n->origin[r >> 1] + (float)n->q[r][k] * n->scale[r >> 1];
#else
    return n->b[r][k];
#endif
}

/* ---- one node: the entry distance of each child box ------------------- */

/* The ray as the box test wants it, made once per tree walked and kept in
 * registers: a plane's distance is plane * inv - o * inv, one fused
 * multiply-subtract. A direction component under 1e-18 is taken as 1e-18
 * (as Embree does) so that inv stays finite and an axis-parallel ray is
 * still bounded on that axis. */
typedef struct KERNEL(box_ray) {
    VEC inv[3], oi[3];
    int near[3]; /* b[] row of each axis's near plane; the far one is near ^ 1 */
} KERNEL(box_ray);

static inline KERNEL(box_ray) KERNEL(box_ray_make)(const rtl_ray *r)
{
    const __m128 d = _mm_setr_ps(r->d.x, r->d.y, r->d.z, 1.0f), o = _mm_setr_ps(r->o.x, r->o.y, r->o.z, 0.0f);
    const __m128 sign = _mm_set1_ps(-0.0f), tiny = _mm_set1_ps(1e-18f);
    const __m128 small = _mm_cmplt_ps(_mm_andnot_ps(sign, d), tiny);
    const __m128 dd = _mm_or_ps(_mm_andnot_ps(small, d), _mm_and_ps(small, _mm_or_ps(_mm_and_ps(sign, d), tiny)));
    const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), dd), oi = _mm_mul_ps(o, inv);
    const int neg = _mm_movemask_ps(d);
    KERNEL(box_ray) br;
#if WIDE_AVX
    br.inv[0] = _mm256_broadcastss_ps(inv);
    br.inv[1] = _mm256_broadcastss_ps(_mm_shuffle_ps(inv, inv, 0x55));
    br.inv[2] = _mm256_broadcastss_ps(_mm_shuffle_ps(inv, inv, 0xaa));
    br.oi[0] = _mm256_broadcastss_ps(oi);
    br.oi[1] = _mm256_broadcastss_ps(_mm_shuffle_ps(oi, oi, 0x55));
    br.oi[2] = _mm256_broadcastss_ps(_mm_shuffle_ps(oi, oi, 0xaa));
#else
    br.inv[0] = _mm_shuffle_ps(inv, inv, 0x00);
    br.inv[1] = _mm_shuffle_ps(inv, inv, 0x55);
    br.inv[2] = _mm_shuffle_ps(inv, inv, 0xaa);
    br.oi[0] = _mm_shuffle_ps(oi, oi, 0x00);
    br.oi[1] = _mm_shuffle_ps(oi, oi, 0x55);
    br.oi[2] = _mm_shuffle_ps(oi, oi, 0xaa);
#endif
    for (int a = 0; a < 3; a++)
        br.near[a] = 2 * a + (neg >> a & 1);
    return br;
}

/* A bit per child whose box the ray meets within [tmin, tmax], and their
 * entry distances in t. Rounding can move a computed distance by a few
 * ulps of itself, or (where the origin lies near a plane) by a few ulps of
 * o * inv: the far distance is widened by 2^-20 of itself, and the boxes
 * are padded by far more than the rest (accel/bounds.h), so that a box is
 * never missed where its primitive would be hit. */
static inline unsigned KERNEL(node_hits)(const NODE_T *n, const KERNEL(box_ray) *br, VEC tmin, VEC tmax,
                                         float *t)
{
    const VEC widen = VSET1(1.0f + 0x1p-20f);
    unsigned mask = 0;
    for (int h = 0; h < RTL_WIDE; h += LANES) {
        VEC t0 = VMAX(VPLANE(KERNEL(planes)(n, br->near[0], h), br->inv[0], br->oi[0]), tmin);
        t0 = VMAX(VPLANE(KERNEL(planes)(n, br->near[1], h), br->inv[1], br->oi[1]), t0);
        t0 = VMAX(VPLANE(KERNEL(planes)(n, br->near[2], h), br->inv[2], br->oi[2]), t0);
        VEC t1 = VMIN(VPLANE(KERNEL(planes)(n, br->near[0] ^ 1, h), br->inv[0], br->oi[0]), tmax);
        t1 = VMIN(VPLANE(KERNEL(planes)(n, br->near[1] ^ 1, h), br->inv[1], br->oi[1]), t1);
        t1 = VMIN(VPLANE(KERNEL(planes)(n, br->near[2] ^ 1, h), br->inv[2], br->oi[2]), t1);
        VSTORE(t + h, t0);
        mask |= VHITS(t0, VMUL(t1, widen)) << h;
    }
    return mask;
}

/* ---- one packet: Moller-Trumbore on 4 triangles ----------------------- */

/* packet_mt(pk, r, tmin, tmax, eps, cull, t, u, v): the lanes of pk that
 * rtl_tri_intersect() would accept (accel/bvh_wide_mt.h). */
#define MT_NAME KERNEL(packet_mt)
#define MT_VEC __m128
#define MT_MASK __m128
#define MT_PARAMS const rtl_wide_packet *pk, const rtl_ray *r
#define MT_RAY(c) _mm_set1_ps(r->c)
#define MT_TRI(f) _mm_load_ps(pk->f)
#define MT_SPLAT _mm_set1_ps
#define MT_TMAX_T float
#define MT_TMAX MT_SPLAT
#define MT_LT _mm_cmplt_ps
#define MT_GT _mm_cmpgt_ps
#define MT_NE _mm_cmpneq_ps
#define MT_AND _mm_and_ps
#define MT_OR _mm_or_ps
#define MT_ANDNOT _mm_andnot_ps
#define MT_SIGNS _mm_movemask_ps
#define MT_STORE _mm_storeu_ps
#include "accel/bvh_wide_mt.h"

#if WIDE_AVX
/* packet2_mt(a, b, ...): packet_mt on two packets at once, a's lanes then
 * b's in one 256-bit pass (8 triangles a test, without changing the
 * leaves' layout): the same operations lane for lane, so the same hits.
 * Bit k of the result is a's lane k, bit 4 + k b's. */
#define MT_NAME KERNEL(packet2_mt)
#define MT_PARAMS const rtl_wide_packet *a, const rtl_wide_packet *b, const rtl_ray *r
#define MT_RAY(c) _mm256_set1_ps(r->c)
#define MT_TRI(f) _mm256_set_m128(_mm_load_ps(b->f), _mm_load_ps(a->f))
#define MT_TMAX_T float
#define MT_TMAX MT_SPLAT
#include "accel/bvh_wide_mt256.h"
#include "accel/bvh_wide_mt.h"
#endif

/* ---- closest hit ------------------------------------------------------ */

static void KERNEL(mesh_closest)(const rtl_wide *wd, const rtl_geometry *g, const rtl_wide_object *ob,
                                 const rtl_wide_ray *w, rtl_wide_closest *c);

static inline void KERNEL(keep)(rtl_wide_closest *c, float t, float u, float v, uint32_t id, uint32_t inst)
{
    if (rtl_hit_better(t, id, c->found, c->hit)) {
        *c->hit = (rtl_hit){t, u, v, id, inst};
        c->found = 1;
        c->tmax = t;
    }
}

static inline void KERNEL(packet_closest)(const rtl_wide_packet *pk, const rtl_geometry *g, const rtl_wide_ray *w,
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

#if WIDE_AVX
/* Two packets' hits in one test. Both are tested against the closest hit
 * before either (the first's hits do not narrow the second's test, as
 * one after the other they would), and every hit is offered to keep in
 * lane order: keep's order on (t, id) makes the closest the same. */
static inline void KERNEL(packet2_closest)(const rtl_wide_packet *a, const rtl_wide_packet *b, const rtl_wide_ray *w,
                                           float eps, rtl_wide_closest *c)
{
    float tmax = c->found ? rtl_next_up(c->tmax) : c->tmax;
    c->prims += a->count + b->count;
    float th[2 * RTL_PACKET], u[2 * RTL_PACKET], v[2 * RTL_PACKET];
    unsigned hits = KERNEL(packet2_mt)(a, b, w->r, w->q->tmin, tmax, eps, w->q->cull, th, u, v);
    for (; hits; hits &= hits - 1) {
        int k = __builtin_ctz(hits);
        const rtl_wide_packet *pk = k < RTL_PACKET ? a : b;
        int l = k & (RTL_PACKET - 1);
        KERNEL(keep)(c, th[k], u[k], v[k], pk->id[l] + w->id_delta, w->inst != RTL_NO_INST ? w->inst : pk->inst[l]);
    }
}
#endif

/* A leaf's triangles against one ray: its packets two at a time where the
 * set has 256-bit lanes, one at a time else (and for the watertight test,
 * which is scalar). */
static inline __attribute__((always_inline)) void KERNEL(packets_closest)(const rtl_wide_tree *t, const rtl_geometry *g, const rtl_wide_leaf *lf,
                                           const rtl_wide_ray *w, rtl_wide_closest *c)
{
    uint32_t p = lf->first_packet, end = lf->first_packet + lf->npackets;
#if WIDE_AVX
    if (lf->npackets > 1 && !w->q->watertight)
        for (; p + 1 < end; p += 2)
            KERNEL(packet2_closest)(&t->packets[p], &t->packets[p + 1], w, g->isect_eps, c);
#endif
    for (; p < end; p++)
        KERNEL(packet_closest)(&t->packets[p], g, w, c);
}

/* ---- a leaf's spheres, up to four in one pass -------------------------- */

/* How many of objects [o, end) from o, up to four, are spheres without a
 * transform, into idx; 0 for fewer than two (one goes alone, as before). */
static inline int KERNEL(plain_spheres)(const rtl_wide_tree *t, const rtl_geometry *g, uint32_t o, uint32_t end,
                                        uint32_t *idx)
{
    int n = 0;
    for (; o < end && n < RTL_PACKET && t->objects[o].tree < 0 && g->sphere_xform[t->objects[o].index] < 0; o++)
        idx[n++] = t->objects[o].index;
    return n >= 2 ? n : 0;
}

/* Spheres idx[0, n) against one ray: the lanes whose root
 * rtl_sphere_intersect() takes in (tmin, tmax), and those roots. Its
 * operations in its order, lane for lane (the build contracts nothing
 * into FMA; the square root and the divisions round as the scalar ones),
 * so each lane's root is the scalar test's to the bit. A sphere's 16
 * bytes load as (cx, cy, cz, r), four of them transposed. */
static inline unsigned KERNEL(spheres_hit)(const rtl_geometry *g, const uint32_t *idx, int n, const rtl_ray *r,
                                           float tmin, float tmax, float *t_out)
{
    _Static_assert(sizeof(rtl_sphere_geom) == 4 * sizeof(float), "a sphere loads as one vector");
    typedef float v4 __attribute__((vector_size(16)));
    __m128 s0 = _mm_loadu_ps(&g->spheres[idx[0]].c.x), s1 = _mm_loadu_ps(&g->spheres[idx[1]].c.x);
    __m128 s2 = _mm_loadu_ps(&g->spheres[idx[n > 2 ? 2 : 0]].c.x), s3 = _mm_loadu_ps(&g->spheres[idx[n > 3 ? 3 : 0]].c.x);
    _MM_TRANSPOSE4_PS(s0, s1, s2, s3);
    const float a = v3_dot(r->d, r->d);
    if (a == 0.0f)
        return 0;
    const v4 ocx = (v4)_mm_set1_ps(r->o.x) - (v4)s0, ocy = (v4)_mm_set1_ps(r->o.y) - (v4)s1,
             ocz = (v4)_mm_set1_ps(r->o.z) - (v4)s2, rad = (v4)s3;
    const v4 dx = (v4)_mm_set1_ps(r->d.x), dy = (v4)_mm_set1_ps(r->d.y), dz = (v4)_mm_set1_ps(r->d.z);
    const v4 av = (v4)_mm_set1_ps(a), lo = (v4)_mm_set1_ps(tmin);
    v4 b = ocx * dx + ocy * dy + ocz * dz;
    v4 c = (ocx * ocx + ocy * ocy + ocz * ocz) - rad * rad;
    v4 disc = b * b - av * c;
    v4 sq = (v4)_mm_sqrt_ps((__m128)disc), nb = -b;
    v4 t1 = (nb - sq) / av, t2 = (nb + sq) / av;
    __m128 near = _mm_cmpgt_ps((__m128)t1, (__m128)lo);
    __m128 t = _mm_or_ps(_mm_and_ps(near, (__m128)t1), _mm_andnot_ps(near, (__m128)t2));
    __m128 ok = _mm_and_ps(_mm_cmpge_ps((__m128)disc, _mm_setzero_ps()), _mm_cmpgt_ps(t, (__m128)lo));
    ok = _mm_and_ps(ok, _mm_cmplt_ps(t, _mm_set1_ps(tmax)));
    _mm_storeu_ps(t_out, t);
    return (unsigned)_mm_movemask_ps(ok) & ((1u << n) - 1);
}

/* rtl_sphere_closest on each of them, in their order: tested at once
 * against the closest hit so far, each hit then offered to keep (whose
 * order on (t, id) makes the closest the same as one after another).
 * Out of line, as spheres_any is: inlined, the batch grew every walk by
 * a quarter, and scenes without spheres rendered 1.5-2.4 % slower
 * (chessboard_arealight_dof; out of line 0.9-1.4 %). */
static __attribute__((noinline)) void KERNEL(spheres_closest)(const rtl_geometry *g, const uint32_t *idx, int n,
                                                              const rtl_wide_ray *w, rtl_wide_closest *c)
{
    float tmax = c->found ? rtl_next_up(c->tmax) : c->tmax, th[RTL_PACKET];
    c->prims += (uint64_t)n;
    for (unsigned hits = KERNEL(spheres_hit)(g, idx, n, w->r, w->q->tmin, tmax, th); hits; hits &= hits - 1) {
        int k = __builtin_ctz(hits);
        KERNEL(keep)(c, th[k], 0.0f, 0.0f, g->ntris + idx[k], RTL_NO_INST);
    }
}

/* Whether one of them occludes r within q, all counted as tested. */
static __attribute__((noinline)) int KERNEL(spheres_any)(const rtl_geometry *g, const uint32_t *idx, int n,
                                                         const rtl_ray *r, const rtl_query *q, uint64_t *prims)
{
    float th[RTL_PACKET];
    *prims += (uint64_t)n;
    return KERNEL(spheres_hit)(g, idx, n, r, q->tmin, q->tmax, th) != 0;
}

static inline void KERNEL(leaf_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                        const rtl_wide_ray *w, const rtl_wide_leaf *lf, rtl_wide_closest *c)
{
    KERNEL(packets_closest)(t, g, lf, w, c);
    for (uint32_t o = lf->first_object, end = o + lf->nobjects; o < end; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        uint32_t idx[RTL_PACKET];
        int n = KERNEL(plain_spheres)(t, g, o, end, idx);
        if (n) {
            KERNEL(spheres_closest)(g, idx, n, w, c);
            o += (uint32_t)n - 1;
        } else if (ob->tree >= 0) {
            KERNEL(mesh_closest)(wd, g, ob, w, c);
        } else {
            c->prims++;
            if (rtl_sphere_closest(g, ob->index, w->r, w->q, c->found, c->hit))
                c->found = 1, c->tmax = c->hit->t;
        }
    }
}

/* The hit children's memory asked for before the walk needs it: an inner
 * node's lines, or a direct leaf's triangles. Incoherent rays over a big
 * mesh find most of them outside the cache, and the walk otherwise asks
 * only when it gets there. */
static inline void KERNEL(prefetch_children)(const rtl_wide_tree *t, const NODE_T *n, unsigned hits)
{
    for (; hits; hits &= hits - 1) {
        uint32_t ref = n->child[__builtin_ctz(hits)];
        const char *p = !(ref & RTL_WIDE_LEAF) ? (const char *)&NODES(t)[ref]
                        : ref & RTL_WIDE_DIRECT ? (const char *)&t->packets[ref & RTL_WIDE_DIRECT_MASK]
                                                : NULL;
        if (p) {
            __builtin_prefetch(p);
            __builtin_prefetch(p + 128);
        }
    }
}

typedef struct KERNEL(entry) {
    uint32_t ref;
    float t;
} KERNEL(entry);

/* Pushes the hit children of a node but the nearest, farthest first, and
 * returns the nearest: the common cases of one and two children without
 * a sort (a mispredicted branch costs more than the test of a node). */
static inline uint32_t KERNEL(order)(const NODE_T *n, unsigned hits, const float *tn, KERNEL(entry) *stack,
                                     int *sp)
{
    int a = __builtin_ctz(hits);
    hits &= hits - 1;
    if (!hits)
        return n->child[a];
    int b = __builtin_ctz(hits);
    hits &= hits - 1;
    if (!hits) {
        int near = tn[a] <= tn[b] ? a : b, far = a + b - near;
        stack[(*sp)++] = (KERNEL(entry)){n->child[far], tn[far]};
        return n->child[near];
    }
    KERNEL(entry) e[RTL_WIDE];
    int ne = 0;
    for (hits |= 1u << a | 1u << b; hits; hits &= hits - 1) {
        int k = __builtin_ctz(hits), j = ne++;
        for (; j > 0 && e[j - 1].t > tn[k]; j--)
            e[j] = e[j - 1];
        e[j] = (KERNEL(entry)){n->child[k], tn[k]};
    }
    for (int i = ne - 1; i > 0; i--)
        stack[(*sp)++] = e[i];
    return e[0].ref;
}

/* Nearest child first; entries that lie beyond the closest hit when
 * popped are skipped. From node `from` of t: its root, or the node where a
 * packet's hybrid walk (bvh_wide_packets.h) leaves the ray alone. Inline:
 * the world's walk is one per query, and its call would cost as much as a
 * node. */
static inline void KERNEL(walk_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                        const rtl_wide_ray *w, rtl_wide_closest *c, uint32_t from)
{
    const KERNEL(box_ray) br = KERNEL(box_ray_make)(w->r);
    const VEC tmin = VSET1(w->q->tmin);
    KERNEL(entry) stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    uint32_t ref = from;
    for (;;) {
        if (!(ref & RTL_WIDE_LEAF)) {
            const NODE_T *n = &NODES(t)[ref];
            float tn[RTL_WIDE];
            unsigned hits = KERNEL(node_hits)(n, &br, tmin, VSET1(c->tmax), tn);
            c->boxes += RTL_WIDE;
            if (hits) {
                KERNEL(prefetch_children)(t, n, hits);
                ref = KERNEL(order)(n, hits, tn, stack, &sp);
                continue;
            }
        } else if (ref != RTL_WIDE_EMPTY) {
            const rtl_wide_leaf lf = rtl_wide_leaf_of(t, ref);
            KERNEL(leaf_closest)(wd, t, g, w, &lf, c);
        }
        do {
            if (sp == 0)
                return;
            --sp;
        } while (stack[sp].t > c->tmax);
        ref = stack[sp].ref;
    }
}

/* An instance under a transform: its mesh's tree, in its space. Out of
 * line, so that the world's walk keeps its registers. */
static __attribute__((noinline)) void KERNEL(mesh_closest)(const rtl_wide *wd, const rtl_geometry *g,
                                                           const rtl_wide_object *ob, const rtl_wide_ray *w,
                                                           rtl_wide_closest *c)
{
    const rtl_instance *in = &g->instances[ob->index];
    const rtl_ray *r = w->r;
    const rtl_query *q = w->q;
    rtl_local l;
    rtl_instance_space(g, in->xform, &r, &q, &l);
    const rtl_wide_ray mw = {r, q, in->first - g->meshes[in->mesh].first, ob->index};
    KERNEL(walk_closest)(wd, &wd->meshes[ob->tree], g, &mw, c, wd->meshes[ob->tree].root);
}

static int KERNEL(closest)(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit)
{
    const rtl_wide *wd = impl;
    rtl_wide_closest c = {hit, 0, q->tmax, 0, 0};
    const rtl_wide_ray w = {r, q, 0, RTL_NO_INST};
    KERNEL(walk_closest)(wd, &wd->world, g, &w, &c, wd->world.root);
    RTL_COUNT(q->counters, box_tests, c.boxes);
    RTL_COUNT(q->counters, prim_tests, c.prims);
    return c.found;
}

/* ---- any hit: no order, the first hit ends it ---------------------------- */

static int KERNEL(mesh_any)(const rtl_wide *wd, const rtl_geometry *g, const rtl_wide_object *ob,
                            const rtl_wide_ray *w, uint64_t *boxes, uint64_t *prims);

static inline int KERNEL(packet_any)(const rtl_wide_packet *pk, const rtl_geometry *g, const rtl_wide_ray *w)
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

/* Whether a triangle of the leaf occludes w, its packets as
 * packets_closest takes them; the lanes tested counted into prims. */
static inline __attribute__((always_inline)) int KERNEL(packets_any)(const rtl_wide_tree *t, const rtl_geometry *g, const rtl_wide_leaf *lf,
                                      const rtl_wide_ray *w, uint64_t *prims)
{
    uint32_t p = lf->first_packet, end = lf->first_packet + lf->npackets;
#if WIDE_AVX
    if (lf->npackets > 1 && !w->q->watertight)
        for (; p + 1 < end; p += 2) {
            *prims += t->packets[p].count + t->packets[p + 1].count;
            float th[2 * RTL_PACKET], u[2 * RTL_PACKET], v[2 * RTL_PACKET];
            if (KERNEL(packet2_mt)(&t->packets[p], &t->packets[p + 1], w->r, w->q->tmin, w->q->tmax, g->isect_eps,
                                   w->q->cull, th, u, v))
                return 1;
        }
#endif
    for (; p < end; p++) {
        *prims += t->packets[p].count;
        if (KERNEL(packet_any)(&t->packets[p], g, w))
            return 1;
    }
    return 0;
}

static inline int KERNEL(leaf_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   const rtl_wide_ray *w, const rtl_wide_leaf *lf, uint64_t *boxes, uint64_t *prims)
{
    if (KERNEL(packets_any)(t, g, lf, w, prims))
        return 1;
    for (uint32_t o = lf->first_object, end = o + lf->nobjects; o < end; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        uint32_t idx[RTL_PACKET];
        int n = KERNEL(plain_spheres)(t, g, o, end, idx);
        if (n) {
            if (KERNEL(spheres_any)(g, idx, n, w->r, w->q, prims))
                return 1;
            o += (uint32_t)n - 1;
        } else if (ob->tree >= 0) {
            if (KERNEL(mesh_any)(wd, g, ob, w, boxes, prims))
                return 1;
        } else {
            ++*prims;
            if (rtl_sphere_any(g, ob->index, w->r, w->q))
                return 1;
        }
    }
    return 0;
}

/* From node `from` of t, as walk_closest. */
static inline int KERNEL(walk_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   const rtl_wide_ray *w, uint64_t *boxes, uint64_t *prims, uint32_t from)
{
    const KERNEL(box_ray) br = KERNEL(box_ray_make)(w->r);
    const VEC tmin = VSET1(w->q->tmin), tmax = VSET1(w->q->tmax);
    uint32_t stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    uint32_t ref = from;
    for (;;) {
        if (!(ref & RTL_WIDE_LEAF)) {
            const NODE_T *n = &NODES(t)[ref];
            float tn[RTL_WIDE];
            unsigned hits = KERNEL(node_hits)(n, &br, tmin, tmax, tn);
            *boxes += RTL_WIDE;
            if (hits) {
                KERNEL(prefetch_children)(t, n, hits);
                ref = n->child[__builtin_ctz(hits)];
                for (hits &= hits - 1; hits; hits &= hits - 1)
                    stack[sp++] = n->child[__builtin_ctz(hits)];
                continue;
            }
        } else if (ref != RTL_WIDE_EMPTY) {
            const rtl_wide_leaf lf = rtl_wide_leaf_of(t, ref);
            if (KERNEL(leaf_any)(wd, t, g, w, &lf, boxes, prims))
                return 1;
        }
        if (sp == 0)
            return 0;
        ref = stack[--sp];
    }
}

static __attribute__((noinline)) int KERNEL(mesh_any)(const rtl_wide *wd, const rtl_geometry *g,
                                                      const rtl_wide_object *ob, const rtl_wide_ray *w,
                                                      uint64_t *boxes, uint64_t *prims)
{
    const rtl_instance *in = &g->instances[ob->index];
    const rtl_ray *r = w->r;
    const rtl_query *q = w->q;
    rtl_local l;
    rtl_instance_space(g, in->xform, &r, &q, &l);
    const rtl_wide_ray mw = {r, q, 0, ob->index};
    return KERNEL(walk_any)(wd, &wd->meshes[ob->tree], g, &mw, boxes, prims, wd->meshes[ob->tree].root);
}

static int KERNEL(any)(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q)
{
    const rtl_wide *wd = impl;
    uint64_t boxes = 0, prims = 0;
    const rtl_wide_ray w = {r, q, 0, RTL_NO_INST};
    int hit = KERNEL(walk_any)(wd, &wd->world, g, &w, &boxes, &prims, wd->world.root);
    RTL_COUNT(q->counters, box_tests, boxes);
    RTL_COUNT(q->counters, prim_tests, prims);
    return hit;
}

#include "accel/bvh_wide_packets.h"

#undef NODE_T
#undef NODES
#undef VEC
#undef VSET1
#undef VLOAD
#undef VMAX
#undef VMIN
#undef VMUL
#undef VPLANE
#undef VHITS
#undef VSTORE
#undef LANES
