/* bk_com.c - the centre of mass, equation 7 of the paper (after [16] there):
 * com = sum_i(part_i * m_i) / m_total, over the torso and the 24 moving bodies. */
#include "bk_kinematics.h"

#include <stddef.h>

bk_vec3 bk_com_eq7_links(const bk_robot_model *rm, const bk_vec3 link_com[BK_NUM_LINKS])
{
    bk_vec3 sum = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    bk_real m_total = BK_R(0.0);
    int i;
    if (rm == NULL || link_com == NULL)
        return sum;
    for (i = 0; i < BK_NUM_LINKS; ++i) {
        sum = bk_v3_add(sum, bk_v3_scale(link_com[i], rm->link_mass[i]));
        m_total += rm->link_mass[i];
    }
    /* m_total is summed here, not read from the table, so a table whose total_mass disagrees
     * with its links cannot skew the COM; a massless model has no COM (origin returned). */
    if (!(m_total > BK_EPS))
        return bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    return bk_v3_scale(sum, bk_div(BK_R(1.0), m_total));
}

bk_vec3 bk_com_eq7(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS])
{
    bk_fk_result fk;
    if (bk_fk(rm, q, &fk) != 0)
        return bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    return fk.com;
}

/* ------------------------------------------------------------------ eq. 7 without frames
 * The COM needs no body frame: write each chain's first mass moment from its tip inwards,
 * sigma_k = m_k c_k + M_{k+1} o_{k+1} + J_{k+1} sigma_{k+1} (in body k's frame; M the mass
 * from body k+1 to the tip, o and J the offset and the joint rotation of body k+1), and the
 * chain adds M_0 p_0 + R_0 sigma_0 at its first body. A joint then turns one vector (4
 * products) instead of a frame (12) and a body COM (9). Only the standing sole's frame is
 * still chained (bk_fk's numbers for it). Chains and offsets are bk_fk's (bk_fk.c). */
typedef struct {
    bk_real c, s;
} com_cs;

/* cos and sin of joint j, a non-finite reading taken as 0 (as bk_fk). */
static com_cs com_cs_of(const bk_real q[BK_NUM_JOINTS], int j)
{
    bk_real a = bk_is_sane(q[j]) ? q[j] : BK_R(0.0);
    com_cs r;
    r.c = bk_cos(a);
    r.s = bk_sin(a);
    return r;
}

/* m_i c_i: body i's first mass moment about its frame's origin (its axes). */
static bk_vec3 com_moment(const bk_robot_model *rm, int link)
{
    return bk_v3_scale(rm->link_com[link], rm->link_mass[link]);
}

/* The model's constant terms of the sums below (the header): the same expressions, in the same
 * order, as they stood inline in the sum, so the COM is bit for bit what it was. */
