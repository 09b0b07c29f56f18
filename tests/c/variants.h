/* The build options under which the correctness gate checks an
 * accelerator: the base options, and each value of each option that
 * selects different code in it (rtl_accel_type.uses): the levels, and
 * every instruction set of bvh-wide's kernels that this CPU runs. The
 * levels are the builders' two (rtl_accel_build picks one for auto). */
#ifndef RTL_TEST_VARIANTS_H
#define RTL_TEST_VARIANTS_H

#include <stdio.h>

#include "accel/accel.h"
#include "util/cpu.h"

enum { GATE_MAX_VARIANTS = 2 * RTL_ISA_COUNT };

typedef struct gate_variant {
    rtl_build_options opt;
    char label[48]; /* the accelerator's name, and the options that differ */
} gate_variant;

static inline int gate_variants(const rtl_accel_type *t, rtl_build_options base, gate_variant out[GATE_MAX_VARIANTS])
{
    static const char *const level_names[] = {"auto", "1", "2"};
    const rtl_levels levels[] = {RTL_LEVELS_1, RTL_LEVELS_2};
    int n = 0, nlevels = t->uses & RTL_USES_LEVELS ? 2 : 1;
    for (int l = 0; l < nlevels; l++) {
        for (int isa = 0; isa < (t->uses & RTL_USES_SIMD ? RTL_ISA_COUNT : 1); isa++) {
            if (t->uses & RTL_USES_SIMD && !rtl_cpu_has((rtl_isa)isa))
                continue;
            gate_variant *v = &out[n++];
            v->opt = base;
            if (t->uses & RTL_USES_LEVELS)
                v->opt.levels = levels[l];
            if (t->uses & RTL_USES_SIMD)
                v->opt.simd = 1 + isa;
            snprintf(v->label, sizeof v->label, "%s%s%s%s%s", t->name, t->uses & RTL_USES_LEVELS ? " levels " : "",
                     t->uses & RTL_USES_LEVELS ? level_names[v->opt.levels] : "",
                     t->uses & RTL_USES_SIMD ? " " : "", t->uses & RTL_USES_SIMD ? rtl_isa_name((rtl_isa)isa) : "");
        }
    }
    return n;
}

#endif
