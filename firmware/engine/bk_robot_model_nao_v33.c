/* bk_robot_model_nao_v33.c - Nao H25 V3.3 (the robot of the paper's era).
 *
 * [URDF33] ros-naoqi/nao_robot naoV33_generated_urdf/nao.urdf (robot NaoH25V33): every mass
 * and COM below is spelled as there; its right side is the left with y negated (checked for
 * every link). Lengths and joint limits equal V4/V5 (same URDF values; NAO_FACTS.md "V3.3:
 * joints as V4"). The sum, 5.00591 kg, matches NAO_FACTS.md's 5.0060 kg. */
#include "bk_robot_model.h"
#include "bk_robot_model_nao_common.h"

const bk_robot_model bk_robot_nao_v33 = {
    .name = "nao_v33",
    BK_NAO_LENGTHS,
    BK_NAO_JOINT_MIN,
    BK_NAO_JOINT_MAX,
    BK_NAO_JOINT_MAX_SPEED,
    .link_mass = {
        [BK_LINK_TORSO] = BK_R(1.03948),        /* URDF33 torso */
        [BK_LINK_NECK] = BK_R(0.0593),          /* URDF33 Neck */
        [BK_LINK_HEAD] = BK_R(0.52065),         /* URDF33 Head */
        [BK_LINK_L_SHOULDER] = BK_R(0.06996),   /* URDF33 LShoulder */
        [BK_LINK_L_BICEP] = BK_R(0.12309),      /* URDF33 LBicep */
        [BK_LINK_L_ELBOW] = BK_R(0.05971),      /* URDF33 LElbow */
        [BK_LINK_L_FOREARM] = BK_R(0.07724),    /* URDF33 LForeArm */
        [BK_LINK_L_HAND] = BK_R(0.16653),       /* URDF33 l_wrist */
        [BK_LINK_L_PELVIS] = BK_R(0.07117),     /* URDF33 LPelvis */
        [BK_LINK_L_HIP] = BK_R(0.1353),         /* URDF33 LHip */
        [BK_LINK_L_THIGH] = BK_R(0.39798),      /* URDF33 LThigh */
        [BK_LINK_L_TIBIA] = BK_R(0.29159),      /* URDF33 LTibia */
        [BK_LINK_L_ANKLE_PITCH] = BK_R(0.13892),/* URDF33 LAnklePitch */
        [BK_LINK_L_FOOT] = BK_R(0.16175),       /* URDF33 l_ankle */
        [BK_LINK_R_PELVIS] = BK_R(0.07117),     /* URDF33 RPelvis */
        [BK_LINK_R_HIP] = BK_R(0.1353),         /* URDF33 RHip */
        [BK_LINK_R_THIGH] = BK_R(0.39798),      /* URDF33 RThigh */
        [BK_LINK_R_TIBIA] = BK_R(0.29159),      /* URDF33 RTibia */
        [BK_LINK_R_ANKLE_PITCH] = BK_R(0.13892),/* URDF33 RAnklePitch */
        [BK_LINK_R_FOOT] = BK_R(0.16175),       /* URDF33 r_ankle */
        [BK_LINK_R_SHOULDER] = BK_R(0.06996),   /* URDF33 RShoulder */
        [BK_LINK_R_BICEP] = BK_R(0.12309),      /* URDF33 RBicep */
        [BK_LINK_R_ELBOW] = BK_R(0.05971),      /* URDF33 RElbow */
        [BK_LINK_R_FOREARM] = BK_R(0.07724),    /* URDF33 RForeArm */
        [BK_LINK_R_HAND] = BK_R(0.16653)},      /* URDF33 r_wrist */
    .link_com = {
        [BK_LINK_TORSO] = {BK_R(-0.00415), BK_R(0.0), BK_R(0.04258)},
        [BK_LINK_NECK] = {BK_R(-2e-05), BK_R(0.0), BK_R(-0.02556)},
        [BK_LINK_HEAD] = {BK_R(0.0012), BK_R(0.0), BK_R(0.05353)},
        [BK_LINK_L_SHOULDER] = {BK_R(-0.00178), BK_R(-0.02496), BK_R(0.00018)},
        [BK_LINK_L_BICEP] = {BK_R(0.01885), BK_R(0.00577), BK_R(0.00065)},
        [BK_LINK_L_ELBOW] = {BK_R(-0.0256), BK_R(-1e-05), BK_R(-0.00019)},
        [BK_LINK_L_FOREARM] = {BK_R(0.02556), BK_R(0.00273), BK_R(0.00096)},
        [BK_LINK_L_HAND] = {BK_R(0.0318), BK_R(0.00083), BK_R(0.00477)},
        [BK_LINK_L_PELVIS] = {BK_R(-0.00766), BK_R(-0.012), BK_R(0.02717)},
        [BK_LINK_L_HIP] = {BK_R(-0.01649), BK_R(0.00029), BK_R(-0.00475)},
        [BK_LINK_L_THIGH] = {BK_R(0.00131), BK_R(0.00201), BK_R(-0.05386)},
        [BK_LINK_L_TIBIA] = {BK_R(0.00422), BK_R(0.00252), BK_R(-0.04868)},
        [BK_LINK_L_ANKLE_PITCH] = {BK_R(0.00142), BK_R(0.00028), BK_R(0.00638)},
        [BK_LINK_L_FOOT] = {BK_R(0.0254), BK_R(0.00332), BK_R(-0.03241)},
        [BK_LINK_R_PELVIS] = {BK_R(-0.00766), BK_R(0.012), BK_R(0.02717)},
        [BK_LINK_R_HIP] = {BK_R(-0.01649), BK_R(-0.00029), BK_R(-0.00475)},
        [BK_LINK_R_THIGH] = {BK_R(0.00131), BK_R(-0.00201), BK_R(-0.05386)},
        [BK_LINK_R_TIBIA] = {BK_R(0.00422), BK_R(-0.00252), BK_R(-0.04868)},
        [BK_LINK_R_ANKLE_PITCH] = {BK_R(0.00142), BK_R(-0.00028), BK_R(0.00638)},
        [BK_LINK_R_FOOT] = {BK_R(0.0254), BK_R(-0.00332), BK_R(-0.03241)},
        [BK_LINK_R_SHOULDER] = {BK_R(-0.00178), BK_R(0.02496), BK_R(0.00018)},
        [BK_LINK_R_BICEP] = {BK_R(0.01885), BK_R(-0.00577), BK_R(0.00065)},
        [BK_LINK_R_ELBOW] = {BK_R(-0.0256), BK_R(1e-05), BK_R(-0.00019)},
        [BK_LINK_R_FOREARM] = {BK_R(0.02556), BK_R(-0.00273), BK_R(0.00096)},
        [BK_LINK_R_HAND] = {BK_R(0.0318), BK_R(-0.00083), BK_R(0.00477)}},
    /* (derived) sum of link_mass = 5.00591 kg; NAO_FACTS.md: 5.0060 kg. */
    .total_mass = BK_R(5.00591)};