void bk_com_consts_init(bk_com_consts *k, const bk_robot_model *rm)
{
    bk_real m;
    int side, i;
    if (k == NULL)
        return;
    k->rm = rm;
    if (rm == NULL)
        return;
    k->m_total = BK_R(0.0);
    for (i = 0; i < BK_NUM_LINKS; ++i)
        k->m_total += rm->link_mass[i];
    k->torso = bk_v3_scale(bk_v3_add(bk_v3(BK_R(0.0), BK_R(0.0), rm->hip_offset_z), rm->link_com[BK_LINK_TORSO]),
                           rm->link_mass[BK_LINK_TORSO]);
    k->neck = com_moment(rm, BK_LINK_NECK);
    k->head = com_moment(rm, BK_LINK_HEAD);
    m = rm->link_mass[BK_LINK_NECK] + rm->link_mass[BK_LINK_HEAD];
    k->head_base = bk_v3_scale(bk_v3(BK_R(0.0), BK_R(0.0), rm->hip_offset_z + rm->neck_offset_z), m);
    for (side = 0; side < 2; ++side) {
        const int left = side == BK_FOOT_LEFT;
        const bk_real sy = left ? BK_R(1.0) : BK_R(-1.0);
        const int a = left ? BK_LINK_L_SHOULDER : BK_LINK_R_SHOULDER;
        const int g = left ? BK_LINK_L_PELVIS : BK_LINK_R_PELVIS;
        bk_vec3 *arm = k->arm[side], *leg = k->leg[side];
        /* Arm, tip inwards (bk_com_eq7_in_sole_k): wrist, elbow, bicep, shoulder. */
        arm[4] = com_moment(rm, a + 4);
        m = rm->link_mass[a + 4];
        arm[3] = bk_v3_add(com_moment(rm, a + 3), bk_v3(bk_mul(m, rm->lower_arm_length), BK_R(0.0), BK_R(0.0)));
        m += rm->link_mass[a + 3];
        arm[2] = com_moment(rm, a + 2);
        m += rm->link_mass[a + 2];
        arm[1] = bk_v3_add(com_moment(rm, a + 1),
                           bk_v3(bk_mul(m, rm->upper_arm_length), bk_mul(m, bk_mul(sy, rm->elbow_offset_y)), BK_R(0.0)));
        m += rm->link_mass[a + 1];
        arm[0] = com_moment(rm, a);
        m += rm->link_mass[a];
        k->arm_base[side] = bk_v3_scale(bk_v3(BK_R(0.0), bk_mul(sy, rm->shoulder_offset_y),
                                              rm->hip_offset_z + rm->shoulder_offset_z), m);
        /* Leg, tip inwards: foot, ankle pitch, tibia, thigh, hip, pelvis. */
        leg[5] = com_moment(rm, g + 5);
        m = rm->link_mass[g + 5];
        leg[4] = com_moment(rm, g + 4);
        m += rm->link_mass[g + 4];
        leg[3] = bk_v3_add(com_moment(rm, g + 3), bk_v3(BK_R(0.0), BK_R(0.0), -bk_mul(m, rm->tibia_length)));
        m += rm->link_mass[g + 3];
        leg[2] = bk_v3_add(com_moment(rm, g + 2), bk_v3(BK_R(0.0), BK_R(0.0), -bk_mul(m, rm->thigh_length)));
        m += rm->link_mass[g + 2];
        leg[1] = com_moment(rm, g + 1);
        m += rm->link_mass[g + 1];
        leg[0] = com_moment(rm, g);
        m += rm->link_mass[g];
        k->hip[side] = bk_v3(BK_R(0.0), bk_mul(sy, rm->hip_offset_y), BK_R(0.0));
        k->leg_base[side] = bk_v3_scale(k->hip[side], m);
    }
}

bk_vec3 bk_com_eq7_in_sole(const bk_robot_model *rm, const bk_real q[BK_NUM_JOINTS], int foot)
{
    bk_com_consts k;
    if (rm == NULL || q == NULL)
        return bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    bk_com_consts_init(&k, rm);
    return bk_com_eq7_in_sole_k(&k, q, foot);
}

