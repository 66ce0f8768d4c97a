/* bk_arm_ik.c - closed-form IK of one Nao arm for the hand point (bk_kinematics.h).
 *
 * ElbowYaw is fixed (-pi/2 left, +pi/2 right), which leaves three joints for three
 * coordinates: the shoulder-hand distance fixes ElbowRoll, the hand's y in the shoulder frame
 * fixes ShoulderRoll (ShoulderPitch turns about y and cannot change it), and the angle in the
 * x-z plane that is left fixes ShoulderPitch. */
#include "bk_kinematics.h"

#include <stddef.h>

#define ARM_REACH_TOL_M BK_R(1e-5)
#define ARM_LIMIT_TOL_RAD BK_R(1e-5)
/* Length unit of the law of cosines: 1/16 m in Q16.16; in float 1 m (nothing to gain). */
#define ARM_LEN_SCALE (BK_REAL_IS_FIXED ? BK_R(16.0) : BK_R(1.0))

static bk_real limit_excess(const bk_robot_model *rm, int j, bk_real v)
{
    return v < rm->joint_min[j] ? rm->joint_min[j] - v : (v > rm->joint_max[j] ? v - rm->joint_max[j] : BK_R(0.0));
}

/* The arm's model constants (bk_kinematics.h): the same expressions as they stood inline in
 * bk_arm_ik_k, so its joints are bit for bit those of before. */
void bk_arm_consts_init(bk_arm_consts *k, const bk_robot_model *rm, int side)
{
    bk_real mag_lo, mag_hi;
    int j0;
    if (k == NULL)
        return;
    k->rm = NULL;
    if (rm == NULL || (side != BK_FOOT_LEFT && side != BK_FOOT_RIGHT))
        return;
    k->side = side;
    k->j0 = j0 = side == BK_FOOT_LEFT ? BK_J_L_SHOULDER_PITCH : BK_J_R_SHOULDER_PITCH;
    k->sy = side == BK_FOOT_LEFT ? BK_R(1.0) : BK_R(-1.0);
    k->ey = bk_div(bk_mul(-k->sy, BK_PI), BK_R(2.0));
    k->c_ey = bk_cos(k->ey);
    k->s_ey = bk_sin(k->ey);
    k->shoulder = bk_v3(BK_R(0.0), bk_mul(k->sy, rm->shoulder_offset_y), rm->hip_offset_z + rm->shoulder_offset_z);
    k->lu = rm->upper_arm_length;
    k->e = rm->elbow_offset_y;
    k->lf = rm->lower_arm_length + rm->hand_offset_x; /* elbow to hand point, along the forearm */

    /* ElbowRoll magnitude range from its limits (they do not straddle 0); distance shrinks as
     * |ElbowRoll| grows: d^2 = lu^2 + e^2 + lf^2 + 2 lu lf cos(er) (ElbowYaw +-90 deg puts the
     * forearm's bend orthogonal to the elbow offset). */
    mag_lo = bk_min(bk_fabs(rm->joint_min[j0 + 3]), bk_fabs(rm->joint_max[j0 + 3]));
    mag_hi = bk_max(bk_fabs(rm->joint_min[j0 + 3]), bk_fabs(rm->joint_max[j0 + 3]));
    /* The law of cosines in ARM_LEN_SCALE units: in Q16.16 the squares of 0.1 m would keep
     * three digits and cost ~1 mrad of ElbowRoll (fixed point, bk_real.h). */
    k->lus = bk_mul(k->lu, ARM_LEN_SCALE);
    k->es = bk_mul(k->e, ARM_LEN_SCALE);
    k->lfs = bk_mul(k->lf, ARM_LEN_SCALE);
    k->lus2 = bk_mul(k->lus, k->lus);
    k->es2 = bk_mul(k->es, k->es);
    k->lfs2 = bk_mul(k->lfs, k->lfs);
    k->two_lu_lf = bk_mul(bk_mul(BK_R(2.0), k->lus), k->lfs);
    {
        const bk_real sq = k->lus2 + k->es2 + k->lfs2;
        k->dmax = bk_div(bk_sqrt(sq + bk_mul(k->two_lu_lf, bk_cos(mag_lo))), ARM_LEN_SCALE);
        k->dmin = bk_div(bk_sqrt(sq + bk_mul(k->two_lu_lf, bk_cos(mag_hi))), ARM_LEN_SCALE);
    }
    k->rm = rm;
}

int bk_arm_ik(const bk_robot_model *rm, int side, bk_vec3 hand, bk_real q[BK_NUM_JOINTS],
              bk_ik_report *rep)
{
    bk_arm_consts k;
    if (rm == NULL || q == NULL || (side != BK_FOOT_LEFT && side != BK_FOOT_RIGHT))
        return -1;
    bk_arm_consts_init(&k, rm, side);
    return bk_arm_ik_k(&k, hand, q, rep);
}

