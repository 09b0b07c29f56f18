#include "math/mat4.h"

#include <math.h>
#include <string.h>

rtl_mat4 rtl_mat4_identity(void)
{
    rtl_mat4 r;
    memset(&r, 0, sizeof r);
    for (int i = 0; i < 4; i++)
        r.m[i][i] = 1.0;
    return r;
}

rtl_mat4 rtl_mat4_mul(const rtl_mat4 *a, const rtl_mat4 *b)
{
    rtl_mat4 r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) {
            double s = 0.0;
            for (int k = 0; k < 4; k++)
                s += a->m[i][k] * b->m[k][j];
            r.m[i][j] = s;
        }
    return r;
}

rtl_mat4 rtl_mat4_translate(double x, double y, double z)
{
    rtl_mat4 r = rtl_mat4_identity();
    r.m[0][3] = x, r.m[1][3] = y, r.m[2][3] = z;
    return r;
}

rtl_mat4 rtl_mat4_scale(double x, double y, double z)
{
    rtl_mat4 r = rtl_mat4_identity();
    r.m[0][0] = x, r.m[1][1] = y, r.m[2][2] = z;
    return r;
}

/* Rodrigues' formula. Multiples of 90 degrees get exact sines and cosines,
 * so that a quarter turn maps axis-aligned geometry onto axis-aligned
 * geometry without a 6e-17 tilt. */
rtl_mat4 rtl_mat4_rotate(double deg, double ax, double ay, double az)
{
    double len = sqrt(ax * ax + ay * ay + az * az);
    double x = ax / len, y = ay / len, z = az / len;
    double q = deg / 90.0, c, s;
    if (q == floor(q)) {
        static const double cos_q[4] = {1, 0, -1, 0}, sin_q[4] = {0, 1, 0, -1};
        int k = (int)fmod(fmod(q, 4.0) + 4.0, 4.0);
        c = cos_q[k], s = sin_q[k];
    } else {
        double rad = deg * M_PI / 180.0;
        c = cos(rad), s = sin(rad);
    }
    double t = 1.0 - c;
    rtl_mat4 r = rtl_mat4_identity();
    r.m[0][0] = t * x * x + c, r.m[0][1] = t * x * y - s * z, r.m[0][2] = t * x * z + s * y;
    r.m[1][0] = t * x * y + s * z, r.m[1][1] = t * y * y + c, r.m[1][2] = t * y * z - s * x;
    r.m[2][0] = t * x * z - s * y, r.m[2][1] = t * y * z + s * x, r.m[2][2] = t * z * z + c;
    return r;
}

rtl_mat4 rtl_mat4_transpose(const rtl_mat4 *a)
{
    rtl_mat4 r;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            r.m[i][j] = a->m[j][i];
    return r;
}

double rtl_mat4_det3(const rtl_mat4 *a)
{
    const double(*m)[4] = a->m;
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
}

int rtl_mat4_invert(const rtl_mat4 *a, rtl_mat4 *inv)
{
    const double(*m)[4] = a->m;
    double det = rtl_mat4_det3(a);
    if (!rtl_mat4_is_affine(a) || det == 0.0 || !isfinite(det))
        return 0;
    rtl_mat4 r = rtl_mat4_identity();
    /* The linear part by cofactors, then the translation: -L^-1 t. */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            int i1 = (j + 1) % 3, i2 = (j + 2) % 3, j1 = (i + 1) % 3, j2 = (i + 2) % 3;
            r.m[i][j] = (m[i1][j1] * m[i2][j2] - m[i1][j2] * m[i2][j1]) / det;
        }
    for (int i = 0; i < 3; i++)
        r.m[i][3] = -(r.m[i][0] * m[0][3] + r.m[i][1] * m[1][3] + r.m[i][2] * m[2][3]);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            if (!isfinite(r.m[i][j]))
                return 0;
    *inv = r;
    return 1;
}

int rtl_mat4_is_affine(const rtl_mat4 *a)
{
    return a->m[3][0] == 0.0 && a->m[3][1] == 0.0 && a->m[3][2] == 0.0 && a->m[3][3] == 1.0;
}

int rtl_mat4_is_identity(const rtl_mat4 *a)
{
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (a->m[i][j] != (i == j ? 1.0 : 0.0))
                return 0;
    return 1;
}

double rtl_mat4_similarity_scale(const rtl_mat4 *a)
{
    /* Columns of equal length and pairwise orthogonal, to a tolerance far
     * above double rounding and far below anything a scene would mean. */
    double col[3][3], len2[3];
    for (int j = 0; j < 3; j++) {
        for (int i = 0; i < 3; i++)
            col[j][i] = a->m[i][j];
        len2[j] = col[j][0] * col[j][0] + col[j][1] * col[j][1] + col[j][2] * col[j][2];
    }
    double s2 = len2[0], tol = 1e-12 * s2;
    if (!(s2 > 0.0) || fabs(len2[1] - s2) > tol || fabs(len2[2] - s2) > tol)
        return 0.0;
    for (int j = 0; j < 3; j++) {
        const double *u = col[j], *v = col[(j + 1) % 3];
        if (fabs(u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) > tol)
            return 0.0;
    }
    return sqrt(s2);
}

double rtl_mat4_norm3(const rtl_mat4 *a)
{
    double most = 0.0;
    for (int i = 0; i < 3; i++) {
        double row = fabs(a->m[i][0]) + fabs(a->m[i][1]) + fabs(a->m[i][2]);
        most = row > most ? row : most;
    }
    return most;
}

rtl_vec3 rtl_mat4_dir(const rtl_mat4 *a, rtl_vec3 d)
{
    const double(*m)[4] = a->m;
    return v3((rtl_real)(m[0][0] * d.x + m[0][1] * d.y + m[0][2] * d.z),
              (rtl_real)(m[1][0] * d.x + m[1][1] * d.y + m[1][2] * d.z),
              (rtl_real)(m[2][0] * d.x + m[2][1] * d.y + m[2][2] * d.z));
}

rtl_vec3 rtl_mat4_point(const rtl_mat4 *a, rtl_vec3 p)
{
    const double(*m)[4] = a->m;
    return v3((rtl_real)(m[0][0] * p.x + m[0][1] * p.y + m[0][2] * p.z + m[0][3]),
              (rtl_real)(m[1][0] * p.x + m[1][1] * p.y + m[1][2] * p.z + m[1][3]),
              (rtl_real)(m[2][0] * p.x + m[2][1] * p.y + m[2][2] * p.z + m[2][3]));
}

rtl_affine rtl_affine_from(const rtl_mat4 *a)
{
    rtl_affine r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 4; j++)
            r.m[i][j] = (rtl_real)a->m[i][j];
    return r;
}
