/* bk_swing_step_floor.c - the commanded swing sole kept on the floor plane
 * (bk_swing_step_floor.h). */
#include "bk_swing_step_floor.h"

#include <stddef.h>

#include "bk_joints.h"
#include "bk_robot_model.h"

#define LEG_JOINTS 5

bk_real bk_swing_step_floor_clearance(const bk_robot_model *rm, int swing_leg,
                                      const bk_real q[BK_NUM_JOINTS])
{
    const int st = swing_leg == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    bk_pose sole[2];
    bk_vec3 corner[4];
    bk_real lowest = BK_R(1.0);
    int k;
    if (bk_fk_soles(rm, q, sole) != 0)
        return BK_R(1.0);
    bk_fk_sole_corners(rm, swing_leg, &sole[swing_leg], &sole[st], corner);
    for (k = 0; k < 4; ++k)
        lowest = bk_min(lowest, corner[k].z);
    return lowest;
}

/* The least-norm change dq (within lo..hi per joint) with g . dq = need: the unconstrained
 * least-norm step g need / |g|^2 over the free joints; a joint that would pass its bound is
 * fixed there and the rest share what is still missing (at most LEG_JOINTS rounds). Returns
 * what is still missing (> 0 when the bounds do not allow it all). */
static bk_real least_norm(const bk_real g[LEG_JOINTS], const bk_real lo[LEG_JOINTS],
                          const bk_real hi[LEG_JOINTS], bk_real need, bk_real dq[LEG_JOINTS])
{
    int fixed[LEG_JOINTS], j, round;
    for (j = 0; j < LEG_JOINTS; ++j) {
        dq[j] = BK_R(0.0);
        fixed[j] = 0;
    }
    for (round = 0; round < LEG_JOINTS; ++round) {
        bk_real gg = BK_R(0.0), rest = need, k;
        int clipped = 0;
        for (j = 0; j < LEG_JOINTS; ++j) {
            if (fixed[j])
                rest -= bk_mul(g[j], dq[j]);
            else
                gg += bk_mul(g[j], g[j]);
        }
        if (!(rest > BK_R(0.0)))
            return BK_R(0.0);
        if (!(gg > BK_R(1e-6)))
            return rest; /* no free joint moves the corner */
        k = bk_div(rest, gg);
        for (j = 0; j < LEG_JOINTS; ++j)
            if (!fixed[j]) {
                dq[j] = bk_mul(k, g[j]);
                if (dq[j] > hi[j] || dq[j] < lo[j]) {
                    dq[j] = bk_clamp(dq[j], lo[j], hi[j]);
                    fixed[j] = 1;
                    clipped = 1;
                }
            }
        if (!clipped)
            return BK_R(0.0);
    }
    {
        bk_real rest = need;
        for (j = 0; j < LEG_JOINTS; ++j)
            rest -= bk_mul(g[j], dq[j]);
        return bk_max(BK_R(0.0), rest);
    }
}

int bk_swing_step_floor_apply(const bk_robot_model *rm, int swing_leg, const bk_real lo_q[BK_NUM_JOINTS],
                              const bk_real hi_q[BK_NUM_JOINTS], bk_real q[BK_NUM_JOINTS])
{
    int first, round, j, moved, acted = 0;
    if (rm == NULL || lo_q == NULL || hi_q == NULL || q == NULL ||
        (swing_leg != BK_FOOT_LEFT && swing_leg != BK_FOOT_RIGHT))
        return 0;
    first = swing_leg == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
    for (round = 0; round < BK_SWING_STEP_FLOOR_ROUNDS; ++round) {
        const bk_real c = bk_swing_step_floor_clearance(rm, swing_leg, q);
        bk_real g[LEG_JOINTS], lo[LEG_JOINTS], hi[LEG_JOINTS], dq[LEG_JOINTS];
        if (!(c < BK_R(0.0)))
            break;
        for (j = 0; j < LEG_JOINTS; ++j) {
            const int jj = first + j;
            const bk_real keep = q[jj];
            q[jj] = keep + BK_SWING_STEP_FLOOR_DQ_RAD;
            g[j] = bk_div(bk_swing_step_floor_clearance(rm, swing_leg, q) - c, BK_SWING_STEP_FLOOR_DQ_RAD);
            q[jj] = keep;
            lo[j] = bk_min(BK_R(0.0), lo_q[jj] - keep);
            hi[j] = bk_max(BK_R(0.0), hi_q[jj] - keep);
        }
        (void)least_norm(g, lo, hi, BK_SWING_STEP_FLOOR_AIM_M - c, dq);
        moved = 0;
        for (j = 0; j < LEG_JOINTS; ++j)
            if (dq[j] != BK_R(0.0)) {
                /* clamped: q + (lo - q) can round past lo (the fuzzer's knee 1 ulp below
                 * its limit), and the command's promise is inside the bounds */
                const int jj = first + j;
                q[jj] = bk_clamp(q[jj] + dq[j], bk_min(q[jj], lo_q[jj]), bk_max(q[jj], hi_q[jj]));
                moved = 1;
            }
        if (!moved)
            break; /* the bounds allow no more lift */
        acted = 1;
    }
    return acted;
}
