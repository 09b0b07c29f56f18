/* Scene.Objects of the course format (see objects.c). */
#ifndef RTL_OBJECTS_H
#define RTL_OBJECTS_H

#include "parse/json_read.h"

/* Reads scene's Objects into p->s; material_ids[i] is the _id item of
 * material i, which objects' Material keys name. */
int rtl_parse_objects(rtl_json *p, const cJSON *scene, const cJSON **material_ids);

#endif
