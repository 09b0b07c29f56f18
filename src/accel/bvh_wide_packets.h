/* bvh-wide's packet traversal: up to RTL_RAYS_MAX rays through one walk of
 * the tree. Included by bvh_wide_kernel.h, once per instruction set, with
 * its macros and its single-ray functions (which a packet falls back on).
 *
 * An inner node is tested once for the whole packet, against the packet's
 * frustum in interval arithmetic: the range of its rays' origins and of
 * their inverse directions, whose signs must agree. That bound holds every
 * ray's own entry and exit distance, so a child that any ray enters passes
 * it. A leaf is entered only by the rays whose own box test (the
 * single-ray test's arithmetic, eight or four rays at a time) passes, and
 * each of them tests its triangles as it would alone (or, with AVX and
 * many rays, each triangle all of them at once: lanes_pay): every ray gets
 * the hit it gets alone, because a closest hit does not depend on the
 * order in which boxes and triangles are tested (ties go to the lower id,
 * accel/prim.h). Rays
 * whose signs differ walk the hybrid way (below): each box tested by each
 * ray, many rays at once. */

#if WIDE_AVX
#define VSUB _mm256_sub_ps
#define VDIV _mm256_div_ps
#define VAND _mm256_and_ps
#define VOR _mm256_or_ps
#define VANDNOT _mm256_andnot_ps
#define VCMPLT(a, b) _mm256_cmp_ps(a, b, _CMP_LT_OQ)
#define VCMPLE(a, b) _mm256_cmp_ps(a, b, _CMP_LE_OQ)
#define VLOADU _mm256_loadu_ps
#define VFIRST _mm256_cvtss_f32
#define VSIGNS(a) (unsigned)_mm256_movemask_ps(a)
/* The steps of a 4x4 transposition within each 128-bit half: (a0, a1, b0,
 * b1), (a2, a3, b2, b3), and the two interleavings. A ray's vector a half:
 * rays k and k + 4 (VRAY, VRAY_STORE). */
#define VLO(a, b) _mm256_shuffle_ps(a, b, 0x44)
#define VHI(a, b) _mm256_shuffle_ps(a, b, 0xee)
#define VUNPACKLO _mm256_unpacklo_ps
#define VUNPACKHI _mm256_unpackhi_ps
#define VRAY(r, k, w) _mm256_set_m128(_mm_loadu_ps(&(r)[(k) + 4]->w.x), _mm_loadu_ps(&(r)[k]->w.x))
#define VRAY_STORE(out, k, w, v)                                                                                       \
    (_mm_storeu_ps(&(out)[k].w.x, _mm256_castps256_ps128(v)), _mm_storeu_ps(&(out)[(k) + 4].w.x, _mm256_extractf128_ps(v, 1)))
/* Every lane: the least (greatest) of v's lanes. */
static inline __m256 KERNEL(all_min)(__m256 v)
{
    v = _mm256_min_ps(v, _mm256_permute2f128_ps(v, v, 1));
    v = _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0x4e));
    return _mm256_min_ps(v, _mm256_shuffle_ps(v, v, 0xb1));
}
static inline __m256 KERNEL(all_max)(__m256 v)
{
    v = _mm256_max_ps(v, _mm256_permute2f128_ps(v, v, 1));
    v = _mm256_max_ps(v, _mm256_shuffle_ps(v, v, 0x4e));
    return _mm256_max_ps(v, _mm256_shuffle_ps(v, v, 0xb1));
}
#else
#define VSUB _mm_sub_ps
#define VDIV _mm_div_ps
#define VAND _mm_and_ps
#define VOR _mm_or_ps
#define VANDNOT _mm_andnot_ps
#define VCMPLT _mm_cmplt_ps
#define VCMPLE _mm_cmple_ps
#define VLOADU _mm_loadu_ps
#define VFIRST _mm_cvtss_f32
#define VSIGNS(a) (unsigned)_mm_movemask_ps(a)
#define VLO(a, b) _mm_movelh_ps(a, b)
#define VHI(a, b) _mm_movehl_ps(b, a)
#define VUNPACKLO _mm_unpacklo_ps
#define VUNPACKHI _mm_unpackhi_ps
#define VRAY(r, k, w) _mm_loadu_ps(&(r)[k]->w.x)
#define VRAY_STORE(out, k, w, v) _mm_storeu_ps(&(out)[k].w.x, v)
static inline __m128 KERNEL(all_min)(__m128 v)
{
    v = _mm_min_ps(v, _mm_shuffle_ps(v, v, 0x4e));
    return _mm_min_ps(v, _mm_shuffle_ps(v, v, 0xb1));
}
static inline __m128 KERNEL(all_max)(__m128 v)
{
    v = _mm_max_ps(v, _mm_shuffle_ps(v, v, 0x4e));
    return _mm_max_ps(v, _mm_shuffle_ps(v, v, 0xb1));
}
#endif

/* The packet in the space of the tree it walks. Lanes not in the walk have
 * inv = oi = 0 and tmax = -inf: every box test fails for them. */
typedef struct KERNEL(rays) {
    float inv[3][RTL_RAYS_MAX] __attribute__((aligned(32)));
    float oi[3][RTL_RAYS_MAX] __attribute__((aligned(32)));
    float tmax[RTL_RAYS_MAX] __attribute__((aligned(32)));
    VEC ilo[3], ihi[3]; /* the range of inv on each axis */
    VEC on[3], of[3];   /* the origin bound that gives the least entry and the greatest exit distance */
    int near[3];
    int lanes; /* rays to test, rounded up to LANES */
    const rtl_ray *r[RTL_RAYS_MAX];
    rtl_wide_closest *c[RTL_RAYS_MAX]; /* closest hits: each ray's state */
    const rtl_query *q;
    uint64_t boxes, prims;
    /* given: the rays' origins and directions as lanes already (a packet
     * carried into an instance's space in lanes, sub_packet), which
     * rays_make takes instead of reading r: read back from the rays
     * just written, each load would wait on their stores. */
    int given;
    VEC go[RTL_RAYS_MAX / LANES][3], gd[RTL_RAYS_MAX / LANES][3];
#if WIDE_AVX
    /* The rays' origins and directions, a lane a ray, for rays_mt; with
     * AVX-512 all 16 lanes filled (a packet of 8 twice). */
    struct {
        struct {
            float x[RTL_RAYS_MAX], y[RTL_RAYS_MAX], z[RTL_RAYS_MAX];
        } o, d;
    } ray __attribute__((aligned(64)));
    int ray_made; /* whether ray holds this packet's rays (rays_make clears it) */
#endif
} KERNEL(rays);

