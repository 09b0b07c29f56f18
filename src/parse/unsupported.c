#include "parse/unsupported.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The value as one number; 0 when it is not exactly one. */
static int one_number(const cJSON *v, double *out)
{
    if (cJSON_IsNumber(v))
        return *out = v->valuedouble, 1;
    if (!cJSON_IsString(v))
        return 0;
    char *end;
    *out = strtod(v->valuestring, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    return end != v->valuestring && !*end;
}

static int is_number(const cJSON *v, double x)
{
    double d;
    return one_number(v, &d) && d == x;
}

/* A string of numbers that are all zero ("0 0 0"). */
static int all_zero(const cJSON *v)
{
    if (cJSON_IsNumber(v))
        return v->valuedouble == 0.0;
    if (!cJSON_IsString(v))
        return 0;
    const char *s = v->valuestring;
    for (;;) {
        char *end;
        double d = strtod(s, &end);
        if (end == s)
            break;
        if (d != 0.0)
            return 0;
        s = end;
    }
    while (*s == ' ' || *s == '\t' || *s == '\n')
        s++;
    return !*s;
}

static int is_text(const cJSON *v, const char *text) { return cJSON_IsString(v) && !strcmp(v->valuestring, text); }

static int blank(const cJSON *v)
{
    if (!cJSON_IsString(v))
        return 0;
    for (const char *s = v->valuestring; *s; s++)
        if (*s != ' ' && *s != '\t' && *s != '\n')
            return 0;
    return 1;
}

static int harmless_always(const cJSON *v, const cJSON *parent) { return (void)v, (void)parent, 1; }
static int harmless_one(const cJSON *v, const cJSON *parent) { return (void)parent, is_number(v, 1.0); }
static int harmless_zero(const cJSON *v, const cJSON *parent) { return (void)parent, all_zero(v); }
static int harmless_blank(const cJSON *v, const cJSON *parent) { return (void)parent, blank(v); }
static int harmless_right(const cJSON *v, const cJSON *parent) { return (void)parent, is_text(v, "right"); }
static int harmless_false(const cJSON *v, const cJSON *parent) { return (void)parent, is_text(v, "false"); }
/* A focus distance without an aperture focuses nothing. */
static int harmless_focus(const cJSON *v, const cJSON *parent)
{
    (void)v;
    const cJSON *aperture = cJSON_GetObjectItemCaseSensitive(parent, "ApertureSize");
    return !aperture || cJSON_IsNull(aperture) || all_zero(aperture);
}

typedef struct rule {
    const char *element, *key; /* element "*": any object kind */
    const char *what;
    int (*harmless)(const cJSON *value, const cJSON *parent); /* NULL: never */
} rule;

/* Keys of the format that rtlab does not render; the rest of the format is
 * read by scene_json.c and transforms.c. */
static const rule rules[] = {
    {"Scene", "TexCoordData", "texture coordinates", harmless_always}, /* nothing reads them without Textures */
    {"Scene", "Textures", "textures", NULL},
    {"Scene", "BRDFs", "BRDF models", NULL},
    {"Camera", "NumSamples", "samples per pixel (rtlab traces one ray through each pixel's centre)", harmless_one},
    {"Camera", "ApertureSize", "depth of field", harmless_zero},
    {"Camera", "FocusDistance", "depth of field", harmless_focus},
    {"Camera", "Tonemap", "tone mapping (rtlab writes radiance clamped to 0..255)", NULL},
    {"Camera", "Handedness", "a left-handed camera", harmless_right},
    {"Lights", "AreaLight", "area lights", NULL},
    {"Lights", "DirectionalLight", "directional lights", NULL},
    {"Lights", "SpotLight", "spot lights", NULL},
    {"Lights", "SphericalDirectionalLight", "environment lights", NULL},
    {"Material", "Roughness", "glossy reflection", harmless_zero},
    {"Material", "_degamma", "degamma of colours", harmless_false},
    {"Material", "BRDF", "BRDF models", NULL},
    {"Objects", "LightMesh", "emissive meshes", NULL},
    {"Objects", "LightSphere", "emissive spheres", NULL},
    {"Faces", "_vertexOffset", "vertex index offsets", harmless_zero},
    {"Faces", "_textureOffset", "texture coordinates", harmless_always},
    {"*", "Textures", "textures", harmless_blank},
    {"*", "MotionBlur", "motion blur", harmless_zero},
};

static int is_object_kind(const char *element)
{
    static const char *const kinds[] = {"Mesh", "Triangle", "Sphere", "Plane", "MeshInstance", NULL};
    for (const char *const *k = kinds; *k; k++)
        if (!strcmp(element, *k))
            return 1;
    return 0;
}

int rtl_unsupported_why(const char *element, const char *key, const cJSON *value, const cJSON *parent, char *why,
                        size_t n)
{
    for (size_t i = 0; i < sizeof rules / sizeof rules[0]; i++) {
        const rule *r = &rules[i];
        int applies = !strcmp(r->element, element) || (!strcmp(r->element, "*") && is_object_kind(element));
        if (!applies || strcmp(r->key, key))
            continue;
        if (r->harmless && r->harmless(value, parent))
            return 0;
        char val[40] = "";
        const char *text = cJSON_IsString(value) ? value->valuestring : NULL;
        if (cJSON_IsNumber(value))
            snprintf(val, sizeof val, " %g", value->valuedouble);
        else if (text && strlen(text) < 24)
            snprintf(val, sizeof val, " \"%s\"", text);
        snprintf(why, n, "not supported: %s (%s%s)", r->what, key, val);
        return 1;
    }
    snprintf(why, n, "unknown key, not supported");
    return 1;
}
