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
    {"smooth", "+ smooth shading of smooth meshes (the full renderer)"},
};

const rtl_switch_info rtl_bugs[RTL_BUG_KINDS] = {
    {"unnormalized-u", "camera u = up x w left unnormalised: a stretched image when up is not perpendicular to the gaze"},
    {"no-normal-flip", "normals not flipped for rays inside a dielectric: wrong refraction, dark glass"},
    {"cross-mesh-normals", "vertex normals averaged over every mesh sharing the vertex, not per mesh as the references"},
    {"no-shadow-epsilon", "shadow rays start on the surface: shadow acne"},
    {"normals-by-m", "normals transformed by M, not by its inverse transpose: wrong shading on scaled objects"},
    {"reversed-transforms", "an object's Transformations applied last first: \"t1 r1\" rotates, then translates"},
    {"ignore-reset", "_resetTransform ignored: a MeshInstance always applies its base's transform first"},
};
