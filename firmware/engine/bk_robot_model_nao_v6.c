/* bk_robot_model_nao_v6.c - Nao H25 V6 (the LoLA robot).
 *
 * docs/NAO_FACTS.md (from Aldebaran's V6 masses page [AL] and the naoV50 URDF [URDF]): "V6:
 * head 0.65973 kg COM (1.09, 1.46, 57.19) mm, other links as V5"; joints, lengths and limits
 * as V5 (LoLA's joint list is the V5's: docs/robot.md "LoLA"). Every other number is the V5's
 * (bk_robot_model_nao_v5.c), marked "as V5". */
#include "bk_robot_model.h"
#include "bk_robot_model_nao_common.h"

const bk_robot_model bk_robot_nao_v6 = {
    .name = "nao_v6",
    BK_NAO_LENGTHS,
    BK_NAO_JOINT_MIN,
    BK_NAO_JOINT_MAX,
    BK_NAO_JOINT_MAX_SPEED,
    .link_mass = {
        [BK_LINK_TORSO] = BK_R(1.04956),        /* as V5: URDF torso */
        [BK_LINK_NECK] = BK_R(0.07842),         /* as V5: URDF Neck */
        [BK_LINK_HEAD] = BK_R(0.65973),         /* NAO_FACTS V6 head */
        [BK_LINK_L_SHOULDER] = BK_R(0.09304),   /* as V5: URDF LShoulder */
        [BK_LINK_L_BICEP] = BK_R(0.15777),      /* as V5: URDF LBicep */
        [BK_LINK_L_ELBOW] = BK_R(0.06483),      /* as V5: URDF LElbow */
        [BK_LINK_L_FOREARM] = BK_R(0.07761),    /* as V5: URDF LForeArm */
        [BK_LINK_L_HAND] = BK_R(0.18533),       /* as V5: URDF l_wrist */
        [BK_LINK_L_PELVIS] = BK_R(0.06981),     /* as V5: URDF LPelvis */
        [BK_LINK_L_HIP] = BK_R(0.14053),        /* as V5: URDF LHip */
        [BK_LINK_L_THIGH] = BK_R(0.38968),      /* as V5: URDF LThigh */
        [BK_LINK_L_TIBIA] = BK_R(0.30142),      /* as V5: URDF LTibia */
        [BK_LINK_L_ANKLE_PITCH] = BK_R(0.13416),/* as V5: URDF LAnklePitch */
        [BK_LINK_L_FOOT] = BK_R(0.17184),       /* as V5: URDF l_ankle */
        [BK_LINK_R_PELVIS] = BK_R(0.06981),     /* as V5: URDF RPelvis */
        [BK_LINK_R_HIP] = BK_R(0.14053),        /* as V5: URDF RHip */
        [BK_LINK_R_THIGH] = BK_R(0.38968),      /* as V5: URDF RThigh */
        [BK_LINK_R_TIBIA] = BK_R(0.30142),      /* as V5: URDF RTibia */
        [BK_LINK_R_ANKLE_PITCH] = BK_R(0.13416),/* as V5: URDF RAnklePitch */
        [BK_LINK_R_FOOT] = BK_R(0.17184),       /* as V5: URDF r_ankle */
        [BK_LINK_R_SHOULDER] = BK_R(0.09304),   /* as V5: URDF RShoulder */
        [BK_LINK_R_BICEP] = BK_R(0.15777),      /* as V5: URDF RBicep */
        [BK_LINK_R_ELBOW] = BK_R(0.06483),      /* as V5: URDF RElbow */
        [BK_LINK_R_FOREARM] = BK_R(0.07761),    /* as V5: URDF RForeArm */
        [BK_LINK_R_HAND] = BK_R(0.18533)},      /* as V5: URDF r_wrist */
    /* COMs: V5's, the head's from NAO_FACTS.md V6 (1.09, 1.46, 57.19) mm. */
    BK_NAO_LINK_COM_HEAD(BK_R(0.00109), BK_R(0.00146), BK_R(0.05719)),
    /* (derived) sum of link_mass = 5.30535 - 0.60533 + 0.65973 = 5.35975 kg. */
    .total_mass = BK_R(5.35975)};
