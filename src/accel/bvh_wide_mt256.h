/* The 256-bit vectors and masks of bvh_wide_mt.h's template, for its
 * instantiations of 8 lanes (packet2_mt, and rays_mt with AVX2): included
 * just before the template, which undefines them with its other macros.
 * No include guard: it is meant to be included more than once. */
#define MT_VEC __m256
#define MT_MASK __m256
#define MT_SPLAT _mm256_set1_ps
#define MT_LT(a, b) _mm256_cmp_ps(a, b, _CMP_LT_OS)
#define MT_GT(a, b) _mm256_cmp_ps(a, b, _CMP_GT_OS)
#define MT_NE(a, b) _mm256_cmp_ps(a, b, _CMP_NEQ_UQ)
#define MT_AND _mm256_and_ps
#define MT_OR _mm256_or_ps
#define MT_ANDNOT _mm256_andnot_ps
#define MT_SIGNS _mm256_movemask_ps
#define MT_STORE _mm256_storeu_ps
