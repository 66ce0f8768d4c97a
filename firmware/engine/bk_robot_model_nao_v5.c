/* bk_robot_model_nao_v5.c - Nao H25 V5 (the default model).
 *
 * Masses (kg) and COMs (m, in each link's URDF frame, zero posture, axes parallel to the
 * torso) are the [URDF] values of ros-naoqi/nao_robot naoV50_generated_urdf/nao.urdf, copied
 * to sim_host/models/source/naoV50.urdf, spelled exactly as there (grep finds them). The right
 * side's COMs are the URDF's own right-side values; they are the left ones with y negated.
 * The hand's open/close links (l_gripper, fingers: 2 mg placeholders) are left out; their mass
 * would change the total by 0.05 g. */
#include "bk_robot_model.h"
#include "bk_robot_model_nao_common.h"

const bk_robot_model bk_robot_nao_v5 = {
    .name = "nao_v5",
    BK_NAO_LENGTHS,
    BK_NAO_JOINT_MIN,
    BK_NAO_JOINT_MAX,
    BK_NAO_JOINT_MAX_SPEED,
    .link_mass = {
        [BK_LINK_TORSO] = BK_R(1.04956),        /* URDF torso */
        [BK_LINK_NECK] = BK_R(0.07842),         /* URDF Neck */
        [BK_LINK_HEAD] = BK_R(0.60533),         /* URDF Head */
        [BK_LINK_L_SHOULDER] = BK_R(0.09304),   /* URDF LShoulder */
        [BK_LINK_L_BICEP] = BK_R(0.15777),      /* URDF LBicep */
        [BK_LINK_L_ELBOW] = BK_R(0.06483),      /* URDF LElbow */
        [BK_LINK_L_FOREARM] = BK_R(0.07761),    /* URDF LForeArm */
        [BK_LINK_L_HAND] = BK_R(0.18533),       /* URDF l_wrist */
        [BK_LINK_L_PELVIS] = BK_R(0.06981),     /* URDF LPelvis */
        [BK_LINK_L_HIP] = BK_R(0.14053),        /* URDF LHip */
        [BK_LINK_L_THIGH] = BK_R(0.38968),      /* URDF LThigh */
        [BK_LINK_L_TIBIA] = BK_R(0.30142),      /* URDF LTibia */
        [BK_LINK_L_ANKLE_PITCH] = BK_R(0.13416),/* URDF LAnklePitch */
        [BK_LINK_L_FOOT] = BK_R(0.17184),       /* URDF l_ankle */
        [BK_LINK_R_PELVIS] = BK_R(0.06981),     /* URDF RPelvis */
        [BK_LINK_R_HIP] = BK_R(0.14053),        /* URDF RHip */
        [BK_LINK_R_THIGH] = BK_R(0.38968),      /* URDF RThigh */
        [BK_LINK_R_TIBIA] = BK_R(0.30142),      /* URDF RTibia */
        [BK_LINK_R_ANKLE_PITCH] = BK_R(0.13416),/* URDF RAnklePitch */
        [BK_LINK_R_FOOT] = BK_R(0.17184),       /* URDF r_ankle */
        [BK_LINK_R_SHOULDER] = BK_R(0.09304),   /* URDF RShoulder */
        [BK_LINK_R_BICEP] = BK_R(0.15777),      /* URDF RBicep */
        [BK_LINK_R_ELBOW] = BK_R(0.06483),      /* URDF RElbow */
        [BK_LINK_R_FOREARM] = BK_R(0.07761),    /* URDF RForeArm */
        [BK_LINK_R_HAND] = BK_R(0.18533)},      /* URDF r_wrist */
    BK_NAO_V5_LINK_COM,
    /* (derived) sum of link_mass = 5.30535 kg; NAO_FACTS.md rounds it to 5.3054 kg. */
    .total_mass = BK_R(5.30535)};
