/* The course's milestones as render switches: --stage stops the shading
 * at one milestone, --bug reproduces a classic mistake. Both are checked
 * per hit or per image, or built into the geometry at commit, never in the
 * traversal loops. */
#ifndef RTL_MILESTONES_H
#define RTL_MILESTONES_H

/* Each stage adds to the one before; the last (RTL_STAGE_FULL) is the
 * full renderer. The stages up to SMOOTH are the Whitted tracer of
 * homeworks 1 and 2 (one ray through each pixel's centre); the ones after
 * add homework 3's sampling one kind at a time, each random dimension
 * taking its domain's centre (time 0: objects where their transform puts
 * them) until its stage; then homework 4's textures, which every stage
 * before UV leaves out; then homework 5's lights, each kind dark before
 * its stage, and tone mapping (image/tonemap.h), which the stages before
 * TONEMAP leave out (the LDR image is clamped as without Tonemap); then
 * homework 6's path tracer (integrators/path.c), whose stages the ray
 * tracer does not know. */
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
    RTL_STAGE_CENTRE,   /* HW3: NumSamples rays, all through the pixel's centre */
    RTL_STAGE_JITTERED, /* + jittered in the pixel's strata */
    RTL_STAGE_AREA,     /* + a point on each area light per sample */
    RTL_STAGE_DOF,      /* + a point on the lens */
    RTL_STAGE_MOTION,   /* + a time in the exposure */
    RTL_STAGE_GLOSSY,   /* + glossy reflection: homework 3's full renderer */
    RTL_STAGE_UV,       /* HW4: a textured object shows its texture coordinates as colour, unshaded */
    RTL_STAGE_NEAREST,  /* + its textures' colours, every image looked up nearest */
    RTL_STAGE_BILINEAR, /* + bilinear where the scene asks for bilinear or trilinear */
    RTL_STAGE_TRILINEAR, /* + trilinear mip-mapping where it asks for it */
    RTL_STAGE_NORMAL_MAP, /* + normal maps (replace_normal) */
    RTL_STAGE_BUMP,     /* + bump maps (bump_normal): homework 4's full renderer */
    RTL_STAGE_DIRECTIONAL, /* HW5: + directional lights (each light kind lights nothing before its stage) */
    RTL_STAGE_SPOT,     /* + spot lights */
    RTL_STAGE_ENVIRONMENT, /* + environment lights (escaped rays see BackgroundColor before) */
    RTL_STAGE_TONEMAP,  /* + the cameras' tone maps: the ray tracer's full renderer */
    RTL_STAGE_PT_DIRECT, /* HW6, the path tracer (the ray tracer has it all by now): light of one interaction */
    RTL_STAGE_PT_BOUNCE, /* + one bounce */
    RTL_STAGE_PT_PATHS, /* + full paths, Russian roulette */
    RTL_STAGE_PT_NEE,   /* + next-event estimation to emitters and environments, where the camera asks */
    RTL_STAGE_PT_MIS,   /* + multiple importance sampling, where it asks: the full renderer */
    RTL_STAGE_COUNT,
    RTL_STAGE_FULL = RTL_STAGE_COUNT - 1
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
    RTL_BUG_TIME_PER_RAY = 1 << 7,
    RTL_BUG_CORRELATED_SAMPLES = 1 << 8,
    RTL_BUG_AREA_LIGHT_NO_COSINE = 1 << 9,
    RTL_BUG_TEXTURE_V_FLIP = 1 << 10,
    RTL_BUG_NO_DEGAMMA = 1 << 11,
    RTL_BUG_BUMP_OBJECT_SPACE = 1 << 12,
    RTL_BUG_SPOT_FULL_ANGLE = 1 << 13,
    RTL_BUG_NO_TONEMAP_GAMMA = 1 << 14,
    RTL_BUG_ENV_FLIP_U = 1 << 15,
    RTL_BUG_PDF_MISSING_COS = 1 << 16,
    RTL_BUG_MIS_DOUBLE_COUNT = 1 << 17,
    RTL_BUG_RR_NO_REWEIGHT = 1 << 18,
} rtl_bug;

enum { RTL_BUG_KINDS = 19 };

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
