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
/* A hip->ankle vector (<= 0.2 m) this close to the pitch plane is in it: a few float ulps.
 * Without it, a pose where det(d) is tangent to 0 would get a yaw of sqrt(round-off). */
#define LEG_COPLANAR_TOL_M BK_R(1e-7)
/* A target rotation whose columns are off orthonormal by more than this is rejected. */
#define LEG_ORTHO_TOL BK_R(1e-2)
/* Safe pose for bad input: the sole straight below the hip, the hip-ankle distance this
 * fraction of the stretched leg (knee slightly bent, far from both reach limits). */
#define LEG_SAFE_REACH_FRACTION BK_R(0.95)
/* Length unit of the law of cosines (leg_solve): 1/16 m in Q16.16; in float 1 m, where the
 * scaling would only cost instructions. */
#define LEG_LEN_SCALE (BK_REAL_IS_FIXED ? BK_R(16.0) : BK_R(1.0))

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
        for (j = i; j < 3; ++j) { /* R^T R is symmetric: its upper triangle */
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
    p.pos.z = -(bk_mul(LEG_SAFE_REACH_FRACTION, rm->thigh_length + rm->tibia_length) + rm->foot_height);
    return p;
}

static bk_real limit_excess(const bk_robot_model *rm, int j, bk_real v)
{
    return v < rm->joint_min[j] ? rm->joint_min[j] - v : (v > rm->joint_max[j] ? v - rm->joint_max[j] : BK_R(0.0));
}

/* det[a(q), f, p] = cos q * v.x + sin q * v.y for one leg's target: a(q) = (cos q, -/+ sin q
 * / sqrt2, -sin q / sqrt2) is the HipRoll axis after HipYawPitch (left/right; the first
 * column of bk_hip_yaw_pitch_rot), f the foot's x axis, p the hip->ankle vector. */
static bk_vec3 hyp_constraint(const bk_robot_model *rm, int side, const bk_pose *sole)
{
    const bk_real inv_sqrt2 = BK_R(0.70710678118654752);
    bk_vec3 p = bk_v3_sub(ankle_of(rm, sole), hip_origin(rm, side));
    bk_vec3 m = bk_v3_cross(col(&sole->rot, 0), p);
    return bk_v3(m.x, bk_mul(side == BK_FOOT_LEFT ? -(m.y + m.z) : m.y - m.z, inv_sqrt2), BK_R(0.0));
}

/* The shared HipYawPitch: the unit (cos q, sin q) that minimises
 * det_master^2 + LEG_OTHER_WEIGHT * det_other^2, |q| <= pi/2 (the other root turns the hip roll
 * axis around). With the weight this small the master's det is 0 to float precision, i.e. its
 * pose is met; only where the master's foot x axis lies along its hip-ankle line (det_master
 * ~ 0 for every q: any HipYawPitch reaches it) does the other leg decide. Closed form: the
 * minor eigenvector of the 2x2 matrix sum w v v^T. The weight (2^-20, ~1e-6) is applied as
 * power-of-two scalings of the two v: in Q16.16 the master's x128 and the other's /8, so the
 * master's squares (v is a few cm) keep their digits (fixed point, bk_real.h); in float the
 * other's /1024. */
#define LEG_MASTER_SCALE (BK_REAL_IS_FIXED ? BK_R(128.0) : BK_R(1.0))
#define LEG_OTHER_SCALE (BK_REAL_IS_FIXED ? BK_R(0.125) : BK_R(0.0009765625))
/* |vm.x| + |vm.y| (m^2, unscaled; ~|p| |f x p|, 0.2 m for a typical leg) above which the master
 * alone defines q (its foot x axis at least ~0.5 mrad off its hip-ankle line). */
