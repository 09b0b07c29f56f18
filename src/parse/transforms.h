/* Scene.Transformations (Translation "tx ty tz", Scaling "sx sy sz",
 * Rotation "angle ax ay az" in degrees about an axis through the origin,
 * Composite: 16 numbers, a row-major 4x4; each one object or an array,
 * each with an _id) and the "Transformations" lists that name them
 * ("t1 r2 s1 c1": a letter and an _id, the first named applied first). */
#ifndef RTL_TRANSFORMS_H
#define RTL_TRANSFORMS_H

#include "parse/json_read.h"

/* Reads Scene.Transformations into s->transforms. The ids stay in p. */
int rtl_parse_transformations(rtl_json *p, const cJSON *scene);

/* obj's "Transformations" list, appended to s->xf_list; absent: none. */
int rtl_parse_transform_list(rtl_json *p, const cJSON *obj, const char *path, uint32_t *first, uint32_t *count);

/* obj's list composed into one matrix (for cameras and lights, which are
 * moved once at load); identity when absent. */
int rtl_parse_transform_matrix(rtl_json *p, const cJSON *obj, const char *path, rtl_mat4 *m);

/* Fails unless m can be used: invertible and finite as rtl_real, both ways. */
int rtl_check_transform(const rtl_json *p, const char *path, const rtl_mat4 *m);

void rtl_parse_transforms_free(rtl_json *p);

#endif
