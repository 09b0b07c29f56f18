/* The binned SAH's binning pass, included by bvh.c once per instruction
 * set, with
 *   BINS(name)   this set's name for a function (name_sse, name_avx2)
 *   BINS_AVX     1: a bin's (-lo, hi) grown by one 256-bit maximum (AVX);
 *                0: two 128-bit ones
 * and bvh.c's ref, binning, bin_box, bins, f4_neg and set thresholds.
 * Both give the same bins. No include guard: it is meant to be included
 * more than once. */

static inline void BINS(bin_grow)(bin_box *b, rtl_f4 nlo, rtl_f4 hi)
{
#if BINS_AVX
    _mm256_store_ps(b->nlo, _mm256_max_ps(_mm256_load_ps(b->nlo), _mm256_set_m128(hi, nlo)));
#else
    f4_store(b->nlo, f4_max(f4_load(b->nlo), nlo));
    f4_store(b->hi, f4_max(f4_load(b->hi), hi));
#endif
}

/* One ref into the bins of axes [a0, a0 + na). */
static inline void BINS(bin_ref)(bins *out, int a0, int na, rtl_f4 lo, rtl_f4 scale, int32_t last, const ref *rf)
{
    rtl_f4 rlo = f4_load(rf->lo), rhi = f4_load(rf->hi), nlo = f4_neg(rlo);
    int32_t k[4];
    f4_bins(f4_mul(f4_sub(f4_add(rlo, rhi), lo), scale), last, k);
    for (int a = a0; a < a0 + na; a++) {
        BINS(bin_grow)(&out->box[a][k[a]], nlo, rhi);
        out->count[a][k[a]]++;
    }
}

/* The refs [rf, end) into nsets sets of bins in turn, then the sets summed
 * into the first; inlined so that nsets and na are constants. */
static inline __attribute__((always_inline)) void BINS(bin_refs)(bins *sets, int nsets, int a0, int na, rtl_f4 lo,
                                                                 rtl_f4 scale, int32_t last, const ref *rf,
                                                                 const ref *end)
{
    const bin_box empty = {{-INFINITY, -INFINITY, -INFINITY, -INFINITY}, {-INFINITY, -INFINITY, -INFINITY, -INFINITY}};
    for (int s = 0; s < nsets; s++)
        for (int a = a0; a < a0 + na; a++)
            for (int i = 0; i <= last; i++)
                sets[s].box[a][i] = empty, sets[s].count[a][i] = 0;
    for (; rf + nsets <= end; rf += nsets)
        for (int s = 0; s < nsets; s++)
            BINS(bin_ref)(&sets[s], a0, na, lo, scale, last, rf + s);
    for (int s = 0; rf < end; rf++, s++)
        BINS(bin_ref)(&sets[s], a0, na, lo, scale, last, rf);
    for (int s = 1; s < nsets; s++)
        for (int a = a0; a < a0 + na; a++)
            for (int i = 0; i <= last; i++) {
                BINS(bin_grow)(&sets[0].box[a][i], f4_load(sets[s].box[a][i].nlo), f4_load(sets[s].box[a][i].hi));
                sets[0].count[a][i] += sets[s].count[a][i];
            }
}

/* Every ref of r into the bins of axes [a0, a1) (one axis or all three):
 * the same arithmetic as bin_on, four lanes at once. Neighbouring refs are
 * neighbours in space and mostly fall in one bin, where each update would
 * wait on the store of the one before: in bigger nodes consecutive refs go
 * to different sets of bins, summed at the end (min, max and counts, so
 * the same bins). */
static void BINS(fill_bins)(const ref *refs, const range *r, const binning *bn, int a0, int a1, bins out[4])
{
    const rtl_f4 lo = f4_load(bn->lo), scale = f4_load(bn->scale);
    const int32_t last = bn->nbins - 1;
    const ref *rf = refs + r->first, *end = rf + r->count;
    int sets = r->count > FOUR_SETS_FROM ? 4 : r->count > TWO_SETS_FROM ? 2 : 1;
    if (a1 - a0 == 3) {
        if (sets == 4)
            BINS(bin_refs)(out, 4, 0, 3, lo, scale, last, rf, end);
        else if (sets == 2)
            BINS(bin_refs)(out, 2, 0, 3, lo, scale, last, rf, end);
        else
            BINS(bin_refs)(out, 1, 0, 3, lo, scale, last, rf, end);
    } else {
        if (sets == 4)
            BINS(bin_refs)(out, 4, a0, 1, lo, scale, last, rf, end);
        else if (sets == 2)
            BINS(bin_refs)(out, 2, a0, 1, lo, scale, last, rf, end);
        else
            BINS(bin_refs)(out, 1, a0, 1, lo, scale, last, rf, end);
    }
}