#define LEG_MASTER_DEFINED_M2 BK_R(1e-4)
static bk_real shared_hip_yaw_pitch(const bk_robot_model *rm, int master, const bk_pose target[2])
{
    bk_vec3 vm = bk_v3_scale(hyp_constraint(rm, master, &target[master]), LEG_MASTER_SCALE);
    bk_vec3 vo = bk_v3_scale(hyp_constraint(rm, 1 - master, &target[1 - master]), LEG_OTHER_SCALE);
    bk_real a, b, c, q;
    if (bk_fabs(vm.x) + bk_fabs(vm.y) > bk_mul(LEG_MASTER_DEFINED_M2, LEG_MASTER_SCALE)) {
        /* The master's constraint fixes q: its exact root cos q vm.x + sin q vm.y = 0. (The
         * eigenvector below squares the coefficients and keeps only half the float digits:
         * up to 4-21 mrad of foot rotation error over 10^6 random poses.) */
        q = bk_atan2(-vm.x, vm.y);
        if (q > bk_div(BK_PI, BK_R(2.0)))
            q -= BK_PI;
        else if (q < -bk_div(BK_PI, BK_R(2.0)))
            q += BK_PI;
        return q;
    }
    a = bk_mul(vm.x, vm.x) + bk_mul(vo.x, vo.x);
    b = bk_mul(vm.x, vm.y) + bk_mul(vo.x, vo.y);
    c = bk_mul(vm.y, vm.y) + bk_mul(vo.y, vo.y);
    /* Major axis at 0.5 atan2(2b, a - c); the minor one is a quarter turn from it. */
    q = bk_mul(BK_R(0.5), bk_atan2(bk_mul(BK_R(2.0), b), a - c)) + bk_div(BK_PI, BK_R(2.0));
    if (q > bk_div(BK_PI, BK_R(2.0)))
        q -= BK_PI;
    return q;
}

/* Smallest d with det[a, Rz(d) f, d_hip + FootHeight * Rz(d) z] = 0 for HipYawPitch q (see the
 * file comment; hyp = bk_hip_yaw_pitch_rot(side, q)). Sets *unsolvable when no d exists (then d minimises |det| near 0).
 *
 * det(d) = F0 + A (cos d - 1) + B sin d, with F0 = det(0) computed directly: the root near 0 then
 * depends on the large coefficients A, B only through the small d, which keeps float round-off
 * out of it even where the two roots nearly coincide. With u = tan(d/2):
 * (F0 - 2A) u^2 + 2B u + F0 = 0, solved for its small root in the cancellation-free form. */
