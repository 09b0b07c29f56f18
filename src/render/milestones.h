/* The course's milestones as render switches: --stage stops the shading
 * at one milestone, --bug reproduces a classic mistake. Both are checked
 * per hit or per image, never in the traversal loops. */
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
} rtl_bug;

enum { RTL_BUG_KINDS = 4 };

typedef struct rtl_switch_info {
    const char *name, *description;
} rtl_switch_info;

extern const rtl_switch_info rtl_stages[RTL_STAGE_COUNT];
extern const rtl_switch_info rtl_bugs[RTL_BUG_KINDS]; /* bit i is rtl_bugs[i] */

#endif
