#include "parse/unsupported.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static int harmless_zero(const cJSON *v, const cJSON *parent) { return (void)parent, all_zero(v); }
static int harmless_right(const cJSON *v, const cJSON *parent) { return (void)parent, is_text(v, "right"); }
static int harmless_false(const cJSON *v, const cJSON *parent) { return (void)parent, is_text(v, "false"); }

typedef struct rule {
    const char *element, *key; /* element "*": any object kind */
    const char *what;
    int (*harmless)(const cJSON *value, const cJSON *parent); /* NULL: never */
} rule;

/* Keys of the format that rtlab does not render; the rest of the format is
 * read by scene_json.c and transforms.c. */
static const rule rules[] = {
    {"Camera", "Handedness", "a left-handed camera", harmless_right},
    {"Material", "_degamma", "degamma of colours", harmless_false},
    {"Plane", "MotionBlur", "motion blur of a plane", harmless_zero},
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