static bk_real yaw_fit(const bk_robot_model *rm, int side, const bk_mat3 *hyp, const bk_pose *sole,
                       int *unsolvable)
{
    bk_vec3 a = col(hyp, 0), f = col(&sole->rot, 0), y = col(&sole->rot, 1);
    bk_vec3 d = bk_v3_sub(sole->pos, hip_origin(rm, side));
    bk_vec3 p = bk_v3_sub(ankle_of(rm, sole), hip_origin(rm, side));
    bk_vec3 g = bk_v3_cross(d, a);
    bk_real fh = rm->foot_height;
    /* det(d) = g . Rz(d) f - fh a . Rz(d) y, and u . Rz(d) v = cos d (ux vx + uy vy)
     * + sin d (uy vx - ux vy) + uz vz. */
    bk_real A = bk_mul(g.x, f.x) + bk_mul(g.y, f.y) - bk_mul(fh, bk_mul(a.x, y.x) + bk_mul(a.y, y.y));
    bk_real B = bk_mul(g.y, f.x) - bk_mul(g.x, f.y) - bk_mul(fh, bk_mul(a.y, y.x) - bk_mul(a.x, y.y));
    bk_real F0 = bk_v3_dot(a, bk_v3_cross(f, p));
    bk_real qa = F0 - bk_mul(BK_R(2.0), A), qb = bk_mul(BK_R(2.0), B), qc = F0;
    bk_real disc = bk_mul(qb, qb) - bk_mul(bk_mul(BK_R(4.0), qa), qc), den, u, d_yaw;
    *unsolvable = 0;
    if (bk_fabs(F0) <= LEG_COPLANAR_TOL_M)
        return BK_R(0.0); /* reachable as it is */
    if (disc < BK_R(0.0)) {
        /* No root: the parabola's vertex is the u with the smallest |det|. */
        *unsolvable = 1;
        if (!(bk_fabs(qa) > BK_R(1e-12)))
            return BK_R(0.0);
        u = bk_div(-qb, bk_mul(BK_R(2.0), qa));
    } else {
        den = qb + (qb < BK_R(0.0) ? -bk_sqrt(disc) : bk_sqrt(disc));
        if (!(bk_fabs(den) > BK_R(1e-12))) {
            /* Yaw does not change det (foot x axis vertical): nothing to gain by turning. */
            *unsolvable = bk_fabs(F0) > BK_R(1e-9);
            return BK_R(0.0);
        }
        u = bk_div(bk_mul(BK_R(-2.0), qc), den);
    }
    d_yaw = bk_mul(BK_R(2.0), bk_atan2(u, BK_R(1.0)));
    /* Ill-conditioned (det hardly changes with the yaw): a float-rounding F0 would turn the
     * foot by mrad, or even leave no root. Left as it is, the target is off the reachable set
     * by about |F0| / |p|^2 rad of foot tilt: take that when it is the smaller error and below
     * the residual threshold; the leg solution then meets the pose to it (over 10^6 random
     * reachable poses the kicking foot's error went from 3-5 to below 1 mrad, the false
     * OUT_OF_REACH from 3 to 0). */
    if (bk_fabs(F0) < bk_mul(bk_mul(BK_R(0.5), bk_fabs(d_yaw)), bk_v3_dot(p, p)) &&
        bk_fabs(F0) < bk_mul(BK_IK_YAW_RESIDUAL_THRESHOLD_RAD, bk_v3_dot(p, p))) {
        *unsolvable = 0;
        return BK_R(0.0);
    }
    return d_yaw;
}

/* The shortest hip-ankle distance of a leg (its knee j at the limit), m. */
static bk_real leg_min_reach(const bk_robot_model *rm, int j)
{
    const bk_real ts = bk_mul(rm->thigh_length, LEG_LEN_SCALE), bs = bk_mul(rm->tibia_length, LEG_LEN_SCALE);
    return bk_div(bk_sqrt(bk_mul(ts, ts) + bk_mul(bs, bs) +
                          bk_mul(bk_mul(bk_mul(BK_R(2.0), ts), bs), bk_cos(rm->joint_max[j]))),
                  LEG_LEN_SCALE);
}

/* Five joints of one leg for a given HipYawPitch q (hyp = bk_hip_yaw_pitch_rot(side, q)) and
 * the shortest reach dmin (leg_min_reach); returns OUT_OF_REACH / JOINT_LIMIT flags.
 * out[0..4] = HipRoll, HipPitch, KneePitch, AnklePitch, AnkleRoll (LoLA order from j0). */
