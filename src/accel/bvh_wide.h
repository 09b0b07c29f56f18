/* bvh-wide's layout, shared by its builder (bvh_wide.c) and its traversal
 * kernels (bvh_wide_kernels.c, compiled once per instruction set).
 *
 * Nodes have 8 children whose boxes are stored as structure-of-arrays, so
 * that one ray is tested against all eight at once; triangles sit in
 * leaves as packets of 4, also structure-of-arrays, tested 4 at a time
 * with the same Moller-Trumbore arithmetic as the scalar test (lane for
 * lane, so hits are bit-identical). Packets of 4 rather than 8 keep the
 * lanes of small leaves from going empty. A leaf may also hold objects that are
 * not triangles of the world: spheres, and instances under a transform,
 * whose mesh has a tree of its own. */
#ifndef RTL_BVH_WIDE_H
#define RTL_BVH_WIDE_H

#include <stdint.h>

#include <math.h>

#include "accel/accel.h"
#include "accel/bvh.h"
#include "util/cpu.h"

enum { RTL_WIDE = 8, RTL_PACKET = 4 };

/* child[i]: an inner node's index; or RTL_WIDE_LEAF | index into leaves;
 * or, for a leaf of one or two packets and no objects, RTL_WIDE_LEAF |
 * RTL_WIDE_DIRECT | (RTL_WIDE_TWO if two) | its first packet, so that a
 * walk reaches the triangles without loading the leaf first (on the 1M
 * sphere a cache miss of its own); or RTL_WIDE_EMPTY (its box is empty:
 * lo +inf, hi -inf, never hit). rtl_wide_leaf_of reads either leaf. */
#define RTL_WIDE_LEAF 0x80000000u
#define RTL_WIDE_DIRECT 0x40000000u
#define RTL_WIDE_TWO 0x20000000u
#define RTL_WIDE_DIRECT_MASK 0x1fffffffu /* the first packet; all ones is not one (empty) */
#define RTL_WIDE_EMPTY 0xffffffffu

typedef struct rtl_wide_node {
    /* b[0] lo x, b[1] hi x, b[2] lo y, b[3] hi y, b[4] lo z, b[5] hi z: the
     * near plane of an axis is b[2 axis + sign of the ray's direction]. */
    float b[6][RTL_WIDE];
    uint32_t child[RTL_WIDE];
} __attribute__((aligned(32))) rtl_wide_node;

/* The compressed node of bvh-wide-q: each child plane quantised to 8 bits
 * of its parent's box, as in the compressed wide BVHs of Ylitie, Karras
 * and Laine (2017) and Embree's compressed nodes: plane r of child k is
 * origin[r / 2] + q[r][k] * scale[r / 2], computed as a multiply then an
 * add (in every kernel, so that the builder can check it), and never
 * inside the exact box: a lo plane decodes at or below the child's lo, a
 * hi plane at or above its hi. An empty child decodes inverted (lo above
 * hi) or, on a flat axis, to the plane itself; its reference is
 * RTL_WIDE_EMPTY either way. 104 bytes against the float node's 224. */
typedef struct rtl_wide_qnode {
    float origin[3], scale[3];
    uint8_t q[6][RTL_WIDE]; /* rows as rtl_wide_node's b */
    uint32_t child[RTL_WIDE];
} rtl_wide_qnode;

/* 4 triangles in Moller-Trumbore form; unused lanes are degenerate (all
 * zero: det 0, never hit). */
typedef struct rtl_wide_packet {
    float v0[3][RTL_PACKET], e1[3][RTL_PACKET], e2[3][RTL_PACKET];
    uint32_t id[RTL_PACKET];     /* primitive id (in a mesh's tree: the stored index, + the walk's delta) */
    uint32_t inst[RTL_PACKET];   /* the instance that draws it (world tree only) */
    uint32_t stored[RTL_PACKET]; /* stored triangle, for the watertight test */
    uint32_t count;              /* lanes in use */
} __attribute__((aligned(16))) rtl_wide_packet;

/* An object in a leaf: a sphere, or an instance under a transform. */
typedef struct rtl_wide_object {
    uint32_t index;  /* sphere index, or instance index */
    int32_t tree;    /* instance: index of its mesh's tree; sphere: -1 */
} rtl_wide_object;