#if WIDE_AVX
/* rays_mt(pk, k, p, h, tmin, tmax, eps, cull, t, u, v): the rays h to h +
 * RAYS_N - 1 of p that rtl_tri_intersect() would let triangle k of pk
 * stop, as bits (bit i: ray h + i), each with its own tmax (a lane of the
 * vector tmax; accel/bvh_wide_mt.h): lane for lane packet_mt's operations,
 * so the same answers. 16 rays a test with AVX-512, 8 with AVX2. */
#if WIDE_512
#define RAYS_N 16 /* rays a rays_mt test */
#define RAYS_VEC __m512 /* its vector, and that vector's load and splat */
#define RAYS_LOAD _mm512_load_ps
#define RAYS_SPLAT _mm512_set1_ps
#define MT_VEC __m512
#define MT_MASK __mmask16
#define MT_SPLAT _mm512_set1_ps
#define MT_LT(a, b) _mm512_cmp_ps_mask(a, b, _CMP_LT_OS)
#define MT_GT(a, b) _mm512_cmp_ps_mask(a, b, _CMP_GT_OS)
#define MT_NE(a, b) _mm512_cmp_ps_mask(a, b, _CMP_NEQ_UQ)
#define MT_AND(a, b) (__mmask16)((a) & (b))
#define MT_OR(a, b) (__mmask16)((a) | (b))
#define MT_ANDNOT(a, b) (__mmask16)(~(a) & (b))
#define MT_SIGNS(m) (unsigned)(m)
#define MT_STORE _mm512_storeu_ps
#else
#define RAYS_N 8
#define RAYS_VEC __m256
#define RAYS_LOAD _mm256_load_ps
#define RAYS_SPLAT _mm256_set1_ps
#include "accel/bvh_wide_mt256.h"
#endif
#define MT_NAME KERNEL(rays_mt)
#define MT_PARAMS const rtl_wide_packet *pk, uint32_t k, const KERNEL(rays) *p, int h
#define MT_RAY(c) RAYS_LOAD(p->ray.c + h)
#define MT_TRI(f) RAYS_SPLAT(pk->f[k])
#define MT_TMAX_T RAYS_VEC
#define MT_TMAX(x) (x)
#include "accel/bvh_wide_mt.h"
#endif

/* The origins and directions of the LANES rays r[0..] as lanes, o[axis]
 * and d[axis]: each ray's floats loaded as two vectors, (o, d.x) and (d,
 * time), and transposed in registers. (Written a float at a time into
 * arrays that the vectors then read, they stalled every load: a wide load
 * is not forwarded from narrow stores still in flight, and that loop was
 * half of rays_make's time on cornellbox_boxes_dynamic, perf.) */
static inline void KERNEL(ray_lanes)(const rtl_ray *const *r, VEC o[3], VEC d[3], VEC *time)
{
    _Static_assert(sizeof(rtl_ray) == 7 * sizeof(float), "a ray of floats: o, d, time");
    /* (o.x, o.y, o.z, d.x) of rays k (and k + 4), then (d.x, d.y, d.z, time). */
    VEC a0 = VRAY(r, 0, o), a1 = VRAY(r, 1, o), a2 = VRAY(r, 2, o), a3 = VRAY(r, 3, o);
    VEC t0 = VUNPACKLO(a0, a1), t1 = VUNPACKHI(a0, a1), t2 = VUNPACKLO(a2, a3), t3 = VUNPACKHI(a2, a3);
    o[0] = VLO(t0, t2), o[1] = VHI(t0, t2), o[2] = VLO(t1, t3), d[0] = VHI(t1, t3);
    VEC b0 = VRAY(r, 0, d), b1 = VRAY(r, 1, d), b2 = VRAY(r, 2, d), b3 = VRAY(r, 3, d);
    t0 = VUNPACKLO(b0, b1), t1 = VUNPACKHI(b0, b1), t2 = VUNPACKLO(b2, b3), t3 = VUNPACKHI(b2, b3);
    d[1] = VHI(t0, t2), d[2] = VLO(t1, t3);
    if (time)
        *time = VHI(t1, t3);
}

/* Fills p's box-test form of the rays in active (p->r) and their frustum;
 * 0 when their directions' signs differ (no one near plane per axis, and
 * no frustum: the hybrid walk below takes them). inv and oi are
 * box_ray_make's, a lane a ray, filled either way. */
static int KERNEL(rays_make)(KERNEL(rays) *p, unsigned active)
{
    enum { HALVES = RTL_RAYS_MAX / LANES };
    VEC o[HALVES][3], d[HALVES][3];
    const rtl_ray *r[RTL_RAYS_MAX];
    int top = 32 - __builtin_clz(active);
    p->lanes = (top + LANES - 1) / LANES * LANES;
    for (int i = 0; i < p->lanes; i++) {
        r[i] = p->r[active >> i & 1 ? i : __builtin_ctz(active)];
        p->tmax[i] = !(active >> i & 1) ? -INFINITY : p->c[i] ? p->c[i]->tmax : p->q->tmax;
    }
    for (int h = 0; h < p->lanes; h += LANES)
        if (p->given)
            for (int a = 0; a < 3; a++)
                o[h / LANES][a] = p->go[h / LANES][a], d[h / LANES][a] = p->gd[h / LANES][a];
        else
            KERNEL(ray_lanes)(r + h, o[h / LANES], d[h / LANES], NULL);
#if WIDE_AVX
    p->ray_made = 0;
    for (unsigned m = ~active & ((1u << p->lanes) - 1); m; m &= m - 1)
        p->r[__builtin_ctz(m)] = r[__builtin_ctz(m)]; /* for ray_make */
#endif
    const VEC sign = VSET1(-0.0f), tiny = VSET1(1e-18f), one = VSET1(1.0f);
    int agree = 1;
    for (int a = 0; a < 3; a++) {
        VEC ilo = VSET1(INFINITY), ihi = VSET1(-INFINITY), olo = ilo, ohi = ihi;
        unsigned neg = 0;
        for (int h = 0; h < p->lanes; h += LANES) {
            /* Lanes out of the walk copy a ray that is in it: they widen nothing. */
            VEC dv = d[h / LANES][a], ov = o[h / LANES][a];
            VEC small = VCMPLT(VANDNOT(sign, dv), tiny);
            VEC dd = VOR(VANDNOT(small, dv), VAND(small, VOR(VAND(sign, dv), tiny)));
            VEC inv = VDIV(one, dd);
            VSTORE(p->inv[a] + h, inv);
            VSTORE(p->oi[a] + h, VMUL(ov, inv));
            ilo = VMIN(ilo, inv), ihi = VMAX(ihi, inv), olo = VMIN(olo, ov), ohi = VMAX(ohi, ov);
            neg |= VSIGNS(dv) << h;
        }
        neg &= active;
        agree &= !neg || neg == active;
        p->near[a] = 2 * a + (neg != 0);
        p->ilo[a] = KERNEL(all_min)(ilo), p->ihi[a] = KERNEL(all_max)(ihi);
        olo = KERNEL(all_min)(olo), ohi = KERNEL(all_max)(ohi);
        p->on[a] = neg ? olo : ohi, p->of[a] = neg ? ohi : olo;
    }
    for (unsigned m = ~active & ((1u << p->lanes) - 1); m; m &= m - 1)
        for (int a = 0; a < 3; a++)
            p->inv[a][__builtin_ctz(m)] = p->oi[a][__builtin_ctz(m)] = 0.0f;
    return agree;
}

