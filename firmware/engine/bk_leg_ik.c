/* bk_leg_ik.c - closed-form IK of both Nao legs with one shared HipYawPitch.
 *
 * Geometric approach of Graf, Haertl, Roefer, Laue (2009), the one the paper uses: the hip's
 * position seen from the foot gives AnkleRoll, KneePitch (law of cosines) and AnklePitch; the
 * rotation left over in the frame turned by the 45-deg HipYawPitch axis gives HipRoll and the
 * pitch sum, hence HipPitch. What is new here is the coupling (policy in bk_kinematics.h):
 *
 * Coplanarity: the three pitch axes of a leg are parallel, and the HipRoll axis a, the foot's
 * x axis f and the hip->ankle vector p all lie in the plane normal to them. So a 6-D sole pose
 * is reachable with HipYawPitch = q iff det[a(q), f, p] = 0. For the master leg this fixes q
 * in closed form (a(q) is linear in cos q, sin q). For the other leg, q is given and the target
 * is turned by Rz(d); f and p (through the ankle = sole + FootHeight * z) are then linear in
 * cos d, sin d, so det = A cos d + B sin d + C = 0 is again closed form. */
#include "bk_kinematics.h"

#include <stddef.h>

/* Tolerances for flagging only (the solution is clamped regardless): float round-off of a
 * reachable target must not raise a flag. */
#define LEG_REACH_TOL_M BK_R(1e-5)
#define LEG_LIMIT_TOL_RAD BK_R(1e-5)
/* A target rotation whose columns are off orthonormal by more than this is rejected. */
#define LEG_ORTHO_TOL BK_R(1e-2)
/* Safe pose for bad input: the sole straight below the hip, the hip-ankle distance this
 * fraction of the stretched leg (knee slightly bent, far from both reach limits). */
#define LEG_SAFE_REACH_FRACTION BK_R(0.95)

static bk_vec3 col(const bk_mat3 *r, int c) { return bk_v3(r->m[0][c], r->m[1][c], r->m[2][c]); }

static bk_vec3 hip_origin(const bk_robot_model *rm, int side)
{
    return bk_v3(BK_R(0.0), side == BK_FOOT_LEFT ? rm->hip_offset_y : -rm->hip_offset_y, BK_R(0.0));
}

/* Ankle = sole point moved FootHeight along the sole frame's +z (the inverse of FK). */
static bk_vec3 ankle_of(const bk_robot_model *rm, const bk_pose *sole)
{
    return bk_v3_add(sole->pos, bk_v3_scale(col(&sole->rot, 2), rm->foot_height));
}

static int pose_is_valid(const bk_pose *p)
{
    int i, j;
    if (!bk_v3_is_sane(p->pos))
        return 0;
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j)
            if (!bk_is_sane(p->rot.m[i][j]))
                return 0;
    /* R^T R = I and det > 0 (a proper rotation): anything else has no sole frame. */
    for (i = 0; i < 3; ++i)
        for (j = 0; j < 3; ++j) {
            bk_real d = bk_v3_dot(col(&p->rot, i), col(&p->rot, j)) - (i == j ? BK_R(1.0) : BK_R(0.0));
            if (!(bk_fabs(d) <= LEG_ORTHO_TOL))
                return 0;
        }
    return bk_v3_dot(bk_v3_cross(col(&p->rot, 0), col(&p->rot, 1)), col(&p->rot, 2)) > BK_R(0.0);
}

static bk_pose safe_pose(const bk_robot_model *rm, int side)
{
    bk_pose p;
    p.rot = bk_m3_identity();
    p.pos = hip_origin(rm, side);
    p.pos.z = -(LEG_SAFE_REACH_FRACTION * (rm->thigh_length + rm->tibia_length) + rm->foot_height);
    return p;
}

static bk_real limit_excess(const bk_robot_model *rm, int j, bk_real v)
{
    return v < rm->joint_min[j] ? rm->joint_min[j] - v : (v > rm->joint_max[j] ? v - rm->joint_max[j] : BK_R(0.0));
}

/* HipYawPitch that makes the master's pose reachable: a(q) . (f x p) = 0, |q| <= pi/2 (the
 * other root turns the hip roll axis around). a(q) = (cos q, -/+ sin q / sqrt2, -sin q / sqrt2)
 * is the HipRoll axis after HipYawPitch (left/right), the first column of bk_hip_yaw_pitch_rot. */
static bk_real master_hip_yaw_pitch(const bk_robot_model *rm, int side, const bk_pose *sole)
{
    const bk_real sqrt2 = BK_R(1.41421356237309505);
    bk_vec3 p = bk_v3_sub(ankle_of(rm, sole), hip_origin(rm, side));
    bk_vec3 m = bk_v3_cross(col(&sole->rot, 0), p);
    bk_real num = sqrt2 * m.x;
    bk_real den = side == BK_FOOT_LEFT ? m.y + m.z : m.z - m.y;
    if (den < BK_R(0.0)) {
        num = -num;
        den = -den;
    }
    return bk_atan2(num, den);
}

