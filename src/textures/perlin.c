/* Perlin noise (_type perlin) as the course defines it, after Perlin's
 * "Improving noise" (SIGGRAPH 2002), which its slides follow:
 *  - gradients: the sixteen g below, the midpoints of a cube's edges
 *    with four repeated;
 *  - lattice hashing: phi(i) = P[i mod 16], the gradient at lattice point
 *    (i, j, k) is g[phi(i + phi(j + phi(k)))], P a permutation of 0..15
 *    (the slides leave it to the student; ours is fixed below, so images
 *    are the same on every machine);
 *  - weight f(t) = 1 - 10|t|^3 + 15|t|^4 - 6|t|^5 for |t| < 1 (0 beyond),
 *    the quintic whose first and second derivatives vanish at 0 and 1;
 *  - noise(p) = sum over the 8 corners c of p's cell of
 *    (g_c . (p - c)) f(p.x - c.x) f(p.y - c.y) f(p.z - c.z);
 *  - NoiseScale s: noise(s p), p in the object's own space;
 *  - NumOctaves N: the turbulence sum n(p) = sum_{k<N} 2^-k noise(2^k p);
 *  - NoiseConversion: absval |n|, linear (n + 1) / 2, each clamped to
 *    [0, 1] (the sum of octaves can leave [-1, 1]).
 * The colour is that value in every channel; the height for bump_normal
 * is the same value, its gradient analytic (the derivative of f is
 * -30 t |t| (1 - |t|)^2). */
#include <math.h>
#include <string.h>

#include "parse/json_read.h"
#include "textures/texture.h"

static const signed char G[16][3] = {{1, 1, 0},  {-1, 1, 0}, {1, -1, 0}, {-1, -1, 0}, {1, 0, 1},  {-1, 0, 1},
                                     {1, 0, -1}, {-1, 0, -1}, {0, 1, 1},  {0, -1, 1}, {0, 1, -1}, {0, -1, -1},
                                     {1, 1, 0},  {-1, 1, 0}, {0, -1, 1}, {0, -1, -1}};
static const unsigned char P[16] = {14, 2, 9, 0, 11, 6, 15, 4, 1, 13, 7, 3, 10, 8, 12, 5};

/* P[i mod 16] for any i, negative too (two's complement: i & 15). */
static int phi(long i) { return P[i & 15]; }

static double weight(double t)
{
    double a = fabs(t);
    return a < 1.0 ? 1.0 - a * a * a * (10.0 - a * (15.0 - 6.0 * a)) : 0.0;
}

static double weight_slope(double t)
{
    double a = fabs(t);
    return a < 1.0 ? -30.0 * t * a * (1.0 - a) * (1.0 - a) : 0.0;
}

/* noise(p) and, when grad is not NULL, its gradient. A corner's offset on
 * an axis is one of two (bit 0 or 1 of the corner on it), so each axis's
 * two offsets, weights and slopes are made once rather than at each of the
 * eight corners (the same operations on the same values: the same sums to
 * the bit), and the lattice hash is shared the same way. */
static double noise(const double p[3], double grad[3])
{
    double d[3][2], w[3][2], s[3][2], value = 0.0;
    long at[3];
    for (int a = 0; a < 3; a++) {
        at[a] = rtl_floor_long(p[a]);
        for (int b = 0; b < 2; b++) {
            d[a][b] = p[a] - (double)(at[a] + b);
            w[a][b] = weight(d[a][b]);
            s[a][b] = grad ? weight_slope(d[a][b]) : 0.0;
        }
    }
    if (grad)
        grad[0] = grad[1] = grad[2] = 0.0;
    int hk[2] = {phi(at[2]), phi(at[2] + 1)};
    for (int c = 0; c < 8; c++) {
        const int x = c & 1, y = c >> 1 & 1, z = c >> 2;
        const signed char *g = G[phi(at[0] + x + phi(at[1] + y + hk[z]))];
        const double dx = d[0][x], dy = d[1][y], dz = d[2][z], wx = w[0][x], wy = w[1][y], wz = w[2][z];
        double dot = g[0] * dx + g[1] * dy + g[2] * dz, wall = wx * wy * wz;
        value += dot * wall;
        if (!grad)
            continue;
        grad[0] += g[0] * wall + dot * s[0][x] * wy * wz;
        grad[1] += g[1] * wall + dot * wx * s[1][y] * wz;
        grad[2] += g[2] * wall + dot * wx * wy * s[2][z];
    }
    return value;
}

