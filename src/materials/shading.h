/* Shading entry points, one per material kind (one file each here). */
#ifndef RTL_SHADING_H
#define RTL_SHADING_H

#include "render/trace.h"

/* Ambient plus, per point light that the surface sees, Blinn-Phong diffuse
 * and specular; what every kind adds its own term to. */
rtl_vec3 rtl_shade_blinn_phong(const rtl_tracer *tr, const rtl_surface *s);

rtl_vec3 rtl_shade_mirror(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium);
rtl_vec3 rtl_shade_conductor(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium);
rtl_vec3 rtl_shade_dielectric(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium);

/* The reflection ray of a reflecting material: the mirror direction of
 * wo about n, perturbed for a rough material (from the glossy stage on)
 * as the course defines it: normalize(r + roughness * ((xi1 - 1/2) u +
 * (xi2 - 1/2) v)), with u, v perpendicular to r and (xi1, xi2) this
 * sample's glossy point of the bounce; a perturbed one starts on the
 * front (rtl_spawn_ray_side). */
rtl_ray rtl_reflection_ray(const rtl_tracer *tr, const rtl_surface *s);

/* The refraction ray of a dielectric along its Snell direction t,
 * perturbed by the material's Roughness as the reflection ray is (the
 * same formula about t, the same sample point: one perturbation of the
 * surface a sample, as a microfacet would give both lobes), starting
 * inside (the course's references blur what is seen through rough glass:
 * issue 31, a hidden HW3 scene of roughness-0.1 plates). */
rtl_ray rtl_refraction_ray(const rtl_tracer *tr, const rtl_surface *s, rtl_vec3 t);

/* Dispatches on s->material->kind. */
rtl_vec3 rtl_shade(const rtl_tracer *tr, const rtl_surface *s, int depth, rtl_medium medium);

/* Fresnel reflectance for unpolarised light, cos_i > 0 the cosine of the
 * angle of incidence. Dielectric: eta_i to eta_t, 1 under total internal
 * reflection. Conductor: complex index n + ik seen from air. */
rtl_real rtl_fresnel_dielectric(rtl_real cos_i, rtl_real eta_i, rtl_real eta_t);
rtl_real rtl_fresnel_conductor(rtl_real cos_i, rtl_real n, rtl_real k);

/* Snell's law: the unit direction refracted from unit wo (pointing away
 * from the surface, on n's side) with eta_ratio = eta_i / eta_t. Returns 0
 * under total internal reflection. */
int rtl_refract(rtl_vec3 wo, rtl_vec3 n, rtl_real eta_ratio, rtl_vec3 *dir);

#endif