/* Smallest d with det[a, Rz(d) f, d_hip + FootHeight * Rz(d) z] = 0 for HipYawPitch q (see the
 * file comment). Sets *unsolvable when no d exists (then d minimises |det|). */
static bk_real yaw_fit(const bk_robot_model *rm, int side, bk_real q, const bk_pose *sole, int *unsolvable)
{
    bk_mat3 hyp = bk_hip_yaw_pitch_rot(side, q);
    bk_vec3 a = col(&hyp, 0), f = col(&sole->rot, 0), y = col(&sole->rot, 1);
    bk_vec3 d = bk_v3_sub(sole->pos, hip_origin(rm, side));
    bk_vec3 g = bk_v3_cross(d, a);
    bk_real fh = rm->foot_height;
    /* det = g . Rz(d) f - fh a . Rz(d) y, and u . Rz(d) v = cos d (ux vx + uy vy)
     * + sin d (uy vx - ux vy) + uz vz. */
    bk_real A = g.x * f.x + g.y * f.y - fh * (a.x * y.x + a.y * y.y);
    bk_real B = g.y * f.x - g.x * f.y - fh * (a.y * y.x - a.x * y.y);
    bk_real C = g.z * f.z - fh * a.z * y.z;
    bk_real rho = bk_sqrt(A * A + B * B), c, phi, k, d1, d2;
    *unsolvable = 0;
    if (!(rho > BK_R(1e-9))) {
        /* Yaw does not change det (foot x axis vertical): nothing to gain by turning. */
        *unsolvable = bk_fabs(C) > BK_R(1e-9);
        return BK_R(0.0);
    }
    c = -C / rho;
    if (c > BK_R(1.0) || c < BK_R(-1.0))
        *unsolvable = 1;
    phi = bk_atan2(B, A);
    k = bk_acos(c); /* clamped argument: the |det|-minimising d when unsolvable */
    d1 = bk_wrap_angle(phi + k);
    d2 = bk_wrap_angle(phi - k);
    return bk_fabs(d1) <= bk_fabs(d2) ? d1 : d2;
}

/* Five joints of one leg for a given HipYawPitch q; returns OUT_OF_REACH / JOINT_LIMIT flags.
 * out[0..4] = HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll (LoLA order from j0). */
static int leg_solve(const bk_robot_model *rm, int side, bk_real q, const bk_pose *sole, bk_real out[5])
{
    const int j0 = side == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
    const bk_real t = rm->thigh_length, b = rm->tibia_length;
    bk_vec3 p = bk_v3_sub(ankle_of(rm, sole), hip_origin(rm, side));
    bk_vec3 h = bk_v3_scale(bk_m3_tmul_v3(&sole->rot, p), BK_R(-1.0)); /* hip in the foot frame */
    bk_real n = bk_v3_norm(h);
    bk_real dmax = t + b;
    bk_real dmin = bk_sqrt(t * t + b * b + BK_R(2.0) * t * b * bk_cos(rm->joint_max[j0 + 2]));
    bk_real kp, ar, ar2, hz, ap, beta, hr, hp;
    bk_vec3 w;
    bk_mat3 hyp, tmp, rx, qm;
    int flags = 0, i;

    /* Reach: move the ankle along the hip-ankle line to the nearest reachable distance. */
    if (n > dmax + LEG_REACH_TOL_M || n < dmin - LEG_REACH_TOL_M)
        flags |= BK_IK_OUT_OF_REACH;
    if (n < BK_EPS)
        h = bk_v3(BK_R(0.0), BK_R(0.0), dmin);
    else
        h = bk_v3_scale(h, bk_clamp(n, dmin, dmax) / n);
    n = bk_clamp(n, dmin, dmax);

    /* Knee from the hip-ankle distance (law of cosines); bent forward, KneePitch >= 0. */
    kp = bk_acos((n * n - t * t - b * b) / (BK_R(2.0) * t * b));

    /* AnkleRoll turns h into the ankle-pitch plane (y = 0). Of the two roots (ar, ar + pi)
     * take the one inside, or nearer to, the limits. */
    ar = bk_atan2(h.y, h.z);
    ar2 = bk_wrap_angle(ar + BK_PI);
    if (limit_excess(rm, j0 + 4, ar2) < limit_excess(rm, j0 + 4, ar))
        ar = ar2;
    hz = bk_sin(ar) * h.y + bk_cos(ar) * h.z;

    /* AnklePitch: angle from the shank-thigh vector w (ankle-pitch frame before the rotation)
     * to (h.x, hz); Ry(a) turns the angle atan2(-z, x) of a vector by +a. */
    w = bk_v3(-t * bk_sin(kp), BK_R(0.0), b + t * bk_cos(kp));
    ap = bk_wrap_angle(bk_atan2(-w.z, w.x) - bk_atan2(-hz, h.x));

    /* Q = HYP^T R Rx(-ar) = Rx(hr) Ry(hp + kp + ap). */
    hyp = bk_hip_yaw_pitch_rot(side, q);
    rx = bk_m3_rot_x(-ar);
    tmp = bk_m3_transpose(&hyp);
    qm = bk_m3_mul(&tmp, &sole->rot);
    qm = bk_m3_mul(&qm, &rx);
    hr = bk_atan2(qm.m[2][1], qm.m[1][1]);
    beta = bk_atan2(qm.m[0][2], qm.m[0][0]);
    hp = bk_wrap_angle(beta - kp - ap);

    out[0] = hr;
    out[1] = hp;
    out[2] = kp;
    out[3] = ap;
    out[4] = ar;
    for (i = 0; i < 5; ++i) {
        if (!bk_is_sane(out[i])) /* cannot happen for valid input; keep the output finite */
            out[i] = BK_R(0.0);
        if (limit_excess(rm, j0 + i, out[i]) > LEG_LIMIT_TOL_RAD)
            flags |= BK_IK_JOINT_LIMIT;
        out[i] = bk_clamp(out[i], rm->joint_min[j0 + i], rm->joint_max[j0 + i]);
    }
    return flags;
}

