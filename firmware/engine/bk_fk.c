/* bk_fk.c - forward kinematics of the Nao: every body's frame, both soles, both hands and the
 * whole-body COM, in the robot frame (hip midpoint, torso axes; see bk_kinematics.h).
 *
 * The chain is the URDF's (sim_host/models/source/naoV50.urdf): each joint rotates its child
 * link about a fixed axis at the joint origin, all link frames parallel to the torso in the
 * zero posture. Axes: HeadYaw z, HeadPitch y, ShoulderPitch y, ShoulderRoll z, ElbowYaw x,
 * ElbowRoll z, WristYaw x, HipYawPitch (0, 1, -/+1)/sqrt2 (left/right), HipRoll x, HipPitch y,
 * KneePitch y, AnklePitch y, AnkleRoll x. */
#include "bk_kinematics.h"

#include <stddef.h>

/* A link frame: origin and orientation in the robot frame. */
typedef struct {
    bk_vec3 p;
    bk_mat3 r;
} fk_frame;

static bk_real angle_or_zero(const bk_real q[BK_NUM_JOINTS], int j)
{
    return bk_is_sane(q[j]) ? q[j] : BK_R(0.0);
}

/* Offsets along the chain: p + R (x, 0, 0), p + R (0, 0, z), p + R (x, y, 0). Every offset of
 * the Nao chain has zero components; bk_m3_mul_v3 would multiply them and add the products
 * for nothing (and the float compiler may not drop x * 0: NaN, -0). bk_m3_mul_v3_* (bk_vec3.h)
 * leave them out with the same rounding, so the frames are those of the full product. */
static bk_vec3 fk_move_x(const fk_frame *f, bk_real x) { return bk_v3_add(f->p, bk_m3_mul_v3_x(&f->r, x)); }
static bk_vec3 fk_move_z(const fk_frame *f, bk_real z) { return bk_v3_add(f->p, bk_m3_mul_v3_z(&f->r, z)); }
static bk_vec3 fk_move_xy(const fk_frame *f, bk_real x, bk_real y)
{
    return bk_v3_add(f->p, bk_m3_mul_v3_xy(&f->r, x, y));
}

/* Child frames: translate by an offset (parent axes; done by the caller with fk_move_*, or
 * none), then rotate about one axis of the parent-aligned joint frame (bk_m3_mul_rot_*). */
static fk_frame fk_child_x(const fk_frame *parent, bk_vec3 p, bk_real angle)
{
    fk_frame c;
    c.p = p;
    c.r = bk_m3_mul_rot_x(&parent->r, angle);
    return c;
}
static fk_frame fk_child_y(const fk_frame *parent, bk_vec3 p, bk_real angle)
{
    fk_frame c;
    c.p = p;
    c.r = bk_m3_mul_rot_y(&parent->r, angle);
    return c;
}
static fk_frame fk_child_z(const fk_frame *parent, bk_vec3 p, bk_real angle)
{
    fk_frame c;
    c.p = p;
    c.r = bk_m3_mul_rot_z(&parent->r, angle);
    return c;
}

bk_mat3 bk_hip_yaw_pitch_rot(int side, bk_real q)
{
    return bk_hip_yaw_pitch_rot_cs(side, bk_cos(q), bk_sin(q));
}

bk_mat3 bk_hip_yaw_pitch_rot_cs(int side, bk_real c, bk_real s)
{
    /* Rotation by q about the URDF axis a = (0, 1/sqrt2, -1/sqrt2) (left) or (0, 1/sqrt2,
     * 1/sqrt2) (right), by Rodrigues' formula R = cos q I + (1 - cos q) a a^T + sin q [a]x,
     * written out (a_x = 0, a_y^2 = a_z^2 = 1/2, a_y a_z = -/+1/2). */
    const bk_real h = BK_R(0.70710678118654752);
    bk_real k = bk_mul(BK_R(0.5), BK_R(1.0) - c);
    bk_real az = side == BK_FOOT_LEFT ? -h : h, ayz = side == BK_FOOT_LEFT ? -k : k;
    bk_mat3 r;
    r.m[0][0] = c;
    r.m[0][1] = -bk_mul(s, az);
    r.m[0][2] = bk_mul(s, h);
    r.m[1][0] = bk_mul(s, az);
    r.m[1][1] = c + k;
    r.m[1][2] = ayz;
    r.m[2][0] = -bk_mul(s, h);
    r.m[2][1] = ayz;
    r.m[2][2] = c + k;
    return r;
}

/* One leg: pelvis, hip, thigh, tibia, ankle pitch, foot (g[0..5]); the sole point is
 * FootHeight below the ankle along the foot's own -z. Shared by fk_frames and bk_fk_soles, so
 * both give the same numbers. */
static void fk_leg(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], int side, bk_real c_hyp,
                   bk_real s_hyp, fk_frame g[6], bk_pose *sole)
{
    const bk_real sy = side == BK_FOOT_LEFT ? BK_R(1.0) : BK_R(-1.0);
    const int j_hr = side == BK_FOOT_LEFT ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
    g[0].p = bk_v3(BK_R(0.0), bk_mul(sy, rm->hip_offset_y), BK_R(0.0));
    g[0].r = bk_hip_yaw_pitch_rot_cs(side, c_hyp, s_hyp);
    g[1] = fk_child_x(&g[0], g[0].p, angle_or_zero(q, j_hr));
    g[2] = fk_child_y(&g[1], g[1].p, angle_or_zero(q, j_hr + 1));
    g[3] = fk_child_y(&g[2], fk_move_z(&g[2], -rm->thigh_length), angle_or_zero(q, j_hr + 2));
    g[4] = fk_child_y(&g[3], fk_move_z(&g[3], -rm->tibia_length), angle_or_zero(q, j_hr + 3));
    g[5] = fk_child_x(&g[4], g[4].p, angle_or_zero(q, j_hr + 4));
    sole->rot = g[5].r;
    sole->pos = fk_move_z(&g[5], -rm->foot_height);
}