/* A bit per child of n that some ray of the packet may enter before tmax,
 * and a lower bound on their entry distances: (b - o) inv over the
 * intervals of o and inv, whose corners bound it. The bounds round
 * differently from a ray's own distances, by a few ulps of b, o and the
 * product: both ends are widened by 2^-18 of themselves, far beyond that
 * and far within the boxes' padding. */
static inline unsigned KERNEL(frustum_hits)(const NODE_T *n, const KERNEL(rays) *p, VEC tmin, VEC tmax,
                                            float *t)
{
    const VEC widen = VSET1(1.0f + 0x1p-18f), shrink = VSET1(1.0f - 0x1p-18f);
    unsigned mask = 0;
    for (int h = 0; h < RTL_WIDE; h += LANES) {
        VEC t0 = tmin, t1 = tmax;
        for (int a = 0; a < 3; a++) {
            VEC d = VSUB(KERNEL(planes)(n, p->near[a], h), p->on[a]);
            t0 = VMAX(VMIN(VMUL(d, p->ilo[a]), VMUL(d, p->ihi[a])), t0);
            d = VSUB(KERNEL(planes)(n, p->near[a] ^ 1, h), p->of[a]);
            t1 = VMIN(VMAX(VMUL(d, p->ilo[a]), VMUL(d, p->ihi[a])), t1);
        }
        t0 = VMUL(t0, shrink);
        VSTORE(t + h, t0);
        mask |= VHITS(t0, VMUL(t1, widen)) << h;
    }
    return mask;
}

/* The rays that pass the single-ray box test (node_hits' arithmetic) of
 * child k of n: the ones that would enter it alone. */
static inline unsigned KERNEL(rays_enter)(const KERNEL(rays) *p, const NODE_T *n, int k, VEC tmin)
{
    const VEC widen = VSET1(1.0f + 0x1p-20f);
    VEC bn[3], bf[3];
    for (int a = 0; a < 3; a++)
        bn[a] = VSET1(KERNEL(plane)(n, p->near[a], k)), bf[a] = VSET1(KERNEL(plane)(n, p->near[a] ^ 1, k));
    unsigned mask = 0;
    for (int h = 0; h < p->lanes; h += LANES) {
        VEC t0 = VMAX(VPLANE(bn[0], VLOAD(p->inv[0] + h), VLOAD(p->oi[0] + h)), tmin);
        t0 = VMAX(VPLANE(bn[1], VLOAD(p->inv[1] + h), VLOAD(p->oi[1] + h)), t0);
        t0 = VMAX(VPLANE(bn[2], VLOAD(p->inv[2] + h), VLOAD(p->oi[2] + h)), t0);
        VEC t1 = VMIN(VPLANE(bf[0], VLOAD(p->inv[0] + h), VLOAD(p->oi[0] + h)), VLOAD(p->tmax + h));
        t1 = VMIN(VPLANE(bf[1], VLOAD(p->inv[1] + h), VLOAD(p->oi[1] + h)), t1);
        t1 = VMIN(VPLANE(bf[2], VLOAD(p->inv[2] + h), VLOAD(p->oi[2] + h)), t1);
        mask |= VHITS(t0, VMUL(t1, widen)) << h;
    }
    return mask;
}

typedef struct KERNEL(pentry) {
    uint32_t ref;
    float t;
    unsigned rays;
} KERNEL(pentry);

/* The children of n that the packet's rays (live) may enter, nearest
 * first by the frustum's bound; a leaf child with the rays that enter it
 * alone, an inner child with all of live. Returns how many. */
static inline int KERNEL(children)(const NODE_T *n, KERNEL(rays) *p, VEC tmin, float tfar, unsigned live,
                                   KERNEL(pentry) *e, int sorted)
{
    float tn[RTL_WIDE];
    unsigned hits = KERNEL(frustum_hits)(n, p, tmin, VSET1(tfar), tn);
    p->boxes += RTL_WIDE;
    int ne = 0;
    for (; hits; hits &= hits - 1) {
        int k = __builtin_ctz(hits);
        unsigned rays = live & KERNEL(rays_enter)(p, n, k, tmin);
        p->boxes += (uint64_t)KERNEL(popcount)(live);
        if (!rays)
            continue;
        int j = ne++;
        for (; sorted && j > 0 && e[j - 1].t > tn[k]; j--)
            e[j] = e[j - 1];
        e[j] = (KERNEL(pentry)){n->child[k], tn[k], rays};
    }
    return ne;
}

/* An inner node's step: its children that the rays of *cur may enter
 * pushed but the first, which becomes *cur; 0 when there are none. */
static inline int KERNEL(descend)(const NODE_T *n, KERNEL(rays) *p, VEC tmin, float tfar, int sorted,
                                  KERNEL(pentry) *stack, int *sp, KERNEL(pentry) *cur)
{
    KERNEL(pentry) e[RTL_WIDE];
    int ne = KERNEL(children)(n, p, tmin, tfar, cur->rays, e, sorted);
    if (!ne)
        return 0;
    for (int i = ne - 1; i > 0; i--)
        stack[(*sp)++] = e[i];
    *cur = e[0];
    return 1;
}

/* ---- rays whose signs differ: the hybrid walk ---------------------------
 * Without one near plane per axis there is no frustum, so the packet walks
 * as Embree's hybrid traversal does: each child of a node is tested by
 * every ray still in the walk, a lane a ray, and pushed with the rays that
 * enter it and their entry distances; once a popped node has half the
 * packet's rays or fewer still short of their closest hit, each walks that
 * subtree alone. The top of the tree, which incoherent rays from
 * neighbouring pixels share, is read once for all of them, and each ray's
 * own walk starts below it. (Half: on Embree's diffuse rays a fixed 3, 5
 * or 9 rays, or three quarters of the packet, were no faster;
 * docs/performance.md, issue 36's item 17.) */