int bk_arm_ik_k(const bk_arm_consts *k, bk_vec3 hand, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep)
{
    const bk_robot_model *rm = k != NULL ? k->rm : NULL;
    bk_real sy, ey, lu, e, lf, two_lu_lf, dmin, dmax, n, ns, c_er, s_er, er, rho, psi, s_arg, asn, wx0;
    bk_real best_sr = BK_R(0.0), best_sp = BK_R(0.0), best_excess = BK_R(0.0);
    bk_vec3 t, ts, v;
    int j0, side, flags = 0, i;

    if (rm == NULL || q == NULL)
        return -1;
    side = k->side;
    j0 = k->j0;
    sy = k->sy;
    ey = k->ey;

    if (!bk_v3_is_sane(hand)) {
        /* Safe pose: arm hanging down, elbow as straight as the limits allow. */
        q[j0] = bk_clamp(bk_div(BK_PI, BK_R(2.0)), rm->joint_min[j0], rm->joint_max[j0]);
        q[j0 + 1] = bk_clamp(BK_R(0.0), rm->joint_min[j0 + 1], rm->joint_max[j0 + 1]);
        q[j0 + 2] = bk_clamp(ey, rm->joint_min[j0 + 2], rm->joint_max[j0 + 2]);
        q[j0 + 3] = bk_clamp(BK_R(0.0), rm->joint_min[j0 + 3], rm->joint_max[j0 + 3]);
        if (rep != NULL)
            rep->flags[BK_IK_LIMB_LEFT_ARM + side] = BK_IK_BAD_INPUT;
        return 0;
    }

    t = bk_v3_sub(hand, k->shoulder);
    lu = k->lu;
    e = k->e;
    lf = k->lf;
    two_lu_lf = k->two_lu_lf;
    dmax = k->dmax;
    dmin = k->dmin;
    n = bk_v3_norm(t);
    if (n > dmax + ARM_REACH_TOL_M || n < dmin - ARM_REACH_TOL_M)
        flags |= BK_IK_OUT_OF_REACH;
    if (n < BK_EPS)
        t = bk_v3(dmin, BK_R(0.0), BK_R(0.0)); /* no direction: reach forward */
    else
        t = bk_v3_scale(t, bk_div(bk_clamp(n, dmin, dmax), n));
    n = bk_clamp(n, dmin, dmax);

    /* Left ElbowRoll is negative, right positive (URDF limits). */
    ns = bk_mul(n, ARM_LEN_SCALE);
    c_er = bk_clamp(bk_div(bk_mul(ns, ns) - k->lus2 - k->es2 - k->lfs2, two_lu_lf), BK_R(-1.0), BK_R(1.0));
    er = bk_mul(-sy, bk_acos(c_er));
    s_er = bk_mul(-sy, bk_cos_of_asin(c_er)); /* cos er = c_er, sin er = -sy sin(acos c_er) */

    /* Hand in the bicep frame (after ShoulderPitch and ShoulderRoll), as FK builds it. */
    v = bk_v3(lu + bk_mul(lf, c_er), bk_mul(sy, e) + bk_mul(bk_mul(lf, s_er), k->c_ey),
              bk_mul(bk_mul(lf, s_er), k->s_ey));
    rho = bk_sqrt(bk_mul(v.x, v.x) + bk_mul(v.y, v.y)); /* >= lu - e > 0: never singular */
    psi = bk_atan2(v.y, v.x);
    if (bk_fabs(t.y) > rho + ARM_REACH_TOL_M)
        flags |= BK_IK_OUT_OF_REACH; /* too far sideways for this elbow plane */
    s_arg = bk_clamp(bk_div(t.y, rho), BK_R(-1.0), BK_R(1.0));
    asn = bk_asin(s_arg);
    /* (Rz(sr) v).x = rho cos(sr + psi): rho cos(asn) for the first root, -rho cos(asn) for
     * the second, so neither needs sr's sin and cos (issue 25: two sincos per root). */
    wx0 = bk_mul(bk_mul(rho, bk_cos_of_asin(s_arg)), ARM_LEN_SCALE);

    /* (Rz(sr) v).y = rho sin(sr + psi) = t.y: two roots; keep the one needing less clamping.
     * ShoulderPitch turns w = Rz(sr) v onto t in the x-z plane (Ry(a) adds a to the angle
     * atan2(-z, x)): the angle between them as one atan2 of their cross and dot products, in
     * ARM_LEN_SCALE units (Q16.16 keeps the products' digits). Of w only x and z are needed
     * (w.z = v.z: Rz keeps z). */
    ts = bk_v3_scale(t, ARM_LEN_SCALE);
    for (i = 0; i < 2; ++i) {
        bk_real sr = bk_wrap_angle(i == 0 ? asn - psi : BK_PI - asn - psi);
        bk_real wx = i == 0 ? wx0 : -wx0;
        bk_real wz = bk_mul(v.z, ARM_LEN_SCALE);
        bk_real sp = bk_atan2(bk_dot2(ts.x, wz, -ts.z, wx), bk_dot2(ts.x, wx, ts.z, wz));
        bk_real excess = limit_excess(rm, j0, sp) + limit_excess(rm, j0 + 1, sr);
        if (i == 0 || excess < best_excess) {
            best_excess = excess;
            best_sr = sr;
            best_sp = sp;
        }
    }
    if (best_excess > ARM_LIMIT_TOL_RAD || limit_excess(rm, j0 + 3, er) > ARM_LIMIT_TOL_RAD ||
        limit_excess(rm, j0 + 2, ey) > ARM_LIMIT_TOL_RAD)
        flags |= BK_IK_JOINT_LIMIT;

    q[j0] = bk_clamp(best_sp, rm->joint_min[j0], rm->joint_max[j0]);
    q[j0 + 1] = bk_clamp(best_sr, rm->joint_min[j0 + 1], rm->joint_max[j0 + 1]);
    q[j0 + 2] = bk_clamp(ey, rm->joint_min[j0 + 2], rm->joint_max[j0 + 2]);
    q[j0 + 3] = bk_clamp(er, rm->joint_min[j0 + 3], rm->joint_max[j0 + 3]);
    if (rep != NULL)
        rep->flags[BK_IK_LIMB_LEFT_ARM + side] = flags;
    return 0;
}
