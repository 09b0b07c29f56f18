/* Accelerators: one table of function pointers per structure (one file
 * each in this folder), registered by name in accel.c.
 *
 * An accelerator is built over a geometry (scene/geometry.h: meshes drawn
 * by instances, some under a transform, and spheres) and answers two
 * queries over its bounded primitives (triangles and spheres): the closest
 * hit, and whether anything is hit at all (shadow rays, which may stop at
 * the first hit). Planes are unbounded and stay outside every structure:
 * rtl_accel_closest() and rtl_accel_any() test them beside the
 * accelerator, so no implementation deals with them.
 *
 * Every implementation must return what naive returns: the same primitive
 * and the same t, bit for bit, because all of them call the routines in
 * accel/prim.h (which also carry rays into instances) and break ties
 * between equal t by the lower primitive id. */
#ifndef RTL_ACCEL_H
#define RTL_ACCEL_H

#include <stddef.h>
#include <stdint.h>

#include "accel/query.h"
#include "scene/geometry.h"

/* What a structure reports of itself (--stats). */
typedef struct rtl_accel_stats {
    double nodes, leaves, max_depth;
    double mean_leaf_prims, max_leaf_prims;
    double bytes;
    double node_bytes; /* of the inner nodes alone, where a structure reports them; 0: not reported */
    double sah_cost;  /* root-normalised, traversal and intersection cost 1 */
    double simd_bits; /* width of the vectors the traversal runs on; 0: scalar */
    double refs_per_prim; /* structures that list a primitive in several places (grid, kdtree); 0: none */
    double empty_leaves;  /* theirs: cells or leaves that list nothing */
} rtl_accel_stats;

typedef enum rtl_split_axis { RTL_AXIS_LONGEST, RTL_AXIS_RANDOM } rtl_split_axis;

/* The "levels" setting. A builder sees 1: one tree over every world-space
 * triangle, with a tree per mesh only for instances under a transform; or
 * 2: one tree per mesh under a tree of instances. rtl_accel_build turns
 * auto into whichever costs less; the setting's 1 also bakes the
 * instances (the commit flattens the geometry), so that one tree holds
 * every triangle. */
typedef enum rtl_levels { RTL_LEVELS_AUTO, RTL_LEVELS_1, RTL_LEVELS_2 } rtl_levels;

/* The "motion" setting: how a structure bounds what moves. SWEPT: every
 * box of a moving object covers it over the whole exposure (every
 * structure); LERP: the binary BVHs' top level keeps each node's boxes at
 * time 0 and 1 and tests the box interpolated at the ray's time. */
typedef enum rtl_motion_mode { RTL_MOTION_SWEPT, RTL_MOTION_LERP } rtl_motion_mode;

/* The "rebuild" setting: what a sequence's next frame makes of the frame
 * before's structure, as Embree's per-geometry commits and refit quality
 * do. FULL builds everything again. CHANGED keeps the tree of each mesh
 * whose stored triangles are the same (a mesh that only moved under its
 * transform among them), builds the others' and the top level anew.
 * REFIT does the same but, where a mesh's triangles moved and their count
 * did not, keeps its tree's topology and recomputes its boxes, until its
 * SAH cost grows past refit_limit times its cost when it was built. */
typedef enum rtl_rebuild { RTL_REBUILD_FULL, RTL_REBUILD_CHANGED, RTL_REBUILD_REFIT } rtl_rebuild;

/* A sequence's frame offered the structure of the frame before (prev:
 * NULL on the first), and what the build made of its mesh trees. A build
 * may take trees out of prev, which its release then leaves alone. */
typedef struct rtl_reuse {
    struct rtl_accel *prev;
    rtl_rebuild policy; /* CHANGED or REFIT */
    double refit_limit;
    uint32_t kept, rebuilt, refitted; /* mesh trees (rebuilt: built, the first frame's too) */
    double saved_ms; /* the kept trees' build times, and the refitted ones' less their refit */
    double worst_refit; /* the largest SAH cost of a refitted tree over its cost when built (decayed ones too) */
    int whole;       /* the structure has no mesh trees to keep: built whole */
    int sequence;    /* a sequence of frames: levels auto is 2, so that every mesh has a tree to keep */
} rtl_reuse;

typedef struct rtl_build_options {
    rtl_split_axis split_axis; /* bvh-median */
    int sah_bins;              /* bvh-sah, bvh-wide */
    int robust;                /* embree: its robust (watertight) mode, for tri-test watertight */
    rtl_levels levels;         /* the hierarchies */
    int simd;                  /* bvh-wide: 0 the best the CPU has, else 1 + an rtl_isa */
    int threads;               /* building threads; 0: all cores */
    double rays;               /* auto: rays a render of the scene traces, about; 0: unknown */
    rtl_real grid_lambda;         /* grid: cells per primitive, about; 0: RTL_GRID_LAMBDA */
    rtl_real sbvh_budget;         /* bvh-sbvh: extra references per primitive at most; 0: RTL_SBVH_BUDGET */
    rtl_real kd_traverse, kd_isect; /* kdtree: the SAH's step and test costs; 0: RTL_KD_* */
    rtl_motion_mode motion;       /* the binary BVHs' top level */
    int packets;                  /* auto: renders trace their rays in packets (render wavefront) */
    /* A frame of a sequence rebuilt per mesh (rebuild changed or refit), or NULL. */
    rtl_reuse *reuse;
} rtl_build_options;

