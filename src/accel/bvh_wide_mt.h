/* Moller-Trumbore on a vector of lanes, each a triangle against one ray
 * or a ray against one triangle: the lanes that rtl_tri_intersect() would
 * accept with tmax, and their t, u, v. The scalar test's operations in the
 * scalar test's order (a dot product is (x + y) + z; the build contracts
 * nothing into FMA), so each lane rounds as the scalar test does, and its
 * comparisons as written there (a NaN u or v passes them, a NaN t fails).
 *
 * The body of bvh_wide_kernel.h's packet_mt (one packet, 4 lanes),
 * packet2_mt (two packets, 8 lanes) and rays_mt (one triangle against 8
 * rays with AVX2, 16 with AVX-512; bvh_wide_packets.h), included once for
 * each with
 *   MT_NAME        the function's name
 *   MT_VEC         the float vector (__m128, __m256, __m512)
 *   MT_MASK        the mask of the comparisons
 *   MT_PARAMS      the parameters before tmin, which MT_RAY and MT_TRI read
 *   MT_RAY(c)      the lanes of the ray's component c (d.x, ..., o.z)
 *   MT_TRI(f)      the lanes of the triangles' field f (v0[0], ..., e2[2])
 *   MT_SPLAT(x)    x in every lane
 *   MT_TMAX_T, MT_TMAX(x)   tmax's type (a float, or a vector of a bound a
 *                  lane) and its lanes
 *   MT_LT, MT_GT, MT_NE (a, b)   the comparisons, ordered but for MT_NE
 *   MT_AND, MT_OR, MT_ANDNOT (a, b)   on their masks (ANDNOT: ~a & b)
 *   MT_SIGNS(m)    the lanes of mask m as bits
 *   MT_STORE(p, v) v's lanes to p, unaligned
 * and undefines them. The arithmetic is the vector extension's operators;
 * the masks of 4 and 8 lanes are the intrinsics' float vectors, because the
 * extension's integer masks went through AVX-512 mask registers and cost
 * 4 % of shadow rays' speed (bunny and the 1M sphere, one thread); those of
 * 16 are AVX-512's mask registers.
 * No include guard: it is meant to be included more than once. */

static inline unsigned MT_NAME(MT_PARAMS, float tmin, MT_TMAX_T tmax, float eps, int cull,
                               float *t_out, float *u_out, float *v_out)
{
    MT_VEC dx = MT_RAY(d.x), dy = MT_RAY(d.y), dz = MT_RAY(d.z);
    MT_VEC e1x = MT_TRI(e1[0]), e1y = MT_TRI(e1[1]), e1z = MT_TRI(e1[2]);
    MT_VEC e2x = MT_TRI(e2[0]), e2y = MT_TRI(e2[1]), e2z = MT_TRI(e2[2]);
    MT_VEC px = dy * e2z - dz * e2y, py = dz * e2x - dx * e2z, pz = dx * e2y - dy * e2x;
    MT_VEC det = e1x * px + e1y * py + e1z * pz, zero = {0};
    MT_MASK ok = MT_NE(det, zero); /* true for a NaN det, as the scalar test's != is */
    if (cull)
        ok = MT_ANDNOT(MT_LT(det, zero), ok);
    if (!MT_SIGNS(ok))
        return 0;
    MT_VEC inv = MT_SPLAT(1.0f) / det;
    MT_VEC sx = MT_RAY(o.x) - MT_TRI(v0[0]), sy = MT_RAY(o.y) - MT_TRI(v0[1]), sz = MT_RAY(o.z) - MT_TRI(v0[2]);
    MT_VEC u = (sx * px + sy * py + sz * pz) * inv;
    MT_VEC lo = MT_SPLAT(-eps), hi = MT_SPLAT(1.0f + eps);
    ok = MT_ANDNOT(MT_OR(MT_LT(u, lo), MT_GT(u, hi)), ok);
    MT_VEC qx = sy * e1z - sz * e1y, qy = sz * e1x - sx * e1z, qz = sx * e1y - sy * e1x;
    MT_VEC v = (dx * qx + dy * qy + dz * qz) * inv;
    ok = MT_ANDNOT(MT_OR(MT_LT(v, lo), MT_GT(u + v, hi)), ok);
    MT_VEC t = (e2x * qx + e2y * qy + e2z * qz) * inv;
    ok = MT_AND(ok, MT_AND(MT_GT(t, MT_SPLAT(tmin)), MT_LT(t, MT_TMAX(tmax))));
    MT_STORE(t_out, t);
    MT_STORE(u_out, u);
    MT_STORE(v_out, v);
    return (unsigned)MT_SIGNS(ok);
}

#undef MT_NAME
#undef MT_VEC
#undef MT_MASK
#undef MT_TMAX_T
#undef MT_TMAX
#undef MT_PARAMS
#undef MT_RAY
#undef MT_TRI
#undef MT_SPLAT
#undef MT_LT
#undef MT_GT
#undef MT_NE
#undef MT_AND
#undef MT_OR
#undef MT_ANDNOT
#undef MT_SIGNS
#undef MT_STORE
