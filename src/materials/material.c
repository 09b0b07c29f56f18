/* The BSDF kinds' tables, and a material resolved at a hit. */
#include <string.h>

#include "materials/bsdf.h"

/* The BRDFs (_BRDF), the default first; the specular kinds (_type). */
static const rtl_bsdf_type *const brdfs[] = {&rtl_bsdf_blinn_phong};
static const rtl_bsdf_type *const speculars[] = {&rtl_bsdf_mirror, &rtl_bsdf_conductor, &rtl_bsdf_dielectric};

int rtl_brdf_count(void) { return (int)(sizeof brdfs / sizeof brdfs[0]); }
const rtl_bsdf_type *rtl_brdf_at(int i) { return i >= 0 && i < rtl_brdf_count() ? brdfs[i] : NULL; }
int rtl_specular_count(void) { return (int)(sizeof speculars / sizeof speculars[0]); }
const rtl_bsdf_type *rtl_specular_at(int i) { return i >= 0 && i < rtl_specular_count() ? speculars[i] : NULL; }

const rtl_bsdf_type *rtl_specular_find(const char *name)
{
    for (int i = 0; i < rtl_specular_count(); i++)
        if (!strcmp(speculars[i]->name, name))
            return speculars[i];
    return NULL;
}

void rtl_bsdf_at(const rtl_surface *s, const rtl_bsdf_options *o, rtl_bsdf *b)
{
    const rtl_material *m = s->material;
    /* Below its milestone a specular kind is not there: the material is
     * its BRDF alone. */
    const rtl_bsdf_type *spec = m->specular && o->stage >= m->specular->stage ? m->specular : NULL;
    b->brdf = m->brdf;
    b->specular = spec;
    b->ka = m->ambient, b->kd = m->diffuse, b->ks = m->specular_reflectance, b->mirror = m->mirror;
    b->absorption = m->absorption;
    b->exponent = m->phong_exponent, b->eta = m->refraction_index, b->k = m->absorption_index;
    b->roughness = m->roughness;
    b->local = !(spec && (spec->flags & RTL_BSDF_TRANSMITS) && !s->front);
    b->lobe_ks = o->stage >= RTL_STAGE_SPECULAR &&
                 (b->ks.x != RTL_R(0.0) || b->ks.y != RTL_R(0.0) || b->ks.z != RTL_R(0.0));
    b->glossy = b->roughness > RTL_R(0.0) && o->stage >= RTL_STAGE_GLOSSY;
    b->fast = o->fast;
    b->bugs = o->bugs;
    /* Textures will resolve kd, ks and the normal here (homework 4). */
}

rtl_vec3 rtl_glossy_dir(const rtl_bsdf *b, rtl_vec3 r, rtl_real u1, rtl_real u2)
{
    if (!b->glossy)
        return r;
    rtl_vec3 u, v;
    v3_basis(v3_normalize(r), &u, &v);
    rtl_real rough = b->roughness;
    return v3_normalize(v3_madd(v3_madd(r, u, rough * (u1 - RTL_R(0.5))), v, rough * (u2 - RTL_R(0.5))));
}

rtl_vec3 rtl_bsdf_no_eval(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi, rtl_real cos_i)
{
    (void)b, (void)s, (void)wi, (void)cos_i;
    return v3(0, 0, 0);
}

rtl_real rtl_bsdf_no_pdf(const rtl_bsdf *b, const rtl_surface *s, rtl_vec3 wi)
{
    (void)b, (void)s, (void)wi;
    return RTL_R(0.0);
}
