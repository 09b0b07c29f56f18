/* The accelerator tables accel.c registers; each is defined in its own file. */
#ifndef RTL_ACCEL_REGISTRY_H
#define RTL_ACCEL_REGISTRY_H

#include "accel/accel.h"

extern const rtl_accel_type rtl_accel_naive;

#endif