/* The rays of the packet that pass child k of n by their own box test:
 * node_hits' arithmetic with each ray's near and far plane the nearer and
 * the farther of the two (lo * inv - oi and hi * inv - oi keep the order
 * of lo and hi, or its reverse, under rounding: the values node_hits
 * takes by the sign of the direction). Their entry distances into t; the
 * least of them into *least, which orders the children. With AVX-512 a
 * packet of more than 8 rays is one vector (lanes_enter16). */
#if WIDE_512
static inline unsigned KERNEL(lanes_enter16)(const KERNEL(rays) *p, const NODE_T *n, int k, float tmin, float *t,
                                             float *least)
{
    const __m512 widen = _mm512_set1_ps(1.0f + 0x1p-20f);
    __m512 t0 = _mm512_set1_ps(tmin), t1 = _mm512_loadu_ps(p->tmax);
    for (int a = 0; a < 3; a++) {
        const __m512 inv = _mm512_loadu_ps(p->inv[a]), oi = _mm512_loadu_ps(p->oi[a]);
        const __m512 ta = _mm512_fmsub_ps(_mm512_set1_ps(KERNEL(plane)(n, 2 * a, k)), inv, oi);
        const __m512 tb = _mm512_fmsub_ps(_mm512_set1_ps(KERNEL(plane)(n, 2 * a + 1, k)), inv, oi);
        t0 = _mm512_max_ps(_mm512_min_ps(ta, tb), t0);
        t1 = _mm512_min_ps(_mm512_max_ps(ta, tb), t1);
    }
    const __mmask16 in = _mm512_cmp_ps_mask(t0, _mm512_mul_ps(t1, widen), _CMP_LE_OQ);
    _mm512_storeu_ps(t, t0);
    *least = _mm512_mask_reduce_min_ps(in, t0);
    return in;
}
#endif

static inline unsigned KERNEL(lanes_enter)(const KERNEL(rays) *p, const NODE_T *n, int k, float tmin, float *t,
                                           float *least)
{
#if WIDE_512
    if (p->lanes > LANES)
        return KERNEL(lanes_enter16)(p, n, k, tmin, t, least);
#endif
    const VEC widen = VSET1(1.0f + 0x1p-20f), inf = VSET1(INFINITY);
    VEC lo[3], hi[3];
    for (int a = 0; a < 3; a++)
        lo[a] = VSET1(KERNEL(plane)(n, 2 * a, k)), hi[a] = VSET1(KERNEL(plane)(n, 2 * a + 1, k));
    unsigned mask = 0;
    VEC near = inf;
    for (int h = 0; h < p->lanes; h += LANES) {
        VEC t0 = VSET1(tmin), t1 = VLOAD(p->tmax + h);
        for (int a = 0; a < 3; a++) {
            const VEC inv = VLOAD(p->inv[a] + h), oi = VLOAD(p->oi[a] + h);
            const VEC ta = VPLANE(lo[a], inv, oi), tb = VPLANE(hi[a], inv, oi);
            t0 = VMAX(VMIN(ta, tb), t0);
            t1 = VMIN(VMAX(ta, tb), t1);
        }
        const VEC in = VCMPLE(t0, VMUL(t1, widen));
        VSTORE(t + h, t0);
        mask |= VSIGNS(in) << h;
        near = VMIN(near, VOR(VAND(in, t0), VANDNOT(in, inf)));
    }
    *least = VFIRST(KERNEL(all_min)(near));
    return mask;
}

/* The rays of `rays` whose entry distance t is within their closest hit. */
static inline unsigned KERNEL(lanes_short)(const KERNEL(rays) *p, const float *t, unsigned rays)
{
#if WIDE_512
    if (p->lanes > LANES)
        return rays & _mm512_cmp_ps_mask(_mm512_loadu_ps(t), _mm512_loadu_ps(p->tmax), _CMP_LE_OQ);
#endif
    unsigned mask = 0;
    for (int h = 0; h < p->lanes; h += LANES)
        mask |= VSIGNS(VCMPLE(VLOADU(t + h), VLOAD(p->tmax + h))) << h;
    return rays & mask;
}

/* The hybrid walk's stack: a node, the rays that enter it and their entry
 * distances. */
