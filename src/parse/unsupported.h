/* What rtlab does with a key it does not read: the course format's later
 * homeworks (area and directional lights, textures, depth of field, ...),
 * and keys it does not know at all (a misspelt "Materail"). Either the
 * value cannot change the image (NumSamples 1, ApertureSize 0), and the key
 * is accepted; or the scene is not rendered as it says, and the key is
 * unsupported. */
#ifndef RTL_UNSUPPORTED_H
#define RTL_UNSUPPORTED_H

#include <cjson/cJSON.h>
#include <stddef.h>

/* 0 when key of an `element` object (its value, and parent the object that
 * holds it) is harmless; else 1, with why filled ("not supported: depth of
 * field (ApertureSize 0.5)", or "unknown key, not supported"). */
int rtl_unsupported_why(const char *element, const char *key, const cJSON *value, const cJSON *parent, char *why,
                        size_t n);

#endif