static int leg_solve(const bk_robot_model *rm, int side, const bk_mat3 *hyp, bk_real dmin,
                     const bk_pose *sole, bk_real out[5])
{
    const int j0 = side == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
    const bk_real t = rm->thigh_length, b = rm->tibia_length;
    /* The law of cosines in LEG_LEN_SCALE units: in Q16.16 the squares of 0.1 m would keep
     * three digits and cost ~1 mrad of knee angle (fixed point, bk_real.h). */
    const bk_real ts = bk_mul(t, LEG_LEN_SCALE), bs = bk_mul(b, LEG_LEN_SCALE);
    bk_vec3 p = bk_v3_sub(ankle_of(rm, sole), hip_origin(rm, side));
    bk_vec3 h = bk_v3_scale(bk_m3_tmul_v3(&sole->rot, p), BK_R(-1.0)); /* hip in the foot frame */
    bk_real n = bk_v3_norm(h);
    bk_real dmax = t + b;
    bk_real ns, c_kp, kp, ar, ar2, c_ar, s_ar, hx, hz, ap, beta, hr, hp;
    bk_real t00, t01, t02, t11, t12, t21, t22;
    bk_vec3 w, bv;
    int flags = 0, i;

    /* Reach: move the ankle along the hip-ankle line to the nearest reachable distance. */
    if (n > dmax + LEG_REACH_TOL_M || n < dmin - LEG_REACH_TOL_M)
        flags |= BK_IK_OUT_OF_REACH;
    if (n < BK_EPS)
        h = bk_v3(BK_R(0.0), BK_R(0.0), dmin);
    else
        h = bk_v3_scale(h, bk_div(bk_clamp(n, dmin, dmax), n));
    n = bk_clamp(n, dmin, dmax);

    /* Knee from the hip-ankle distance (law of cosines); bent forward, KneePitch >= 0. */
    ns = bk_mul(n, LEG_LEN_SCALE);
    c_kp = bk_clamp(bk_div(bk_mul(ns, ns) - bk_mul(ts, ts) - bk_mul(bs, bs), bk_mul(bk_mul(BK_R(2.0), ts), bs)),
                    BK_R(-1.0), BK_R(1.0));
    kp = bk_acos(c_kp);

    /* AnkleRoll turns the pitch axis normal to both h and the HipRoll axis b (foot frame):
     * from h's y-z part, or from b's where the hip lies nearly on the foot's x axis and h
     * cannot tell (there b is far from x). Of the two roots (ar, ar + pi) take the one
     * inside, or nearer to, the limits. */
    bv = bk_m3_tmul_v3(&sole->rot, col(hyp, 0));
    {
        /* ar's cos and sin are the chosen vector's z and y over its length (issue 25: no
         * sincos; only a vector too short for that takes them from ar). */
        const bk_real rh = bk_sqrt(bk_mul(h.y, h.y) + bk_mul(h.z, h.z));
        const bk_real rb = bk_sqrt(bk_mul(bv.y, bv.y) + bk_mul(bv.z, bv.z));
        const int use_h = rh >= bk_mul(n, rb);
        const bk_real ry = use_h ? h.y : bv.y, rz = use_h ? h.z : bv.z, r = use_h ? rh : rb;
        ar = bk_atan2(ry, rz);
        if (r > BK_EPS) {
            s_ar = bk_div(ry, r);
            c_ar = bk_div(rz, r);
        } else {
            s_ar = bk_sin(ar);
            c_ar = bk_cos(ar);
        }
    }
    ar2 = bk_wrap_angle(ar + BK_PI);
    if (limit_excess(rm, j0 + 4, ar2) < limit_excess(rm, j0 + 4, ar)) {
        ar = ar2; /* half a turn: both change sign */
        s_ar = -s_ar;
        c_ar = -c_ar;
    }
    hz = bk_mul(s_ar, h.y) + bk_mul(c_ar, h.z);

    /* AnklePitch: angle from the shank-thigh vector w (ankle-pitch frame before the rotation)
     * to (h.x, hz); Ry(a) turns the angle atan2(-z, x) of a vector by +a. */
    w = bk_v3(bk_mul(-t, bk_cos_of_asin(c_kp)), BK_R(0.0), b + bk_mul(t, c_kp)); /* sin, cos of kp */
    /* The difference of the two angles as one atan2 of the vectors' cross and dot products
     * (in LEG_LEN_SCALE units, where Q16.16 keeps the products' digits). */
    w = bk_v3_scale(w, LEG_LEN_SCALE);
    hx = bk_mul(h.x, LEG_LEN_SCALE);
    hz = bk_mul(hz, LEG_LEN_SCALE);
    ap = bk_atan2(bk_dot2(hz, w.x, -hx, w.z), bk_dot2(hx, w.x, hz, w.z));

    /* Q = HYP^T R Rx(-ar) = Rx(hr) Ry(hp + kp + ap). Only its four entries that give hr and
     * the pitch sum are formed: T = HYP^T R (seven of its entries), then Q's columns 1 and 2
     * from Rx(-ar) = [1 0 0; 0 c s; 0 -s c] (c = cos ar, s = sin ar; Q[0][0] = T[0][0]). */
    t00 = bk_v3_dot(col(hyp, 0), col(&sole->rot, 0));
    t01 = bk_v3_dot(col(hyp, 0), col(&sole->rot, 1));
    t02 = bk_v3_dot(col(hyp, 0), col(&sole->rot, 2));
    t11 = bk_v3_dot(col(hyp, 1), col(&sole->rot, 1));
    t12 = bk_v3_dot(col(hyp, 1), col(&sole->rot, 2));
    t21 = bk_v3_dot(col(hyp, 2), col(&sole->rot, 1));
    t22 = bk_v3_dot(col(hyp, 2), col(&sole->rot, 2));
    hr = bk_atan2(bk_dot2(t21, c_ar, t22, -s_ar), bk_dot2(t11, c_ar, t12, -s_ar));
    beta = bk_atan2(bk_dot2(t01, s_ar, t02, c_ar), t00);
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
    sole->rot = bk_m3_rot_z_mul(d, &sole->rot);
}