typedef struct KERNEL(hstack) {
    uint32_t ref[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    unsigned rays[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    float t[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1][RTL_RAYS_MAX];
    int sp;
} KERNEL(hstack);

/* The children of n that the rays `live` enter: all but the nearest (by
 * their least entry distance) pushed, farthest first, and the nearest
 * into *ref and *live (which its rays entered just now: no test of their
 * distance). 0 when no ray enters any. */
static inline int KERNEL(hybrid_descend)(const rtl_wide_tree *t, const NODE_T *n, KERNEL(rays) *p, float tmin,
                                         uint32_t *ref, unsigned *live, KERNEL(hstack) *s)
{
    float dist[RTL_WIDE][RTL_RAYS_MAX] __attribute__((aligned(32))), least[RTL_WIDE];
    unsigned rays[RTL_WIDE], hits = 0;
    int order[RTL_WIDE], ne = 0;
    /* The children fill the first slots (bvh_wide.c's collapse). */
    for (int k = 0; k < RTL_WIDE && n->child[k] != RTL_WIDE_EMPTY; k++) {
        rays[k] = *live & KERNEL(lanes_enter)(p, n, k, tmin, dist[k], &least[k]);
        if (!rays[k])
            continue;
        hits |= 1u << k;
        int j = ne++;
        for (; j > 0 && least[order[j - 1]] < least[k]; j--)
            order[j] = order[j - 1];
        order[j] = k;
    }
    p->boxes += (uint64_t)RTL_WIDE * (uint64_t)KERNEL(popcount)(*live);
    if (!ne)
        return 0;
    KERNEL(prefetch_children)(t, n, hits);
    for (int i = 0; i < ne - 1; i++, s->sp++) {
        int k = order[i];
        s->ref[s->sp] = n->child[k], s->rays[s->sp] = rays[k];
        memcpy(s->t[s->sp], dist[k], sizeof dist[k]);
    }
    *ref = n->child[order[ne - 1]], *live = rays[order[ne - 1]];
    return 1;
}

/* The next entry of the stack with a ray still short of its closest hit,
 * into *ref and *live; 0 when there is none. */
static inline int KERNEL(hybrid_pop)(const KERNEL(rays) *p, KERNEL(hstack) *s, uint32_t *ref, unsigned *live)
{
    while (s->sp) {
        --s->sp;
        *live = KERNEL(lanes_short)(p, s->t[s->sp], s->rays[s->sp]);
        if (*live) {
            *ref = s->ref[s->sp];
            return 1;
        }
    }
    return 0;
}

/* LANES rays, as lanes o, d and time, carried into x's space as
 * rtl_xform_ray carries each: its operations in its order, lane for lane
 * (the build contracts nothing into FMA), so the same floats. */
static inline void KERNEL(xform_lanes)(const rtl_xform *x, VEC o[3], VEC d[3], VEC time)
{
    if (x->moving) {
        const VEC back = -time;
        o[0] = o[0] + VSET1(x->motion.x) * back, o[1] = o[1] + VSET1(x->motion.y) * back;
        o[2] = o[2] + VSET1(x->motion.z) * back;
    }
    const rtl_real(*m)[4] = x->to_object.m;
    VEC no[3], nd[3];
    for (int a = 0; a < 3; a++) {
        const VEC m0 = VSET1(m[a][0]), m1 = VSET1(m[a][1]), m2 = VSET1(m[a][2]);
        no[a] = m0 * o[0] + m1 * o[1] + m2 * o[2] + VSET1(m[a][3]);
        nd[a] = m0 * d[0] + m1 * d[1] + m2 * d[2];
    }
    for (int a = 0; a < 3; a++)
        o[a] = no[a], d[a] = nd[a];
}

/* The LANES rays of lanes o, d and time written out as rays out[0..]:
 * ray_lanes' transposition backwards, each ray as (o, d.x) and then (d,
 * time) over it. */
static inline void KERNEL(lanes_rays)(const VEC o[3], const VEC d[3], VEC time, rtl_ray *out)
{
    VEC u0 = VUNPACKLO(o[0], o[1]), u1 = VUNPACKHI(o[0], o[1]);
    VEC u2 = VUNPACKLO(o[2], d[0]), u3 = VUNPACKHI(o[2], d[0]);
    VEC v0 = VUNPACKLO(d[0], d[1]), v1 = VUNPACKHI(d[0], d[1]);
    VEC v2 = VUNPACKLO(d[2], time), v3 = VUNPACKHI(d[2], time);
    VRAY_STORE(out, 0, o, VLO(u0, u2)), VRAY_STORE(out, 0, d, VLO(v0, v2));
    VRAY_STORE(out, 1, o, VHI(u0, u2)), VRAY_STORE(out, 1, d, VHI(v0, v2));
    VRAY_STORE(out, 2, o, VLO(u1, u3)), VRAY_STORE(out, 2, d, VLO(v1, v3));
    VRAY_STORE(out, 3, o, VHI(u1, u3)), VRAY_STORE(out, 3, d, VHI(v1, v3));
}

/* The rays of p in `rays` carried into instance in's space, as the packet
 * sub (their states, for closest hits, p's own): under a transform in
 * lanes (ray_lanes, xform_lanes), which sub keeps for its rays_make, and
 * written out as rays for its leaves' tests. The lanes between rays take
 * the first ray's, as rays_make's do. */
static inline void KERNEL(sub_packet)(const rtl_geometry *g, const rtl_instance *in, const KERNEL(rays) *p,
                                      unsigned rays, rtl_ray *local, KERNEL(rays) *sub)
{
    for (unsigned m = rays; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        sub->r[i] = &local[i], sub->c[i] = p->c[i];
    }
    sub->q = p->q, sub->boxes = sub->prims = 0;
    sub->given = in->xform >= 0;
    if (!sub->given) {
        for (unsigned m = rays; m; m &= m - 1)
            local[__builtin_ctz(m)] = *p->r[__builtin_ctz(m)];
        return;
    }
    const rtl_xform *x = &g->xforms[in->xform];
    const rtl_ray *r[RTL_RAYS_MAX];
    const int top = 32 - __builtin_clz(rays), lanes = (top + LANES - 1) / LANES * LANES;
    for (int i = 0; i < lanes; i++)
        r[i] = p->r[rays >> i & 1 ? i : __builtin_ctz(rays)];
    for (int h = 0; h < lanes; h += LANES) {
        VEC *o = sub->go[h / LANES], *d = sub->gd[h / LANES], time;
        KERNEL(ray_lanes)(r + h, o, d, &time);
        KERNEL(xform_lanes)(x, o, d, time);
        KERNEL(lanes_rays)(o, d, time, local + h);
    }
}

/* ---- closest hits ------------------------------------------------------ */

static void KERNEL(walk_closest_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   KERNEL(rays) *p, unsigned active, uint32_t id_delta, uint32_t inst);

/* An instance's mesh tree for the rays of a leaf, carried into its space:
 * as a packet again where their signs still agree. */
static __attribute__((noinline)) void KERNEL(mesh_closest_n)(const rtl_wide *wd, const rtl_geometry *g,
                                                             const rtl_wide_object *ob, KERNEL(rays) *p,
                                                             unsigned rays)
{
    const rtl_instance *in = &g->instances[ob->index];
    KERNEL(rays) sub;
    rtl_ray local[RTL_RAYS_MAX];
    KERNEL(sub_packet)(g, in, p, rays, local, &sub);
    KERNEL(walk_closest_n)(wd, &wd->meshes[ob->tree], g, &sub, rays, in->first - g->meshes[in->mesh].first, ob->index);
    p->boxes += sub.boxes, p->prims += sub.prims;
}

#if WIDE_AVX
/* Whether the leaf's triangles are tested against the rays all at once:
 * a ray at a time costs a test a pair of packets (packets_closest,
 * packets_any), all at once a test a triangle for each RAYS_N rays.
 * (The watertight test is scalar.) */
static inline int KERNEL(lanes_pay)(const KERNEL(rays) *p, const rtl_wide_leaf *lf, unsigned rays)
{
    const unsigned tests = (unsigned)(p->lanes + RAYS_N - 1) / RAYS_N;
    return lf->npackets && !p->q->watertight &&
           (unsigned)KERNEL(popcount)(rays) * ((lf->npackets + 1) / 2) > RTL_PACKET * lf->npackets * tests;
}

/* p->ray, when a leaf first asks for it: most packets never do. */
static void KERNEL(ray_make)(KERNEL(rays) *p)
{
    const int lanes = p->lanes > RAYS_N ? p->lanes : RAYS_N;
    for (int h = 0; h < lanes; h += LANES) {
        const int s = h < p->lanes ? h : 0; /* a packet of 8 twice */
        VEC o[3], d[3];
        if (p->given)
            for (int a = 0; a < 3; a++)
                o[a] = p->go[s / LANES][a], d[a] = p->gd[s / LANES][a];
        else
            KERNEL(ray_lanes)(p->r + s, o, d, NULL);
        VSTORE(p->ray.o.x + h, o[0]), VSTORE(p->ray.o.y + h, o[1]), VSTORE(p->ray.o.z + h, o[2]);
        VSTORE(p->ray.d.x + h, d[0]), VSTORE(p->ray.d.y + h, d[1]), VSTORE(p->ray.d.z + h, d[2]);
    }
    p->ray_made = 1;
}

/* The closest hits of `rays` on the leaf's triangles, each triangle tested
 * against all the packet's rays at once (rays_mt), each ray bounded by its
 * closest hit before the packet (as packet_closest bounds it) and its hits
 * offered to keep: keep's order on t and id makes the closest the one a ray
 * at a time finds, in any order of the tests. Out of line, as lanes_any. */
static __attribute__((noinline)) void KERNEL(lanes_closest)(const rtl_wide_tree *t, const rtl_geometry *g,
                                                             KERNEL(rays) *p, const rtl_wide_leaf *lf, unsigned rays,
                                                             uint32_t id_delta, uint32_t inst)
{
    float bound[RTL_RAYS_MAX] __attribute__((aligned(64)));
    float th[RTL_RAYS_MAX], u[RTL_RAYS_MAX], v[RTL_RAYS_MAX];
    if (!p->ray_made)
        KERNEL(ray_make)(p);
    for (int i = 0; i < RTL_RAYS_MAX; i++)
        bound[i] = -INFINITY;
    for (uint32_t i = lf->first_packet, end = i + lf->npackets; i < end; i++) {
        const rtl_wide_packet *pk = &t->packets[i];
        for (unsigned m = rays; m; m &= m - 1) {
            rtl_wide_closest *c = p->c[__builtin_ctz(m)];
            bound[__builtin_ctz(m)] = c->found ? rtl_next_up(c->tmax) : c->tmax;
            c->prims += pk->count;
        }
        for (uint32_t k = 0; k < pk->count; k++) {
            unsigned hits = 0;
            for (int h = 0; h < p->lanes; h += RAYS_N)
                hits |= KERNEL(rays_mt)(pk, k, p, h, p->q->tmin, RAYS_LOAD(bound + h), g->isect_eps, p->q->cull,
                                        th + h, u + h, v + h)
                        << h;
            const uint32_t id = pk->id[k] + id_delta, in = inst != RTL_NO_INST ? inst : pk->inst[k];
            for (hits &= rays; hits; hits &= hits - 1) {
                const int j = __builtin_ctz(hits);
                KERNEL(keep)(p->c[j], th[j], u[j], v[j], id, in);
            }
        }
    }
}
#endif

/* Always inlined: the frustum and the hybrid walks both call it, and GCC
 * then put it out of line, which with rtl_xform_ray out of line too cost
 * cornellbox_boxes_dynamic 5-8 % of its render. lanes_ok: whether the
 * leaf may test its triangles against the rays all at once (lanes_pay);
 * the frustum walks' leaves only, as the hybrid walk's see about 5 rays
 * (its diffuse packets of 16 were 4-6 % faster without: docs/performance.md,
 * issue 36's item 21). */
static inline __attribute__((always_inline)) void
KERNEL(leaf_closest_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g, KERNEL(rays) *p,
                       const rtl_wide_leaf *lf, unsigned rays, uint32_t id_delta, uint32_t inst, int lanes_ok)
{
#if WIDE_AVX
    if (lanes_ok && KERNEL(lanes_pay)(p, lf, rays))
        KERNEL(lanes_closest)(t, g, p, lf, rays, id_delta, inst);
    else
#else
    (void)lanes_ok;
#endif
    for (unsigned m = rays; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        const rtl_wide_ray w = {p->r[i], p->q, id_delta, inst};
        KERNEL(packets_closest)(t, g, lf, &w, p->c[i]);
    }
    for (uint32_t o = lf->first_object, end = o + lf->nobjects; o < end; o++) {
        const rtl_wide_object *ob = &t->objects[o];
        uint32_t idx[RTL_PACKET];
        int n = KERNEL(plain_spheres)(t, g, o, end, idx);
        if (n) {
            for (unsigned m = rays; m; m &= m - 1) {
                int i = __builtin_ctz(m);
                const rtl_wide_ray w = {p->r[i], p->q, id_delta, inst};
                KERNEL(spheres_closest)(g, idx, n, &w, p->c[i]);
            }
            o += (uint32_t)n - 1;
            continue;
        }
        if (ob->tree >= 0) {
            KERNEL(mesh_closest_n)(wd, g, ob, p, rays);
            continue;
        }
        for (unsigned m = rays; m; m &= m - 1) {
            rtl_wide_closest *c = p->c[__builtin_ctz(m)];
            c->prims++;
            if (rtl_sphere_closest(g, ob->index, p->r[__builtin_ctz(m)], p->q, c->found, c->hit))
                c->found = 1, c->tmax = c->hit->t;
        }
    }
    for (unsigned m = rays; m; m &= m - 1)
        p->tmax[__builtin_ctz(m)] = p->c[__builtin_ctz(m)]->tmax;
}

/* Each ray of `rays` walks t alone from node `from`: a packet of one, or
 * the rays the hybrid walk leaves. */
static inline void KERNEL(alone_closest)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                         KERNEL(rays) *p, unsigned rays, uint32_t from, uint32_t id_delta,
                                         uint32_t inst)
{
    for (; rays; rays &= rays - 1) {
        int i = __builtin_ctz(rays);
        const rtl_wide_ray w = {p->r[i], p->q, id_delta, inst};
        KERNEL(walk_closest)(wd, t, g, &w, p->c[i], from);
        p->tmax[i] = p->c[i]->tmax;
    }
}

/* The hybrid walk of the rays `active` of p (rays_make filled their
 * lanes). Out of line: its stack (32 KiB) stays off the frame of the
 * frustum walk that calls it. */
static __attribute__((noinline)) void KERNEL(hybrid_closest)(const rtl_wide *wd, const rtl_wide_tree *t,
                                                              const rtl_geometry *g, KERNEL(rays) *p, unsigned active,
                                                              uint32_t id_delta, uint32_t inst)
{
    const float tmin = p->q->tmin;
    const int alone = KERNEL(popcount)(active) / 2; /* rays few enough to walk on alone */
    KERNEL(hstack) s;
    s.sp = 0;
    uint32_t ref = t->root;
    unsigned live = active;
    for (;;) {
        if (ref & RTL_WIDE_LEAF) {
            if (ref != RTL_WIDE_EMPTY) {
                const rtl_wide_leaf lf = rtl_wide_leaf_of(t, ref);
                KERNEL(leaf_closest_n)(wd, t, g, p, &lf, live, id_delta, inst, 0);
            }
        } else if (KERNEL(popcount)(live) <= alone) {
            KERNEL(alone_closest)(wd, t, g, p, live, ref, id_delta, inst);
        } else if (KERNEL(hybrid_descend)(t, &NODES(t)[ref], p, tmin, &ref, &live, &s)) {
            continue;
        }
        if (!KERNEL(hybrid_pop)(p, &s, &ref, &live))
            return;
    }
}

/* The farthest closest hit of the packet's rays: a maximum over its lanes,
 * whose rays out of the walk hold -inf (rays_make). (A ray at a time, its
 * chain of compares was an eighth of the frustum walk's time on
 * cornellbox_boxes_dynamic, perf.) */
static float KERNEL(farthest)(const KERNEL(rays) *p)
{
    VEC f = VLOAD(p->tmax);
    for (int h = LANES; h < p->lanes; h += LANES)
        f = VMAX(f, VLOAD(p->tmax + h));
    return VFIRST(KERNEL(all_max)(f));
}

/* Nearest child first; an entry beyond every ray's closest hit when popped
 * is skipped. */
static void KERNEL(walk_closest_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   KERNEL(rays) *p, unsigned active, uint32_t id_delta, uint32_t inst)
{
    if (KERNEL(popcount)(active) < 2) {
        KERNEL(alone_closest)(wd, t, g, p, active, t->root, id_delta, inst);
        return;
    }
    if (!KERNEL(rays_make)(p, active)) {
        KERNEL(hybrid_closest)(wd, t, g, p, active, id_delta, inst);
        return;
    }
    const VEC tmin = VSET1(p->q->tmin);
    KERNEL(pentry) stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    float tfar = KERNEL(farthest)(p);
    KERNEL(pentry) cur = {t->root, 0.0f, active};
    for (;;) {
        if (!(cur.ref & RTL_WIDE_LEAF)) {
            if (KERNEL(descend)(&NODES(t)[cur.ref], p, tmin, tfar, 1, stack, &sp, &cur))
                continue;
        } else if (cur.ref != RTL_WIDE_EMPTY) {
            const rtl_wide_leaf lf = rtl_wide_leaf_of(t, cur.ref);
            KERNEL(leaf_closest_n)(wd, t, g, p, &lf, cur.rays, id_delta, inst, 1);
            tfar = KERNEL(farthest)(p);
        }
        do {
            if (sp == 0)
                return;
            --sp;
        } while (stack[sp].t > tfar);
        cur = stack[sp];
    }
}

static unsigned KERNEL(closest_n)(const void *impl, const rtl_geometry *g, const rtl_ray *rays, unsigned active,
                                  const rtl_query *q, rtl_hit *hits)
{
    const rtl_wide *wd = impl;
    rtl_wide_closest c[RTL_RAYS_MAX];
    KERNEL(rays) p;
    p.q = q, p.boxes = p.prims = 0, p.given = 0;
    for (unsigned m = active; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        c[i] = (rtl_wide_closest){&hits[i], 0, q->tmax, 0, 0};
        p.r[i] = &rays[i], p.c[i] = &c[i];
    }
    KERNEL(walk_closest_n)(wd, &wd->world, g, &p, active, 0, RTL_NO_INST);
    unsigned found = 0;
    for (unsigned m = active; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        found |= (unsigned)c[i].found << i;
        p.boxes += c[i].boxes, p.prims += c[i].prims;
    }
    RTL_COUNT(q->counters, box_tests, p.boxes);
    RTL_COUNT(q->counters, prim_tests, p.prims);
    return found;
}

/* ---- any hit: the rays still unoccluded walk on ------------------------- */

static unsigned KERNEL(walk_any_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   KERNEL(rays) *p, unsigned active);

static __attribute__((noinline)) unsigned KERNEL(mesh_any_n)(const rtl_wide *wd, const rtl_geometry *g,
                                                             const rtl_wide_object *ob, KERNEL(rays) *p,
                                                             unsigned rays)
{
    const rtl_instance *in = &g->instances[ob->index];
    KERNEL(rays) sub;
    rtl_ray local[RTL_RAYS_MAX];
    KERNEL(sub_packet)(g, in, p, rays, local, &sub);
    unsigned hit = KERNEL(walk_any_n)(wd, &wd->meshes[ob->tree], g, &sub, rays);
    p->boxes += sub.boxes, p->prims += sub.prims;
    return hit;
}

#if WIDE_AVX
/* The rays of `rays` that a triangle of the leaf occludes, each triangle
 * tested against all the packet's rays at once (rays_mt), as Embree's
 * hybrid leaves do: where more rays than a packet's triangles reach a
 * leaf, fewer tests than a ray at a time. The same hits ray for ray. */
static __attribute__((noinline)) unsigned KERNEL(lanes_any)(const rtl_wide_tree *t, const rtl_geometry *g, KERNEL(rays) *p,
                                         const rtl_wide_leaf *lf, unsigned rays)
{
    unsigned hit = 0;
    const int n = KERNEL(popcount)(rays);
    float th[RTL_RAYS_MAX], u[RTL_RAYS_MAX], v[RTL_RAYS_MAX];
    const RAYS_VEC tmax = RAYS_SPLAT(p->q->tmax);
    if (!p->ray_made)
        KERNEL(ray_make)(p);
    for (uint32_t i = lf->first_packet, end = i + lf->npackets; i < end && (rays & ~hit); i++) {
        const rtl_wide_packet *pk = &t->packets[i];
        p->prims += (uint64_t)pk->count * (uint64_t)n;
        for (uint32_t k = 0; k < pk->count; k++)
            for (int h = 0; h < p->lanes; h += RAYS_N)
                hit |= KERNEL(rays_mt)(pk, k, p, h, p->q->tmin, tmax, g->isect_eps, p->q->cull, th, u, v) << h;
    }
    return hit & rays;
}
#endif

/* The rays of `rays` that a primitive of the leaf occludes (always
 * inlined, and lanes_ok, as leaf_closest_n). */
static inline __attribute__((always_inline)) unsigned
KERNEL(leaf_any_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g, KERNEL(rays) *p,
                   const rtl_wide_leaf *lf, unsigned rays, int lanes_ok)
{
    unsigned hit = 0;
#if WIDE_AVX
    if (lanes_ok && KERNEL(lanes_pay)(p, lf, rays))
        hit = KERNEL(lanes_any)(t, g, p, lf, rays);
    else
#else
    (void)lanes_ok;
#endif
    for (unsigned m = rays; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        const rtl_wide_ray w = {p->r[i], p->q, 0, RTL_NO_INST};
        hit |= (unsigned)KERNEL(packets_any)(t, g, lf, &w, &p->prims) << i;
    }
    for (uint32_t o = lf->first_object, end = o + lf->nobjects; o < end && (rays & ~hit); o++) {
        const rtl_wide_object *ob = &t->objects[o];
        uint32_t idx[RTL_PACKET];
        int n = KERNEL(plain_spheres)(t, g, o, end, idx);
        if (n) {
            for (unsigned m = rays & ~hit; m; m &= m - 1)
                hit |= (unsigned)KERNEL(spheres_any)(g, idx, n, p->r[__builtin_ctz(m)], p->q, &p->prims)
                       << __builtin_ctz(m);
            o += (uint32_t)n - 1;
            continue;
        }
        if (ob->tree >= 0) {
            hit |= KERNEL(mesh_any_n)(wd, g, ob, p, rays & ~hit);
            continue;
        }
        for (unsigned m = rays & ~hit; m; m &= m - 1) {
            p->prims++;
            hit |= (unsigned)rtl_sphere_any(g, ob->index, p->r[__builtin_ctz(m)], p->q) << __builtin_ctz(m);
        }
    }
    return hit;
}

/* The rays of `rays` occluded, each walking t alone from node `from`. */
static inline unsigned KERNEL(alone_any)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                         KERNEL(rays) *p, unsigned rays, uint32_t from)
{
    unsigned hit = 0;
    for (; rays; rays &= rays - 1) {
        int i = __builtin_ctz(rays);
        const rtl_wide_ray w = {p->r[i], p->q, 0, RTL_NO_INST};
        hit |= (unsigned)KERNEL(walk_any)(wd, t, g, &w, &p->boxes, &p->prims, from) << i;
    }
    return hit;
}