/* The defaults of those settings (docs/accelerators.md says why). */
#define RTL_GRID_LAMBDA RTL_R(4.0)
#define RTL_SBVH_BUDGET RTL_R(1.0)
#define RTL_KD_TRAVERSE RTL_R(1.0)
#define RTL_KD_ISECT RTL_R(80.0)

/* RTL_USES_*: build options a structure reads. RTL_REUSES_TREES: it can
 * keep mesh trees of a sequence's previous frame (rtl_reuse). */
enum { RTL_USES_LEVELS = 1, RTL_USES_SIMD = 2, RTL_REUSES_TREES = 4 };

typedef int (*rtl_query_fn)(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q,
                            rtl_hit *hit);
typedef int (*rtl_any_fn)(const void *impl, const rtl_geometry *g, const rtl_ray *ray, const rtl_query *q);

/* Packets: rays[i] for each bit i of active (at most RTL_RAYS_MAX rays),
 * all with one query. The result has bit i set where ray i found a hit
 * (closest: hits[i] filled, as the single query would fill it; any: it
 * is occluded). A structure without packet queries answers them a ray at
 * a time; with them, every ray must get the hit it gets alone. The query
 * is Moller-Trumbore's (watertight 0): the watertight test's shear is a
 * ray's own, and its rays go one at a time (rtl_closest_hits). */
enum { RTL_RAYS_MAX = 16 };
typedef unsigned (*rtl_closest_n_fn)(const void *impl, const rtl_geometry *g, const rtl_ray *rays, unsigned active,
                                     const rtl_query *q, rtl_hit *hits);
typedef unsigned (*rtl_any_n_fn)(const void *impl, const rtl_geometry *g, const rtl_ray *rays, unsigned active,
                                 const rtl_query *q);

/* The queries a built structure answers. */
typedef struct rtl_queries {
    rtl_query_fn closest;
    rtl_any_fn any;
    rtl_closest_n_fn closest_n; /* NULL: a ray at a time */
    rtl_any_n_fn any_n;
} rtl_queries;

typedef struct rtl_accel_type {
    const char *name;
    const char *description; /* one line, for --list-accels */
    /* Returns the structure, or NULL after rtl_fail(). */
    void *(*build)(const rtl_geometry *g, const rtl_build_options *opt);
    /* Closest bounded primitive with q->tmin < t < q->tmax; fills hit and
     * returns 1, or returns 0 and leaves hit alone. */
    rtl_query_fn closest;
    /* 1 as soon as any bounded primitive has q->tmin < t < q->tmax. */
    rtl_any_fn any;
    void (*stats)(const void *impl, const rtl_geometry *g, rtl_accel_stats *out);
    void (*release)(void *impl);
    /* Optional: the queries to call for this structure in place of closest
     * and any, e.g. kernels chosen for the CPU at build (one indirect call
     * a ray fewer than dispatching inside closest), and its packet queries. */
    void (*bind)(const void *impl, rtl_queries *out);
    /* The build options that select different code in it (RTL_USES_*),
     * each of which the correctness gate checks. */
    unsigned uses;
    /* Set only by policies (auto): picks the structure to build instead,
     * writing the reason into note. */
    const struct rtl_accel_type *(*choose)(const rtl_geometry *g, const rtl_build_options *opt, char *note,
                                           size_t note_size);
    /* A structure that keeps mesh trees but cannot refit them: why. */
    const char *no_refit;
} rtl_accel_type;

typedef struct rtl_accel {
    const rtl_accel_type *type;
    void *impl;
    rtl_queries q; /* the type's, or what its bind chose */
    const rtl_geometry *geom; /* what it was built over; must outlive it */
    char note[320];           /* e.g. what auto chose and why */
} rtl_accel;

int rtl_accel_type_count(void);
const rtl_accel_type *rtl_accel_type_at(int index);

/* NULL, after rtl_fail() with a message listing the valid names, for an
 * unknown name. */
const rtl_accel_type *rtl_accel_find(const char *name);

rtl_accel *rtl_accel_build(const rtl_accel_type *type, const rtl_geometry *g, const rtl_build_options *opt);
void rtl_accel_release(rtl_accel *accel);

/* The queries the renderer uses: the accelerator plus the planes. */
int rtl_accel_closest(const rtl_accel *accel, const rtl_ray *ray, const rtl_query *q, rtl_hit *hit);
int rtl_accel_any(const rtl_accel *accel, const rtl_ray *ray, const rtl_query *q);

/* The same for a packet (rtl_closest_n_fn, rtl_any_n_fn): the structure's
 * packet queries, or one ray at a time where it has none. */
unsigned rtl_accel_closest_n(const rtl_accel *accel, const rtl_ray *rays, unsigned active, const rtl_query *q,
                             rtl_hit *hits);
unsigned rtl_accel_any_n(const rtl_accel *accel, const rtl_ray *rays, unsigned active, const rtl_query *q);

#endif