bk_vec3 bk_com_eq7_in_sole_k(const bk_com_consts *k, const bk_real q[BK_NUM_JOINTS], int foot)
{
    const bk_robot_model *rm = k != NULL ? k->rm : NULL;
    bk_vec3 sum, sig, com = bk_v3(BK_R(0.0), BK_R(0.0), BK_R(0.0));
    bk_pose sole;
    com_cs cs[5], cs_hyp;
    int side, i;
    if (rm == NULL || q == NULL)
        return com;
    foot = foot == BK_FOOT_RIGHT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
    sole.pos = com;
    sole.rot = bk_m3_identity();

    /* Torso (frame: HipOffsetZ above the hips, torso axes). */
    sum = k->torso;

    cs_hyp = com_cs_of(q, BK_J_HIP_YAW_PITCH); /* both pelvises turn by it */

    /* Head: neck (HeadYaw about z), head (HeadPitch about y, no offset). */
    cs[0] = com_cs_of(q, BK_J_HEAD_YAW);
    cs[1] = com_cs_of(q, BK_J_HEAD_PITCH);
    sig = bk_v3_add(k->neck, bk_rot_y_cs_v3(cs[1].c, cs[1].s, k->head));
    sum = bk_v3_add(sum, bk_v3_add(k->head_base, bk_rot_z_cs_v3(cs[0].c, cs[0].s, sig)));

    for (side = 0; side < 2; ++side) {
        const int left = side == BK_FOOT_LEFT;
        const int j_sp = left ? BK_J_L_SHOULDER_PITCH : BK_J_R_SHOULDER_PITCH;
        const int j_hr = left ? BK_J_L_HIP_ROLL : BK_J_R_HIP_ROLL;
        const bk_vec3 *arm = k->arm[side], *leg = k->leg[side];
        bk_mat3 hyp;

        /* Arm, tip inwards: wrist (WristYaw x, LowerArmLength along x from the elbow), elbow
         * (ElbowRoll z), bicep (ElbowYaw x, at (UpperArmLength, ElbowOffsetY, 0)), shoulder
         * (ShoulderRoll z), ShoulderPitch y at the shoulder. */
        for (i = 0; i < 5; ++i)
            cs[i] = com_cs_of(q, j_sp + i);
        sig = bk_v3_add(arm[3], bk_rot_x_cs_v3(cs[4].c, cs[4].s, arm[4]));
        sig = bk_v3_add(arm[2], bk_rot_z_cs_v3(cs[3].c, cs[3].s, sig));
        sig = bk_v3_add(arm[1], bk_rot_x_cs_v3(cs[2].c, cs[2].s, sig));
        sig = bk_v3_add(arm[0], bk_rot_z_cs_v3(cs[1].c, cs[1].s, sig));
        sum = bk_v3_add(sum, bk_v3_add(k->arm_base[side], bk_rot_y_cs_v3(cs[0].c, cs[0].s, sig)));

        /* Leg, tip inwards: foot (AnkleRoll x), ankle pitch (AnklePitch y, TibiaLength below
         * the knee), tibia (KneePitch y, ThighLength below the hip), thigh (HipPitch y), hip
         * (HipRoll x), pelvis (HipYawPitch) at the hip. */
        for (i = 0; i < 5; ++i)
            cs[i] = com_cs_of(q, j_hr + i);
        sig = bk_v3_add(leg[4], bk_rot_x_cs_v3(cs[4].c, cs[4].s, leg[5]));
        sig = bk_v3_add(leg[3], bk_rot_y_cs_v3(cs[3].c, cs[3].s, sig));
        sig = bk_v3_add(leg[2], bk_rot_y_cs_v3(cs[2].c, cs[2].s, sig));
        sig = bk_v3_add(leg[1], bk_rot_y_cs_v3(cs[1].c, cs[1].s, sig));
        sig = bk_v3_add(leg[0], bk_rot_x_cs_v3(cs[0].c, cs[0].s, sig));
        hyp = bk_hip_yaw_pitch_rot_cs(side, cs_hyp.c, cs_hyp.s);
        sum = bk_v3_add(sum, bk_v3_add(k->leg_base[side], bk_m3_mul_v3(&hyp, sig)));

        if (side == foot) {
            /* The sole frame outwards, as bk_fk chains it. */
            bk_mat3 r = bk_m3_mul_rot_x_cs(&hyp, cs[0].c, cs[0].s);
            bk_vec3 p;
            r = bk_m3_mul_rot_y_cs(&r, cs[1].c, cs[1].s);
            p = bk_v3_add(k->hip[side], bk_m3_mul_v3_z(&r, -rm->thigh_length));
            r = bk_m3_mul_rot_y_cs(&r, cs[2].c, cs[2].s);
            p = bk_v3_add(p, bk_m3_mul_v3_z(&r, -rm->tibia_length));
            r = bk_m3_mul_rot_y_cs(&r, cs[3].c, cs[3].s);
            r = bk_m3_mul_rot_x_cs(&r, cs[4].c, cs[4].s);
            sole.rot = r;
            sole.pos = bk_v3_add(p, bk_m3_mul_v3_z(&r, -rm->foot_height));
        }
    }
    /* As bk_com_eq7_links: a massless model has no COM (the origin). */
    if (k->m_total > BK_EPS)
        com = bk_v3_scale(sum, bk_div(BK_R(1.0), k->m_total));
    return bk_point_in_sole(&sole, com);
}

bk_vec3 bk_point_in_sole(const bk_pose *sole, bk_vec3 p_robot)
{
    if (sole == NULL)
        return p_robot;
    /* The sole frame's rotation maps sole to robot coordinates; its transpose goes back. */
    return bk_m3_tmul_v3(&sole->rot, bk_v3_sub(p_robot, sole->pos));
}