typedef struct rtl_wide_leaf {
    uint32_t first_packet, npackets;
    uint32_t first_object, nobjects;
} rtl_wide_leaf;

typedef struct rtl_wide_tree {
    rtl_wide_node *nodes; /* root at 0; NULL in a compressed tree */
    rtl_wide_qnode *qnodes; /* the compressed tree's (bvh-wide-q); else NULL */
    uint32_t nnodes;
    rtl_wide_leaf *leaves;
    uint32_t nleaves;
    rtl_wide_packet *packets;
    uint32_t npackets;
    rtl_wide_object *objects;
    uint32_t nobjects;
    uint32_t depth;
    uint32_t root; /* child reference of the root: node 0, a single leaf, or empty */
    rtl_aabb box;  /* of everything in it */
    uint32_t nitems, nrefs; /* items built over, and their references (more with spatial splits) */
    double built_ms, fresh_cost; /* a mesh's tree: its build, and its SAH cost then (rtl_reuse) */
} rtl_wide_tree;

/* The leaf a child reference (RTL_WIDE_LEAF, not empty) names. */
static inline rtl_wide_leaf rtl_wide_leaf_of(const rtl_wide_tree *t, uint32_t ref)
{
    if (ref & RTL_WIDE_DIRECT)
        return (rtl_wide_leaf){ref & RTL_WIDE_DIRECT_MASK, ref & RTL_WIDE_TWO ? 2u : 1u, 0, 0};
    return t->leaves[ref & ~RTL_WIDE_LEAF];
}

/* The whole structure: the world's tree, and one tree per mesh that a
 * transformed instance draws. */
typedef struct rtl_wide {
    rtl_wide_tree world;
    rtl_wide_tree *meshes;
    uint32_t nmeshes; /* geometry meshes */
    int isa;          /* RTL_ISA_* its kernels were chosen for */
} rtl_wide;

/* The ray of one query in the space of the tree it walks. */
typedef struct rtl_wide_ray {
    const rtl_ray *r;
    const rtl_query *q;
    uint32_t id_delta; /* added to a packet's ids (a mesh tree walked for an instance) */
    uint32_t inst;     /* RTL_NO_INST: the packet's own */
} rtl_wide_ray;

/* A closest-hit query's state across the trees it walks. */
typedef struct rtl_wide_closest {
    rtl_hit *hit;
    int found;
    float tmax; /* the closest hit so far, or the query's tmax */
    uint64_t boxes, prims;
} rtl_wide_closest;

/* The kernels of one instruction set; impl is the structure, whose first
 * member is its rtl_wide. */
typedef struct rtl_wide_kernels {
    const char *name;
    rtl_query_fn closest;
    rtl_any_fn any;
    rtl_closest_n_fn closest_n; /* packets (bvh_wide_packets.h) */
    rtl_any_n_fn any_n;
} rtl_wide_kernels;

extern const rtl_wide_kernels rtl_wide_sse, rtl_wide_avx2, rtl_wide_avx512;
extern const rtl_wide_kernels rtl_wide_sse_q, rtl_wide_avx2_q, rtl_wide_avx512_q; /* over compressed nodes */

/* The structure's function table, shared by bvh-wide, bvh-wide-sbvh
 * (bvh_wide_sbvh.c) and bvh-wide-q (bvh_wide_q.c), which differ in the
 * binary tree collapsed (the SAH tree, or with RTL_WIDE_SPATIAL the
 * spatial-split tree of bvh-sbvh) and in the nodes (RTL_WIDE_COMPRESSED:
 * rtl_wide_qnode). */
enum { RTL_WIDE_SPATIAL = 1, RTL_WIDE_COMPRESSED = 2 };
void *rtl_wide_accel_build(const rtl_geometry *g, const rtl_build_options *opt, unsigned flags);
int rtl_wide_accel_closest(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q, rtl_hit *hit);
int rtl_wide_accel_any(const void *impl, const rtl_geometry *g, const rtl_ray *r, const rtl_query *q);
void rtl_wide_accel_bind(const void *impl, rtl_queries *out);
void rtl_wide_accel_stats(const void *impl, const rtl_geometry *g, rtl_accel_stats *out);
void rtl_wide_accel_release(void *impl);

#endif
