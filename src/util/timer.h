/* Wall-clock time for the phase timings the CLI and harness report. */
#ifndef RTL_TIMER_H
#define RTL_TIMER_H

#include <time.h>

static inline double rtl_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

#endif
