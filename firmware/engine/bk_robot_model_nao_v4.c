/* bk_robot_model_nao_v4.c - Nao H25 V4.
 *
 * [URDF4] ros-naoqi/nao_robot naoV40_generated_urdf/nao.urdf: joints, lengths and limits equal
 * to V5; link COMs equal to V5 (checked for Neck, Head, LPelvis .. l_ankle); masses differ for
 * Neck 0.06442, Hip 0.13053, Tibia 0.29142, Foot (l_ankle) 0.16184 [URDF4, NAO_FACTS.md] and
 * Shoulder 0.07504 [NAO_FACTS.md]. The other masses are V5's (NAO_FACTS.md "V4 vs V5"); the
 * sum then matches the 5.1954 kg NAO_FACTS gives for V4. */
#include "bk_robot_model.h"
#include "bk_robot_model_nao_common.h"

const bk_robot_model bk_robot_nao_v4 = {
    .name = "nao_v4",
    BK_NAO_LENGTHS,
    BK_NAO_JOINT_MIN,
    BK_NAO_JOINT_MAX,
    BK_NAO_JOINT_MAX_SPEED,
    .link_mass = {
        [BK_LINK_TORSO] = BK_R(1.04956),        /* as V5 */
        [BK_LINK_NECK] = BK_R(0.06442),         /* URDF4 Neck */
        [BK_LINK_HEAD] = BK_R(0.60533),         /* URDF4 Head */
        [BK_LINK_L_SHOULDER] = BK_R(0.07504),   /* NAO_FACTS V4 shoulder */
        [BK_LINK_L_BICEP] = BK_R(0.15777),      /* as V5 */
        [BK_LINK_L_ELBOW] = BK_R(0.06483),      /* as V5 */
        [BK_LINK_L_FOREARM] = BK_R(0.07761),    /* as V5 */
        [BK_LINK_L_HAND] = BK_R(0.18533),       /* as V5 */
        [BK_LINK_L_PELVIS] = BK_R(0.06981),     /* URDF4 LPelvis */
        [BK_LINK_L_HIP] = BK_R(0.13053),        /* URDF4 LHip */
        [BK_LINK_L_THIGH] = BK_R(0.38968),      /* URDF4 LThigh */
        [BK_LINK_L_TIBIA] = BK_R(0.29142),      /* URDF4 LTibia */
        [BK_LINK_L_ANKLE_PITCH] = BK_R(0.13416),/* URDF4 LAnklePitch */
        [BK_LINK_L_FOOT] = BK_R(0.16184),       /* URDF4 l_ankle */
        [BK_LINK_R_PELVIS] = BK_R(0.06981),     /* URDF4 RPelvis */
        [BK_LINK_R_HIP] = BK_R(0.13053),        /* URDF4 RHip */
        [BK_LINK_R_THIGH] = BK_R(0.38968),      /* URDF4 RThigh */
        [BK_LINK_R_TIBIA] = BK_R(0.29142),      /* mirror of URDF4 LTibia */
        [BK_LINK_R_ANKLE_PITCH] = BK_R(0.13416),/* mirror of URDF4 LAnklePitch */
        [BK_LINK_R_FOOT] = BK_R(0.16184),       /* mirror of URDF4 l_ankle */
        [BK_LINK_R_SHOULDER] = BK_R(0.07504),   /* NAO_FACTS V4 shoulder */
        [BK_LINK_R_BICEP] = BK_R(0.15777),      /* as V5 */
        [BK_LINK_R_ELBOW] = BK_R(0.06483),      /* as V5 */
        [BK_LINK_R_FOREARM] = BK_R(0.07761),    /* as V5 */
        [BK_LINK_R_HAND] = BK_R(0.18533)},      /* as V5 */
    /* COMs: V5's values (equal in URDF4 where checked). */
    BK_NAO_V5_LINK_COM,
    /* (derived) sum of link_mass = 5.19535 kg; NAO_FACTS.md: 5.1954 kg. */
    .total_mass = BK_R(5.19535)};
