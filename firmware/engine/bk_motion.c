/* bk_motion.c - mirroring, duration and validation of a motion (bk_motion.h). */
#include "bk_motion.h"

#include <stddef.h>

int bk_limb_is_rotation(int limb)
{
    return limb == BK_LIMB_LEFT_FOOT_ROT || limb == BK_LIMB_RIGHT_FOOT_ROT;
}

int bk_limb_mirror(int limb)
{
    /* The enum lists each curve left, then right: pairs (0,1), (2,3), (4,5). */
    if (limb < 0 || limb >= BK_NUM_LIMBS)
        return -1;
    return limb ^ 1;
}

static int bk_stand_mirror(int stand)
{
    if (stand == BK_STAND_LEFT)
        return BK_STAND_RIGHT;
    if (stand == BK_STAND_RIGHT)
        return BK_STAND_LEFT;
    return stand;
}

/* Reflection in the x-z plane: positions flip y; an (roll, pitch, yaw) triple flips roll and
 * yaw, because the reflected rotation is S R S with S = diag(1, -1, 1). Negation is exact in
 * floating point, so mirroring twice restores every bit. */
static bk_vec3 bk_mirror_point(int limb, bk_vec3 v)
{
    if (bk_limb_is_rotation(limb))
        return bk_v3(-v.x, v.y, -v.z);
    return bk_v3(v.x, -v.y, v.z);
}

static uint8_t bk_mirror_dynamic_bits(uint8_t bits)
{
    uint8_t out = 0;
    int l;
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        if (bits & (1u << l))
            out = (uint8_t)(out | (1u << bk_limb_mirror(l)));
    /* Bits above the six limbs are invalid; keep them so mirroring stays an involution. */
    return (uint8_t)(out | (bits & (uint8_t)~((1u << BK_NUM_LIMBS) - 1u)));
}

void bk_motion_mirror(bk_motion *out, const bk_motion *in_arg)
{
    int i, l;
    bk_motion copy; /* read from a copy, so out == in works too */
    const bk_motion *in = &copy;
    if (out == NULL || in_arg == NULL)
        return;
    copy = *in_arg;
    *out = copy; /* names, durations, balance gains and unused slots as they are */
    out->kicking_foot = in->kicking_foot == BK_FOOT_LEFT    ? BK_FOOT_RIGHT
                        : in->kicking_foot == BK_FOOT_RIGHT ? BK_FOOT_LEFT
                                                            : in->kicking_foot;
    out->nominal_ball.y = -in->nominal_ball.y;
    for (i = 0; i < BK_MAX_PHASES; ++i) {
        const bk_phase *src = &in->phases[i];
        bk_phase *dst = &out->phases[i];
        dst->stand = bk_stand_mirror(src->stand);
        dst->dynamic_limbs = bk_mirror_dynamic_bits(src->dynamic_limbs);
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            const int m = bk_limb_mirror(l);
            dst->p2[m] = bk_mirror_point(l, src->p2[l]);
            dst->p3[m] = bk_mirror_point(l, src->p3[l]);
        }
    }
}

bk_real bk_motion_duration(const bk_motion *m)
{
    int i;
    bk_real d = BK_R(0.0);
    if (m == NULL || m->num_phases < 1 || m->num_phases > BK_MAX_PHASES)
        return BK_R(0.0);
    for (i = 0; i < m->num_phases; ++i)
        d += m->phases[i].duration_s;
    return d;
}

static int bk_name_ok(const char name[BK_NAME_LEN])
{
    int i;
    for (i = 0; i < BK_NAME_LEN; ++i)
        if (name[i] == '\0')
            return i > 0;
    return 0;
}

static int bk_point_ok(int limb, bk_vec3 v)
{
    const bk_real lim = bk_limb_is_rotation(limb) ? BK_MOTION_MAX_ANGLE_RAD : BK_MOTION_MAX_POS_M;
    return bk_v3_is_sane(v) && bk_fabs(v.x) <= lim && bk_fabs(v.y) <= lim && bk_fabs(v.z) <= lim;
}

int bk_motion_valid(const bk_motion *m)
{
    int i, l;
    if (m == NULL || m->num_phases < 1 || m->num_phases > BK_MAX_PHASES || !bk_name_ok(m->name))
        return 0;
    if (m->kicking_foot != BK_FOOT_LEFT && m->kicking_foot != BK_FOOT_RIGHT)
        return 0;
    if (!bk_point_ok(BK_LIMB_LEFT_FOOT_POS, m->nominal_ball) || !bk_balance_params_valid(&m->balance))
        return 0;
    {
        /* the region block: finite, each extent in [0, 0.1] m, the turn in [0, pi/2] */
        const bk_real r[4] = {m->region_back_m, m->region_forward_m, m->region_inward_m,
                              m->region_outward_m};
        int k;
        for (k = 0; k < 4; ++k)
            if (!bk_is_sane(r[k]) || r[k] < BK_R(0.0) || r[k] > BK_MOTION_MAX_REGION_M)
                return 0;
        if (!bk_is_sane(m->region_max_turn_rad) || m->region_max_turn_rad < BK_R(0.0) ||
            m->region_max_turn_rad > BK_R(1.5708))
            return 0;
        /* per-direction boxes: none, or 2..5 at ascending turns within +-pi/2, extents as above */
        if (m->region_num_boxes != 0 &&
            (m->region_num_boxes < 2 || m->region_num_boxes > BK_MAX_REGION_BOXES))
            return 0;
        for (k = 0; k < m->region_num_boxes; ++k) {
            int e;
            const bk_real t = m->region_box_turn_rad[k];
            if (!bk_is_sane(t) || t < BK_R(-1.5708) || t > BK_R(1.5708) ||
                (k > 0 && !(t > m->region_box_turn_rad[k - 1])))
                return 0;
            for (e = 0; e < 4; ++e)
                if (!bk_is_sane(m->region_box_m[k][e]) || m->region_box_m[k][e] < BK_R(0.0) ||
                    m->region_box_m[k][e] > BK_MOTION_MAX_REGION_M)
                    return 0;
        }
    }
    for (i = 0; i < m->num_phases; ++i) {
        const bk_phase *ph = &m->phases[i];
        if (!bk_name_ok(ph->name) || !(ph->duration_s >= BK_MIN_PHASE_DURATION_S) ||
            !(ph->duration_s <= BK_MAX_PHASE_DURATION_S))
            return 0;
        if (ph->stand != BK_STAND_BOTH && ph->stand != BK_STAND_LEFT && ph->stand != BK_STAND_RIGHT)
            return 0;
        if (ph->dynamic_limbs & (uint8_t)~((1u << BK_NUM_LIMBS) - 1u))
            return 0;
        for (l = 0; l < BK_NUM_LIMBS; ++l) {
            if (bk_limb_is_rotation(l) && (ph->dynamic_limbs & (1u << l)))
                return 0;
            if (!bk_point_ok(l, ph->p2[l]) || !bk_point_ok(l, ph->p3[l]))
                return 0;
        }
    }
    return 1;
}
