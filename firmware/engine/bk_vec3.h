/* bk_vec3.h - 3-vectors and 3x3 rotation matrices on bk_real (header-only, pure). */
#ifndef BK_VEC3_H
#define BK_VEC3_H

#include "bk_real.h"

typedef struct { bk_real x, y, z; } bk_vec3;
/* Row-major 3x3 matrix: m[row][col]. Rotations map child-frame vectors to parent frame. */
typedef struct { bk_real m[3][3]; } bk_mat3;

static inline bk_vec3 bk_v3(bk_real x, bk_real y, bk_real z) { bk_vec3 v = {x, y, z}; return v; }
static inline bk_vec3 bk_v3_add(bk_vec3 a, bk_vec3 b) { return bk_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline bk_vec3 bk_v3_sub(bk_vec3 a, bk_vec3 b) { return bk_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline bk_vec3 bk_v3_scale(bk_vec3 a, bk_real s) { return bk_v3(bk_mul(a.x, s), bk_mul(a.y, s), bk_mul(a.z, s)); }
/* In Q16.16 the dot product and the norm are done in 64 bits with one rounding (bk_real.h):
 * squared lengths of 0.1 m are only 655 LSB, three roundings would cost 0.1 mm in a norm. */
static inline bk_real bk_v3_dot(bk_vec3 a, bk_vec3 b)
{
#if BK_REAL_IS_FIXED
    return bk_fix16_dot3(a.x, a.y, a.z, b.x, b.y, b.z);
#else
    return bk_mul(a.x, b.x) + bk_mul(a.y, b.y) + bk_mul(a.z, b.z);
#endif
}
/* Products rounded as bk_v3_dot rounds them (once, in 64 bits, in Q16.16): a b and a b + c d.
 * For the sums of products whose other terms are known zeros: in float the products with 0
 * are left out (the compiler may not drop x * 0 itself: NaN, inf, -0) and the rest is summed
 * in the same order, so the value is bk_v3_dot's. */
static inline bk_real bk_dot1(bk_real a, bk_real b)
{
#if BK_REAL_IS_FIXED
    return bk_fix16_dot3(a, BK_R(0.0), BK_R(0.0), b, BK_R(0.0), BK_R(0.0));
#else
    return bk_mul(a, b);
#endif
}
static inline bk_real bk_dot2(bk_real a, bk_real b, bk_real c, bk_real d)
{
#if BK_REAL_IS_FIXED
    return bk_fix16_dot3(a, c, BK_R(0.0), b, d, BK_R(0.0));
#else
    return bk_mul(a, b) + bk_mul(c, d);
#endif
}
static inline bk_vec3 bk_v3_cross(bk_vec3 a, bk_vec3 b)
{
    return bk_v3(bk_mul(a.y, b.z) - bk_mul(a.z, b.y), bk_mul(a.z, b.x) - bk_mul(a.x, b.z),
                 bk_mul(a.x, b.y) - bk_mul(a.y, b.x));
}
static inline bk_real bk_v3_norm(bk_vec3 a)
{
#if BK_REAL_IS_FIXED
    return bk_fix16_norm3(a.x, a.y, a.z);
#else
    return bk_sqrt(bk_v3_dot(a, a));
#endif
}
static inline int bk_v3_is_sane(bk_vec3 a) { return bk_is_sane(a.x) && bk_is_sane(a.y) && bk_is_sane(a.z); }

static inline bk_mat3 bk_m3_identity(void)
{
    bk_mat3 r = {{{BK_R(1.0), BK_R(0.0), BK_R(0.0)},
                  {BK_R(0.0), BK_R(1.0), BK_R(0.0)},
                  {BK_R(0.0), BK_R(0.0), BK_R(1.0)}}};
    return r;
}
static inline bk_vec3 bk_m3_mul_v3(const bk_mat3 *a, bk_vec3 v)
{
    return bk_v3(bk_v3_dot(bk_v3(a->m[0][0], a->m[0][1], a->m[0][2]), v),
                 bk_v3_dot(bk_v3(a->m[1][0], a->m[1][1], a->m[1][2]), v),
                 bk_v3_dot(bk_v3(a->m[2][0], a->m[2][1], a->m[2][2]), v));
}
/* a v for v = (x, 0, 0), (0, 0, z), (x, y, 0): bk_m3_mul_v3's numbers without its products
 * with the zero components (bk_v3_dot_*). */
static inline bk_vec3 bk_m3_mul_v3_x(const bk_mat3 *a, bk_real x)
{
    return bk_v3(bk_dot1(a->m[0][0], x), bk_dot1(a->m[1][0], x), bk_dot1(a->m[2][0], x));
}
static inline bk_vec3 bk_m3_mul_v3_z(const bk_mat3 *a, bk_real z)
{
    return bk_v3(bk_dot1(a->m[0][2], z), bk_dot1(a->m[1][2], z), bk_dot1(a->m[2][2], z));
}
static inline bk_vec3 bk_m3_mul_v3_xy(const bk_mat3 *a, bk_real x, bk_real y)
{
    return bk_v3(bk_dot2(a->m[0][0], x, a->m[0][1], y), bk_dot2(a->m[1][0], x, a->m[1][1], y),
                 bk_dot2(a->m[2][0], x, a->m[2][1], y));
}
static inline bk_vec3 bk_m3_tmul_v3(const bk_mat3 *a, bk_vec3 v) /* a^T v */
{
    return bk_v3(bk_v3_dot(bk_v3(a->m[0][0], a->m[1][0], a->m[2][0]), v),
                 bk_v3_dot(bk_v3(a->m[0][1], a->m[1][1], a->m[2][1]), v),
                 bk_v3_dot(bk_v3(a->m[0][2], a->m[1][2], a->m[2][2]), v));
}
static inline bk_mat3 bk_m3_mul(const bk_mat3 *a, const bk_mat3 *b)
{
    bk_mat3 r;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            r.m[i][j] = bk_v3_dot(bk_v3(a->m[i][0], a->m[i][1], a->m[i][2]),
                                  bk_v3(b->m[0][j], b->m[1][j], b->m[2][j]));
    return r;
}
static inline bk_mat3 bk_m3_transpose(const bk_mat3 *a)
{
    bk_mat3 r;
    int i, j;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            r.m[i][j] = a->m[j][i];
    return r;
}
static inline bk_mat3 bk_m3_rot_x(bk_real a)
{
    bk_real c = bk_cos(a), s = bk_sin(a);
    bk_mat3 r = {{{BK_R(1.0), BK_R(0.0), BK_R(0.0)}, {BK_R(0.0), c, -s}, {BK_R(0.0), s, c}}};
    return r;
}
static inline bk_mat3 bk_m3_rot_y(bk_real a)
{
    bk_real c = bk_cos(a), s = bk_sin(a);
    bk_mat3 r = {{{c, BK_R(0.0), s}, {BK_R(0.0), BK_R(1.0), BK_R(0.0)}, {-s, BK_R(0.0), c}}};
    return r;
}
static inline bk_mat3 bk_m3_rot_z(bk_real a)
{
    bk_real c = bk_cos(a), s = bk_sin(a);
    bk_mat3 r = {{{c, -s, BK_R(0.0)}, {s, c, BK_R(0.0)}, {BK_R(0.0), BK_R(0.0), BK_R(1.0)}}};
    return r;
}
/* a * R(angle) for a rotation about one axis, written out: 12 products instead of the 27 of
 * bk_m3_mul (forward kinematics does one per joint). Only two columns of a change. The _cs
 * forms take c = cos(angle), s = sin(angle) (computed once where they are needed twice). */
static inline bk_mat3 bk_m3_mul_rot_x_cs(const bk_mat3 *a, bk_real c, bk_real s)
{
    bk_mat3 r = *a;
    int i;
    for (i = 0; i < 3; ++i) {
        r.m[i][1] = bk_mul(a->m[i][1], c) + bk_mul(a->m[i][2], s);
        r.m[i][2] = bk_mul(a->m[i][2], c) - bk_mul(a->m[i][1], s);
    }
    return r;
}
static inline bk_mat3 bk_m3_mul_rot_y_cs(const bk_mat3 *a, bk_real c, bk_real s)
{
    bk_mat3 r = *a;
    int i;
    for (i = 0; i < 3; ++i) {
        r.m[i][0] = bk_mul(a->m[i][0], c) - bk_mul(a->m[i][2], s);
        r.m[i][2] = bk_mul(a->m[i][0], s) + bk_mul(a->m[i][2], c);
    }
    return r;
}
static inline bk_mat3 bk_m3_mul_rot_z_cs(const bk_mat3 *a, bk_real c, bk_real s)
{
    bk_mat3 r = *a;
    int i;
    for (i = 0; i < 3; ++i) {
        r.m[i][0] = bk_mul(a->m[i][0], c) + bk_mul(a->m[i][1], s);
        r.m[i][1] = bk_mul(a->m[i][1], c) - bk_mul(a->m[i][0], s);
    }
    return r;
}
static inline bk_mat3 bk_m3_mul_rot_x(const bk_mat3 *a, bk_real angle)
{
    return bk_m3_mul_rot_x_cs(a, bk_cos(angle), bk_sin(angle));
}
static inline bk_mat3 bk_m3_mul_rot_y(const bk_mat3 *a, bk_real angle)
{
    return bk_m3_mul_rot_y_cs(a, bk_cos(angle), bk_sin(angle));
}
static inline bk_mat3 bk_m3_mul_rot_z(const bk_mat3 *a, bk_real angle)
{
    return bk_m3_mul_rot_z_cs(a, bk_cos(angle), bk_sin(angle));
}
/* R(angle) v for a rotation about one axis by c = cos(angle), s = sin(angle). */
static inline bk_vec3 bk_rot_x_cs_v3(bk_real c, bk_real s, bk_vec3 v)
{
    return bk_v3(v.x, bk_dot2(c, v.y, -s, v.z), bk_dot2(s, v.y, c, v.z));
}
static inline bk_vec3 bk_rot_y_cs_v3(bk_real c, bk_real s, bk_vec3 v)
{
    return bk_v3(bk_dot2(c, v.x, s, v.z), v.y, bk_dot2(-s, v.x, c, v.z));
}
static inline bk_vec3 bk_rot_z_cs_v3(bk_real c, bk_real s, bk_vec3 v)
{
    return bk_v3(bk_dot2(c, v.x, -s, v.y), bk_dot2(s, v.x, c, v.y), v.z);
}
/* Rz(angle) * a, written out: the third row stays, 12 products instead of 27. */
static inline bk_mat3 bk_m3_rot_z_mul(bk_real angle, const bk_mat3 *a)
{
    bk_real c = bk_cos(angle), s = bk_sin(angle);
    bk_mat3 r = *a;
    int j;
    for (j = 0; j < 3; ++j) {
        r.m[0][j] = bk_dot2(c, a->m[0][j], -s, a->m[1][j]);
        r.m[1][j] = bk_dot2(s, a->m[0][j], c, a->m[1][j]);
    }
    return r;
}
/* Rotation convention for every (roll, pitch, yaw) triple in the engine, the motion files and
 * the wire: R = Rz(yaw) * Ry(pitch) * Rx(roll) (extrinsic x, then y, then z). */
/* Written out (12 products instead of 54): the entries of bk_m3_mul(bk_m3_mul(Rz, Ry), Rx)
 * without its products with 0 and 1, the same sums in the same order (bk_dot1, bk_dot2). */
static inline bk_mat3 bk_m3_from_rpy(bk_vec3 rpy)
{
    const bk_real cx = bk_cos(rpy.x), sx = bk_sin(rpy.x), cy = bk_cos(rpy.y), sy = bk_sin(rpy.y);
    const bk_real cz = bk_cos(rpy.z), sz = bk_sin(rpy.z);
    const bk_real czsy = bk_dot1(cz, sy), szsy = bk_dot1(sz, sy); /* (Rz Ry)[0][2], [1][2] */
    bk_mat3 r;
    r.m[0][0] = bk_dot1(cz, cy);
    r.m[0][1] = bk_dot2(-sz, cx, czsy, sx);
    r.m[0][2] = bk_dot2(-sz, -sx, czsy, cx);
    r.m[1][0] = bk_dot1(sz, cy);
    r.m[1][1] = bk_dot2(cz, cx, szsy, sx);
    r.m[1][2] = bk_dot2(cz, -sx, szsy, cx);
    r.m[2][0] = -sy;
    r.m[2][1] = bk_dot1(cy, sx);
    r.m[2][2] = bk_dot1(cy, cx);
    return r;
}
static inline bk_vec3 bk_m3_to_rpy(const bk_mat3 *r)
{
    bk_real pitch = bk_asin(-r->m[2][0]);
    bk_real roll = bk_atan2(r->m[2][1], r->m[2][2]);
    bk_real yaw = bk_atan2(r->m[1][0], r->m[0][0]);
    return bk_v3(roll, pitch, yaw);
}

#endif /* BK_VEC3_H */
