#include "util/error.h"

#include <stdarg.h>
#include <stdio.h>

static _Thread_local rtl_error last_code;
static _Thread_local char last_message[1024];

rtl_error rtl_fail(rtl_error code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(last_message, sizeof last_message, fmt, ap);
    va_end(ap);
    last_code = code;
    return code;
}

void rtl_error_clear(void)
{
    last_code = RTL_ERROR_NONE;
    last_message[0] = '\0';
}

rtl_error rtl_get_error(void) { return last_code; }

const char *rtl_get_error_message(void) { return last_message; }