/* The hybrid walk for any hits: an occluded ray's tmax becomes -inf, so
 * that it enters nothing more. */
static __attribute__((noinline)) unsigned KERNEL(hybrid_any)(const rtl_wide *wd, const rtl_wide_tree *t,
                                                              const rtl_geometry *g, KERNEL(rays) *p, unsigned active)
{
    const float tmin = p->q->tmin;
    const int alone = KERNEL(popcount)(active) / 2;
    KERNEL(hstack) s;
    s.sp = 0;
    uint32_t ref = t->root;
    unsigned live = active, hit = 0;
    for (;;) {
        unsigned got = 0;
        if (ref & RTL_WIDE_LEAF) {
            if (ref != RTL_WIDE_EMPTY) {
                const rtl_wide_leaf lf = rtl_wide_leaf_of(t, ref);
                got = KERNEL(leaf_any_n)(wd, t, g, p, &lf, live, 0);
            }
        } else if (KERNEL(popcount)(live) <= alone) {
            got = KERNEL(alone_any)(wd, t, g, p, live, ref);
        } else if (KERNEL(hybrid_descend)(t, &NODES(t)[ref], p, tmin, &ref, &live, &s)) {
            continue;
        }
        for (unsigned m = got; m; m &= m - 1)
            p->tmax[__builtin_ctz(m)] = -INFINITY;
        if ((hit |= got) == active || !KERNEL(hybrid_pop)(p, &s, &ref, &live))
            return hit;
    }
}