int bk_leg_ik(const bk_robot_model *rm, const bk_pose *left_sole, const bk_pose *right_sole,
              int yaw_master, bk_real q[BK_NUM_JOINTS], bk_ik_report *rep)
{
    bk_pose target[2];
    int flags[2] = {0, 0};
    bk_real out[2][5], hyp, hyp_c, c_hyp, s_hyp, dmin[2], residual = BK_R(0.0);
    bk_mat3 hyp_rot[2];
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
    hyp = shared_hip_yaw_pitch(rm, yaw_master, target);
    hyp_c = bk_clamp(hyp, rm->joint_min[BK_J_HIP_YAW_PITCH], rm->joint_max[BK_J_HIP_YAW_PITCH]);
    c_hyp = bk_cos(hyp_c);
    s_hyp = bk_sin(hyp_c);
    hyp_rot[BK_FOOT_LEFT] = bk_hip_yaw_pitch_rot_cs(BK_FOOT_LEFT, c_hyp, s_hyp);
    hyp_rot[BK_FOOT_RIGHT] = bk_hip_yaw_pitch_rot_cs(BK_FOOT_RIGHT, c_hyp, s_hyp);
    if (bk_fabs(hyp_c - hyp) > LEG_LIMIT_TOL_RAD) {
        bk_real dm = yaw_fit(rm, yaw_master, &hyp_rot[yaw_master], &target[yaw_master], &unsolvable);
        turn_yaw(&target[yaw_master], dm);
        flags[yaw_master] |= BK_IK_JOINT_LIMIT;
        if (bk_fabs(dm) > BK_IK_YAW_RESIDUAL_THRESHOLD_RAD || unsolvable)
            flags[yaw_master] |= BK_IK_YAW_RESIDUAL;
    }

    /* The other leg keeps its position and roll/pitch; its yaw turns by the residual. */
    other = 1 - yaw_master;
    residual = yaw_fit(rm, other, &hyp_rot[other], &target[other], &unsolvable);
    turn_yaw(&target[other], residual);
    if (bk_fabs(residual) > BK_IK_YAW_RESIDUAL_THRESHOLD_RAD || unsolvable)
        flags[other] |= BK_IK_YAW_RESIDUAL;
    if (unsolvable)
        flags[other] |= BK_IK_OUT_OF_REACH;

    /* The knees' limits are the same on the Nao: one minimum reach for both. */
    dmin[0] = leg_min_reach(rm, BK_J_L_KNEE_PITCH);
    dmin[1] = rm->joint_max[BK_J_R_KNEE_PITCH] == rm->joint_max[BK_J_L_KNEE_PITCH]
                  ? dmin[0] : leg_min_reach(rm, BK_J_R_KNEE_PITCH);
    for (side = 0; side < 2; ++side)
        flags[side] |= leg_solve(rm, side, &hyp_rot[side], dmin[side], &target[side], out[side]);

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
