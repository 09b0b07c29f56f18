/* The per-thread error record behind rtl_get_error(). Library code calls
 * rtl_fail() where a failure starts and passes the status up. */
#ifndef RTL_ERROR_H
#define RTL_ERROR_H

#include "rtlab.h"

/* Records code and a printf-formatted message; returns code so that
 * `return rtl_fail(...)` reads naturally. */
rtl_error rtl_fail(rtl_error code, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Clears the record at the start of each public call that can fail. */
void rtl_error_clear(void);

#endif
