/* What a ray query carries: its kind (for the statistics), its
 * parameters and the counters it adds to. The accelerators' interface
 * (accel.h) and the primitive tests they share (prim.h) both take them. */
#ifndef RTL_QUERY_H
#define RTL_QUERY_H

#include <stdint.h>

#include "geometry/ray.h"
#include "geometry/triangle.h"

typedef enum rtl_ray_kind {
    RTL_RAY_PRIMARY,
    RTL_RAY_SHADOW,
    RTL_RAY_REFLECTION,
    RTL_RAY_REFRACTION,
    RTL_RAY_AREA_SHADOW, /* a shadow ray to a point on an area light */
    RTL_RAY_KINDS
} rtl_ray_kind;

/* Render statistics, one per thread, summed after the render. */
typedef struct rtl_counters {
    uint64_t rays[RTL_RAY_KINDS];
    uint64_t box_tests;  /* ray-box slab tests */
    uint64_t prim_tests; /* ray-triangle and ray-sphere tests */
    char pad[64];        /* keeps two threads' counters off one cache line */
} rtl_counters;

/* Adds n to a counter when statistics are on for this render. Built with
 * -Dstats=false (RTL_STATS 0) the counting is compiled out altogether;
 * docs/performance.md measures what the check costs when it is compiled in. */
#ifndef RTL_STATS
#define RTL_STATS 1
#endif
#if RTL_STATS
#define RTL_COUNT(counters, field, n)                                                                                  \
    do {                                                                                                               \
        if (counters)                                                                                                  \
            (counters)->field += (n);                                                                                  \
    } while (0)
#else
#define RTL_COUNT(counters, field, n) ((void)(counters))
#endif

/* One query's parameters. */
typedef struct rtl_query {
    rtl_real tmin, tmax;
    int cull;               /* skip triangles whose geometric normal faces away from the ray */
    rtl_counters *counters; /* NULL when statistics are off */
    int watertight;         /* the watertight triangle test (shear set) instead of Moller-Trumbore */
    rtl_tri_shear shear;
} rtl_query;

#endif