/* Head, arms and legs; link_frame[i] is body i's frame, sole/hand points as documented.
 * The torso's rotation is the identity: its children's frames are their offsets and joint
 * rotations themselves (the same numbers the products with I would give). */
static void fk_frames(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS],
                      fk_frame link_frame[BK_NUM_LINKS], bk_pose sole[2], bk_vec3 hand[2])
{
    fk_frame torso, *neck = &link_frame[BK_LINK_NECK];
    const bk_real hyp = angle_or_zero(q, BK_J_HIP_YAW_PITCH), c_hyp = bk_cos(hyp), s_hyp = bk_sin(hyp);
    int side;

    torso.p = bk_v3(BK_R(0.0), BK_R(0.0), rm->hip_offset_z); /* torso origin above the hips */
    torso.r = bk_m3_identity();
    link_frame[BK_LINK_TORSO] = torso;

    neck->p = bk_v3(BK_R(0.0), BK_R(0.0), rm->hip_offset_z + rm->neck_offset_z);
    neck->r = bk_m3_rot_z(angle_or_zero(q, BK_J_HEAD_YAW));
    link_frame[BK_LINK_HEAD] = fk_child_y(neck, neck->p, angle_or_zero(q, BK_J_HEAD_PITCH));

    for (side = 0; side < 2; ++side) {
        /* Left/right differ by the sign of every y offset and by their joint indices. */
        const int left = side == BK_FOOT_LEFT;
        const bk_real sy = left ? BK_R(1.0) : BK_R(-1.0);
        const int j_sp = left ? BK_J_L_SHOULDER_PITCH : BK_J_R_SHOULDER_PITCH;
        const int l_arm = left ? BK_LINK_L_SHOULDER : BK_LINK_R_SHOULDER;
        const int l_leg = left ? BK_LINK_L_PELVIS : BK_LINK_R_PELVIS;
        fk_frame *a = &link_frame[l_arm], *g = &link_frame[l_leg];

        /* Arm: shoulder, bicep, elbow, forearm, wrist (= BK_LINK_*_HAND). */
        a[0].p = bk_v3(BK_R(0.0), bk_mul(sy, rm->shoulder_offset_y), rm->hip_offset_z + rm->shoulder_offset_z);
        a[0].r = bk_m3_rot_y(angle_or_zero(q, j_sp));
        a[1] = fk_child_z(&a[0], a[0].p, angle_or_zero(q, j_sp + 1));
        a[2] = fk_child_x(&a[1], fk_move_xy(&a[1], rm->upper_arm_length, bk_mul(sy, rm->elbow_offset_y)), angle_or_zero(q, j_sp + 2));
        a[3] = fk_child_z(&a[2], a[2].p, angle_or_zero(q, j_sp + 3));
        a[4] = fk_child_x(&a[3], fk_move_x(&a[3], rm->lower_arm_length), angle_or_zero(q, j_sp + 4));
        /* Hand point: HandOffsetX along the wrist axis (on the WristYaw axis, see header). */
        hand[side] = fk_move_x(&a[4], rm->hand_offset_x);

        fk_leg(rm, q, side, c_hyp, s_hyp, g, &sole[side]);
    }
}

int bk_fk_soles(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], bk_pose sole[2])
{
    const bk_real hyp = rm != NULL && q != NULL ? angle_or_zero(q, BK_J_HIP_YAW_PITCH) : BK_R(0.0);
    const bk_real c_hyp = bk_cos(hyp), s_hyp = bk_sin(hyp);
    int side;
    if (rm == NULL || q == NULL || sole == NULL)
        return -1;
    for (side = 0; side < 2; ++side) {
        fk_frame g[6];
        fk_leg(rm, q, side, c_hyp, s_hyp, g, &sole[side]);
    }
    return 0;
}

void bk_fk_sole_corners(const bk_robot_model *rm, int f, const bk_pose *p, const bk_pose *ref,
                        bk_vec3 out[4])
{
    /* +y is the foot's left: the outer side of the left foot, the inner side of the right */
    const bk_real left = f == BK_FOOT_LEFT ? rm->sole_outer : rm->sole_inner;
    const bk_real right = f == BK_FOOT_LEFT ? rm->sole_inner : rm->sole_outer;
    const bk_vec3 local[4] = {{rm->sole_front, left, BK_R(0.0)}, {rm->sole_front, -right, BK_R(0.0)},
                              {-rm->sole_back, -right, BK_R(0.0)}, {-rm->sole_back, left, BK_R(0.0)}};
    int k;
    for (k = 0; k < 4; ++k) {
        const bk_vec3 w = bk_v3_add(p->pos, bk_m3_mul_v3(&p->rot, local[k]));
        out[k] = bk_m3_tmul_v3(&ref->rot, bk_v3_sub(w, ref->pos));
    }
}

int bk_fk(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], bk_fk_result *out)
{
    fk_frame frame[BK_NUM_LINKS];
    int i;
    if (rm == NULL || q == NULL || out == NULL)
        return -1;
    fk_frames(rm, q, frame, out->sole, out->hand);
    for (i = 0; i < BK_NUM_LINKS; ++i)
        out->link_com[i] = bk_v3_add(frame[i].p, bk_m3_mul_v3(&frame[i].r, rm->link_com[i]));
    out->com = bk_com_eq7_links(rm, out->link_com);
    return 0;
}
