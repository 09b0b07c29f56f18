#include "sample/strata.h"

#include <stdlib.h>


_Static_assert(RTL_STRATA_SETS == 64, "rtl_strata_permute's hash keeps the top 6 bits");

rtl_strata *rtl_strata_new(int isa)
{
    rtl_strata *st = calloc(1, sizeof *st);
    if (st)
        st->isa = isa;
    return st;
}

void rtl_strata_free(rtl_strata *st)
{
    if (!st)
        return;
    for (int k = 0; k < RTL_STRATA_SETS; k++)
        for (int w = 0; w < RTL_STRATA_WAYS; w++)
            free(st->e[k][w].perm);
    free(st);
}

const uint32_t *rtl_strata_fill(rtl_strata *st, uint32_t set, uint32_t key, uint32_t n)
{
    rtl_strata_entry *e = &st->e[set][st->victim[set]++ % RTL_STRATA_WAYS];
    uint32_t cap = (n + 15u) & ~15u; /* rtl_permute_fill writes whole vectors */
    if (e->cap < cap) {
        uint32_t *perm = realloc(e->perm, cap * sizeof *perm);
        if (!perm) {
            e->n = 0; /* matches no n of a table (n >= RTL_STRATA_MIN_N) */
            return NULL;
        }
        e->perm = perm, e->cap = cap;
    }
    rtl_permute_fill(st->isa, n, key, e->perm);
    e->key = key, e->n = n;
    return e->perm;
}
