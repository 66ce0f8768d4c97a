/* bk_stand.c - stand pose, eased move to it, stiffness (values and reasons: bk_stand.h). */
#include "bk_stand.h"

#include <stddef.h>
#include <string.h>

const int bk_stand_free_joints[BK_STAND_NUM_FREE] = {BK_J_HEAD_YAW,   BK_J_HEAD_PITCH,
                                                     BK_J_L_WRIST_YAW, BK_J_R_WRIST_YAW,
                                                     BK_J_L_HAND,     BK_J_R_HAND};

void bk_stand_pose(bk_vec3 limbs[BK_NUM_LIMBS])
{
    const bk_real zero = BK_R(0.0);
    limbs[BK_LIMB_LEFT_FOOT_POS] = bk_v3(zero, BK_STAND_SOLE_Y_M, BK_STAND_SOLE_Z_M);
    limbs[BK_LIMB_RIGHT_FOOT_POS] = bk_v3(zero, -BK_STAND_SOLE_Y_M, BK_STAND_SOLE_Z_M);
    limbs[BK_LIMB_LEFT_FOOT_ROT] = bk_v3(zero, zero, zero);
    limbs[BK_LIMB_RIGHT_FOOT_ROT] = bk_v3(zero, zero, zero);
    limbs[BK_LIMB_LEFT_HAND_POS] = bk_v3(BK_STAND_HAND_X_M, BK_STAND_HAND_Y_M, BK_STAND_HAND_Z_M);
    limbs[BK_LIMB_RIGHT_HAND_POS] = bk_v3(BK_STAND_HAND_X_M, -BK_STAND_HAND_Y_M, BK_STAND_HAND_Z_M);
}

void bk_stand_begin(bk_stand *s, const bk_vec3 from[BK_NUM_LIMBS], const bk_real q_from[BK_NUM_JOINTS])
{
    bk_vec3 pose[BK_NUM_LIMBS];
    bk_real longest = BK_R(0.0), t;
    int l, i;
    bk_stand_pose(pose);
    for (l = 0; l < BK_NUM_LIMBS; ++l) {
        s->from[l] = (from != NULL && bk_v3_is_sane(from[l])) ? from[l] : pose[l];
        /* Rotation curves are in rad; at 0.1 m/s per rad they get ~1 rad/s, a gentle turn. */
        longest = bk_max(longest, bk_v3_norm(bk_v3_sub(s->from[l], pose[l])));
    }
    t = bk_div(longest, BK_STAND_SPEED_M_S);
    for (i = 0; i < BK_STAND_NUM_FREE; ++i) {
        bk_real v = q_from != NULL ? q_from[bk_stand_free_joints[i]] : BK_R(0.0);
        s->from_free[i] = bk_is_sane(v) ? v : BK_R(0.0);
        t = bk_max(t, bk_div(bk_fabs(s->from_free[i]), BK_STAND_JOINT_SPEED_RAD_S));
    }
    s->duration_s = bk_clamp(t, BK_STAND_MIN_S, BK_STAND_MAX_S);
    s->t_s = BK_R(0.0);
}

void bk_stand_step(bk_stand *s, bk_real dt_s, bk_vec3 limbs[BK_NUM_LIMBS], bk_real q[BK_NUM_JOINTS])
{
    bk_vec3 pose[BK_NUM_LIMBS];
    bk_real u, e;
    int l, i;
    bk_stand_pose(pose);
    if (bk_is_sane(dt_s) && dt_s > BK_R(0.0))
        s->t_s = bk_min(s->t_s + dt_s, s->duration_s);
    u = s->duration_s > BK_EPS ? bk_clamp(bk_div(s->t_s, s->duration_s), BK_R(0.0), BK_R(1.0)) : BK_R(1.0);
    e = bk_mul(bk_mul(u, u), BK_R(3.0) - bk_mul(BK_R(2.0), u));
    for (l = 0; l < BK_NUM_LIMBS; ++l)
        limbs[l] = bk_v3_add(s->from[l], bk_v3_scale(bk_v3_sub(pose[l], s->from[l]), e));
    for (i = 0; i < BK_STAND_NUM_FREE; ++i)
        q[bk_stand_free_joints[i]] = bk_mul(s->from_free[i], BK_R(1.0) - e);
}

int bk_stand_settled(const bk_stand *s)
{
    return s->t_s >= s->duration_s;
}

/* Head 0.5, hands 0.3, legs (HipYawPitch included) 1.0 running / 0.8 standing, arms and
 * wrists 0.6 / 0.4; as two tables copied whole (issue 25: the per-joint decisions were 200
 * instructions a frame). */
#define BK_STIFF_ROW(leg, arm)                                                               \
    {BK_R(0.5), BK_R(0.5), arm, arm, arm, arm, arm, leg, leg, leg, leg, leg, leg, leg, leg,  \
     leg, leg, leg, arm, arm, arm, arm, arm, BK_R(0.3), BK_R(0.3)}
static const bk_real bk_stand_stiffness_table[2][BK_NUM_JOINTS] = {
    BK_STIFF_ROW(BK_R(0.8), BK_R(0.4)), /* standing */
    BK_STIFF_ROW(BK_R(1.0), BK_R(0.6)), /* running */
};

void bk_stand_stiffness(int running, bk_real stiffness[BK_NUM_JOINTS])
{
    memcpy(stiffness, bk_stand_stiffness_table[running ? 1 : 0], sizeof bk_stand_stiffness_table[0]);
}