static unsigned KERNEL(walk_any_n)(const rtl_wide *wd, const rtl_wide_tree *t, const rtl_geometry *g,
                                   KERNEL(rays) *p, unsigned active)
{
    if (KERNEL(popcount)(active) < 2)
        return KERNEL(alone_any)(wd, t, g, p, active, t->root);
    if (!KERNEL(rays_make)(p, active))
        return KERNEL(hybrid_any)(wd, t, g, p, active);
    const VEC tmin = VSET1(p->q->tmin);
    const float tfar = p->q->tmax;
    KERNEL(pentry) stack[RTL_BVH_MAX_DEPTH * (RTL_WIDE - 1) + 1];
    int sp = 0;
    unsigned live = active;
    KERNEL(pentry) cur = {t->root, 0.0f, active};
    for (;;) {
        if (!(cur.ref & RTL_WIDE_LEAF)) {
            if (KERNEL(descend)(&NODES(t)[cur.ref], p, tmin, tfar, 0, stack, &sp, &cur))
                continue;
        } else if (cur.ref != RTL_WIDE_EMPTY) {
            const rtl_wide_leaf lf = rtl_wide_leaf_of(t, cur.ref);
            unsigned hit = KERNEL(leaf_any_n)(wd, t, g, p, &lf, cur.rays, 1);
            for (unsigned m = hit; m; m &= m - 1)
                p->tmax[__builtin_ctz(m)] = -INFINITY;
            if (!(live &= ~hit))
                return active;
        }
        do {
            if (sp == 0)
                return active & ~live;
            cur = stack[--sp];
        } while (!(cur.rays &= live));
    }
}

static unsigned KERNEL(any_n)(const void *impl, const rtl_geometry *g, const rtl_ray *rays, unsigned active,
                              const rtl_query *q)
{
    const rtl_wide *wd = impl;
    KERNEL(rays) p;
    p.q = q, p.boxes = p.prims = 0, p.given = 0;
    for (unsigned m = active; m; m &= m - 1) {
        int i = __builtin_ctz(m);
        p.r[i] = &rays[i], p.c[i] = NULL;
    }
    unsigned hit = KERNEL(walk_any_n)(wd, &wd->world, g, &p, active);
    RTL_COUNT(q->counters, box_tests, p.boxes);
    RTL_COUNT(q->counters, prim_tests, p.prims);
    return hit;
}

#undef VSUB
#undef VDIV
#undef VAND
#undef VOR
#undef VANDNOT
#undef VCMPLT
#undef VCMPLE
#undef VLOADU
#undef VFIRST
#undef VSIGNS
#undef VLO
#undef VHI
#undef VUNPACKLO
#undef VUNPACKHI
#undef VRAY
#undef VRAY_STORE
#if WIDE_AVX
#undef RAYS_N
#undef RAYS_VEC
#undef RAYS_LOAD
#undef RAYS_SPLAT
#endif