/* Turn a sole target about the robot's vertical by d (rpy yaw + d). */
static void turn_yaw(bk_pose *sole, bk_real d)
{
    bk_mat3 rz = bk_m3_rot_z(d);
    sole->rot = bk_m3_mul(&rz, &sole->rot);
}

int bk_leg_ik(const bk_robot_model *rm, const bk_pose *left_sole, const bk_pose *right_sole,
              int yaw_master, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep)
{
    bk_pose target[2];
    int flags[2] = {0, 0};
    bk_real out[2][5], hyp, hyp_c, residual = BK_R(0.0);
    int side, other, unsolvable, i;

    if (rm == NULL || left_sole == NULL || right_sole == NULL || q == NULL ||
        (yaw_master != BK_FOOT_LEFT && yaw_master != BK_FOOT_RIGHT))
        return -1;
    target[BK_FOOT_LEFT] = *left_sole;
    target[BK_FOOT_RIGHT] = *right_sole;
    for (side = 0; side < 2; ++side)
        if (!pose_is_valid(&target[side])) {
            target[side] = safe_pose(rm, side);
            flags[side] |= BK_IK_BAD_INPUT;
        }

    /* The master fixes the shared joint; if the joint limit bites, the master's yaw gives. */
    hyp = master_hip_yaw_pitch(rm, yaw_master, &target[yaw_master]);
    hyp_c = bk_clamp(hyp, rm->joint_min[BK_J_HIP_YAW_PITCH], rm->joint_max[BK_J_HIP_YAW_PITCH]);
    if (bk_fabs(hyp_c - hyp) > LEG_LIMIT_TOL_RAD) {
        bk_real dm = yaw_fit(rm, yaw_master, hyp_c, &target[yaw_master], &unsolvable);
        turn_yaw(&target[yaw_master], dm);
        flags[yaw_master] |= BK_IK_JOINT_LIMIT;
        if (bk_fabs(dm) > BK_IK_YAW_RESIDUAL_THRESHOLD_RAD || unsolvable)
            flags[yaw_master] |= BK_IK_YAW_RESIDUAL;
    }

    /* The other leg keeps its position and roll/pitch; its yaw turns by the residual. */
    other = 1 - yaw_master;
    residual = yaw_fit(rm, other, hyp_c, &target[other], &unsolvable);
    turn_yaw(&target[other], residual);
    if (bk_fabs(residual) > BK_IK_YAW_RESIDUAL_THRESHOLD_RAD || unsolvable)
        flags[other] |= BK_IK_YAW_RESIDUAL;
    if (unsolvable)
        flags[other] |= BK_IK_OUT_OF_REACH;

    for (side = 0; side < 2; ++side)
        flags[side] |= leg_solve(rm, side, hyp_c, &target[side], out[side]);

    q[BK_J_HIP_YAW_PITCH] = hyp_c;
    for (i = 0; i < 5; ++i) {
        q[BK_J_L_HIP_ROLL + i] = out[BK_FOOT_LEFT][i];
        q[BK_J_R_HIP_ROLL + i] = out[BK_FOOT_RIGHT][i];
    }
    if (rep != NULL) {
        rep->flags[BK_IK_LIMB_LEFT_LEG] = flags[BK_FOOT_LEFT];
        rep->flags[BK_IK_LIMB_RIGHT_LEG] = flags[BK_FOOT_RIGHT];
        rep->yaw_residual_rad = residual;
    }
    return 0;
}
