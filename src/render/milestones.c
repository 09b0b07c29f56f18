#include "render/milestones.h"

const rtl_switch_info rtl_stages[RTL_STAGE_COUNT] = {
    {"hit", "white where a camera ray hits anything, the background elsewhere"},
    {"ambient", "ambient reflectance x ambient light"},
    {"diffuse", "+ diffuse light from each point light, no shadows yet"},
    {"specular", "+ Blinn-Phong highlights"},
    {"shadows", "+ hard shadows (a shadow ray to each light)"},
    {"mirror", "+ mirror reflection, up to MaxRecursionDepth bounces"},
    {"conductor", "+ conductors: Fresnel-weighted, tinted reflection"},
    {"dielectric", "+ dielectrics: Fresnel reflection and refraction, Beer's law"},
    {"smooth", "+ smooth shading of smooth meshes (homework 2's full renderer)"},
    {"centre", "HW3: NumSamples samples a pixel, every one through its centre (area lights at their centre)"},
    {"jittered", "+ samples jittered, one in each cell of the pixel's strata"},
    {"area-light", "+ soft shadows: a point on each area light per sample"},
    {"dof", "+ depth of field: a point on the thin lens per sample"},
    {"motion", "+ motion blur: a time in the exposure per sample"},
    {"glossy", "+ glossy reflection of rough materials (the full renderer)"},
};

const rtl_switch_info rtl_bugs[RTL_BUG_KINDS] = {
    {"unnormalized-u", "camera u = up x w left unnormalised: a stretched image when up is not perpendicular to the gaze"},
    {"no-normal-flip", "normals not flipped for rays inside a dielectric: wrong refraction, dark glass"},
    {"cross-mesh-normals", "vertex normals averaged over every mesh sharing the vertex, not per mesh as the references"},
    {"no-shadow-epsilon", "shadow rays start on the surface: shadow acne"},
    {"normals-by-m", "normals transformed by M, not by its inverse transpose: wrong shading on scaled objects"},
    {"reversed-transforms", "an object's Transformations applied last first: \"t1 r1\" rotates, then translates"},
    {"ignore-reset", "_resetTransform ignored: a MeshInstance always applies its base's transform first"},
    {"time-per-ray", "every spawned ray draws a new time: a moving object's shadows and reflections smear apart from it"},
    {"correlated-samples", "one random stream for pixel, lens and light: the strata line up into patterns"},
    {"area-light-no-cosine", "the area light's cosine left out: too bright at grazing angles, light behind it too"},
};