/* The turbulence sum at the scaled point and, if asked, its gradient
 * with respect to the unscaled one. */
static double octaves(const rtl_texture *t, rtl_vec3 p, double grad[3])
{
    double q[3] = {(double)p.x * t->noise_scale, (double)p.y * t->noise_scale, (double)p.z * t->noise_scale};
    double sum = 0.0, amp = 1.0, g[3];
    if (grad)
        grad[0] = grad[1] = grad[2] = 0.0;
    for (int k = 0; k < t->octaves; k++, amp *= 0.5) {
        double at[3] = {q[0] / amp, q[1] / amp, q[2] / amp};
        sum += amp * noise(at, grad ? g : NULL);
        for (int a = 0; grad && a < 3; a++)
            grad[a] += g[a] * t->noise_scale; /* 2^-k x 2^k x s */
    }
    return sum;
}

static double convert(const rtl_texture *t, double n, double *slope)
{
    double v = t->absval ? fabs(n) : 0.5 * (n + 1.0);
    *slope = t->absval ? (n < 0 ? -1.0 : 1.0) : 0.5;
    if (v < 0.0 || v > 1.0)
        *slope = 0.0;
    return v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v;
}

static rtl_vec3 color(const rtl_texture *t, const rtl_texture_at *at)
{
    double slope;
    rtl_real v = (rtl_real)convert(t, octaves(t, at->p, NULL), &slope);
    return v3(v, v, v);
}

static rtl_height_gradient height(const rtl_texture *t, const rtl_texture_at *at)
{
    double g[3], slope;
    convert(t, octaves(t, at->p, g), &slope);
    rtl_height_gradient h = {1, 0, 0, v3((rtl_real)(slope * g[0]), (rtl_real)(slope * g[1]), (rtl_real)(slope * g[2]))};
    return h;
}

static int parse(rtl_json *p, const cJSON *item, const char *path, rtl_texture *t)
{
    const rtl_real one = RTL_R(1.0);
    rtl_json_path sub;
    const char *conv = rtl_json_string(p, item, path, "NoiseConversion", 0);
    rtl_json_join(sub, path, "NoiseConversion");
    if (conv && strcmp(conv, "absval") && strcmp(conv, "linear"))
        return rtl_json_fail(p, sub, "unknown noise conversion '%s' (valid: absval, linear)", conv);
    t->absval = conv && !strcmp(conv, "absval");
    long long n = 1;
    const cJSON *oct = rtl_json_key(item, "NumOctaves");
    rtl_json_join(sub, path, "NumOctaves");
    if (oct && !rtl_json_get_ints(p, oct, sub, &n, 1, 1, 16))
        return 0;
    t->octaves = (int)n;
    if (!rtl_json_get_float(p, item, path, "NoiseScale", &t->noise_scale, &one))
        return 0;
    rtl_json_join(sub, path, "NoiseScale");
    return t->noise_scale > 0 || rtl_json_fail(p, sub, "must be positive");
}

const rtl_texture_type rtl_texture_perlin = {
    .name = "perlin",
    .description = "the course's Perlin noise at the object-space point: NoiseScale, NumOctaves, NoiseConversion",
    .parse = parse,
    .color = color,
    .height = height,
};

double rtl_perlin_noise(const double p[3], double grad[3]) { return noise(p, grad); }
