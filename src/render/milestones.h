/* The course's milestones as render switches: --stage stops the shading
 * at one milestone, --bug reproduces a classic mistake. Both are checked
 * per hit or per image, or built into the geometry at commit, never in the
 * traversal loops. */
#ifndef RTL_MILESTONES_H
#define RTL_MILESTONES_H

/* Each stage adds to the one before; SMOOTH is the full renderer. */
typedef enum rtl_stage {
    RTL_STAGE_HIT,
    RTL_STAGE_AMBIENT,
    RTL_STAGE_DIFFUSE,
    RTL_STAGE_SPECULAR,
    RTL_STAGE_SHADOWS,
    RTL_STAGE_MIRROR,
    RTL_STAGE_CONDUCTOR,
    RTL_STAGE_DIELECTRIC,
    RTL_STAGE_SMOOTH,
    RTL_STAGE_COUNT
} rtl_stage;

/* Bugs are bits: several may be on at once. */
typedef enum rtl_bug {
    RTL_BUG_UNNORMALIZED_U = 1 << 0,
    RTL_BUG_NO_NORMAL_FLIP = 1 << 1,
    RTL_BUG_CROSS_MESH_NORMALS = 1 << 2,
    RTL_BUG_NO_SHADOW_EPSILON = 1 << 3,
    RTL_BUG_NORMALS_BY_M = 1 << 4,
    RTL_BUG_REVERSED_TRANSFORMS = 1 << 5,
    RTL_BUG_IGNORE_RESET = 1 << 6,
} rtl_bug;

enum { RTL_BUG_KINDS = 7 };

/* The bugs that live in the geometry's layout (scene/geometry.h) rather
 * than in shading: changing them rebuilds the geometry at commit. */
#define RTL_BUGS_GEOMETRY                                                                                              \
    (RTL_BUG_CROSS_MESH_NORMALS | RTL_BUG_NORMALS_BY_M | RTL_BUG_REVERSED_TRANSFORMS | RTL_BUG_IGNORE_RESET)

typedef struct rtl_switch_info {
    const char *name, *description;
} rtl_switch_info;

extern const rtl_switch_info rtl_stages[RTL_STAGE_COUNT];
extern const rtl_switch_info rtl_bugs[RTL_BUG_KINDS]; /* bit i is rtl_bugs[i] */

#endif
