/* bk_robot_model_nao_common.h - numbers shared by every Nao variant from V3.3 on (private to the
 * bk_robot_model_nao_*.c tables): link lengths, joint limits and joint speeds.
 *
 * Sources: [AL] Aldebaran "links" pages (V3.3+ lengths, same in B-Human and NaoTH),
 * [URDF] ros-naoqi/nao_robot naoV50/naoV40/naoV33 generated URDFs (limits are equal in all
 * three, and equal in degrees to [AL] and B-Human's jointLimits.cfg), copied in
 * docs/NAO_FACTS.md and sim_host/models/source/naoV50.urdf. Metres, radians, rad/s. */
#ifndef BK_ROBOT_MODEL_NAO_COMMON_H
#define BK_ROBOT_MODEL_NAO_COMMON_H

/* Lengths [AL], mm in the comments, m in the table. */
#define BK_NAO_LENGTHS \
    .neck_offset_z = BK_R(0.1265),      /* NeckOffsetZ 126.5 [AL]; URDF HeadYaw origin z */ \
    .shoulder_offset_y = BK_R(0.098),   /* ShoulderOffsetY 98 [AL]; URDF LShoulderPitch y */ \
    .shoulder_offset_z = BK_R(0.100),   /* ShoulderOffsetZ 100 [AL]; URDF LShoulderPitch z */ \
    .upper_arm_length = BK_R(0.105),    /* UpperArmLength 105 [AL]; URDF LElbowYaw x */ \
    .elbow_offset_y = BK_R(0.015),      /* ElbowOffsetY 15 [AL]; URDF LElbowYaw y */ \
    .lower_arm_length = BK_R(0.05595),  /* LowerArmLength 55.95 [AL]; URDF LWristYaw x */ \
    .hand_offset_x = BK_R(0.05775),     /* HandOffsetX 57.75 [AL]; URDF LHand x */ \
    .hand_offset_z = BK_R(0.01231),     /* HandOffsetZ 12.31 [AL]; URDF LHand -z (RHand: 12.13) */ \
    .hip_offset_y = BK_R(0.050),        /* HipOffsetY 50 [AL]; URDF LHipYawPitch y */ \
    .hip_offset_z = BK_R(0.085),        /* HipOffsetZ 85 [AL]; URDF LHipYawPitch -z */ \
    .thigh_length = BK_R(0.100),        /* ThighLength 100 [AL]; URDF LKneePitch -z */ \
    .tibia_length = BK_R(0.1029),       /* TibiaLength 102.9 [AL]; URDF LAnklePitch -z */ \
    .foot_height = BK_R(0.04519),       /* FootHeight 45.19 [AL] (URDF sole 45.11 = V3.2) */ \
    /* Sole outline from the sole point (NAO_FACTS.md, B-Human's foot dimensions), mm: */ \
    .sole_front = BK_R(0.114),          /* toe 114 */ \
    .sole_back = BK_R(0.048),           /* heel 48 */ \
    .sole_inner = BK_R(0.038),          /* inner side 38 */ \
    .sole_outer = BK_R(0.048)           /* outer side 48 */

/* Joint limits, rad [URDF <limit lower upper>], LoLA order. The right side is not a plain
 * mirror for HipRoll, AnklePitch, AnkleRoll, ShoulderRoll and ElbowRoll: URDF values as given. */
#define BK_NAO_JOINT_MIN \
    .joint_min = { \
        [BK_J_HEAD_YAW] = BK_R(-2.08567), [BK_J_HEAD_PITCH] = BK_R(-0.671952), \
        [BK_J_L_SHOULDER_PITCH] = BK_R(-2.08567), [BK_J_L_SHOULDER_ROLL] = BK_R(-0.314159), \
        [BK_J_L_ELBOW_YAW] = BK_R(-2.08567), [BK_J_L_ELBOW_ROLL] = BK_R(-1.54462), \
        [BK_J_L_WRIST_YAW] = BK_R(-1.82387), [BK_J_HIP_YAW_PITCH] = BK_R(-1.14529), \
        [BK_J_L_HIP_ROLL] = BK_R(-0.379435), [BK_J_L_HIP_PITCH] = BK_R(-1.53589), \
        [BK_J_L_KNEE_PITCH] = BK_R(-0.0923279), [BK_J_L_ANKLE_PITCH] = BK_R(-1.18944), \
        [BK_J_L_ANKLE_ROLL] = BK_R(-0.397761), [BK_J_R_HIP_ROLL] = BK_R(-0.79046), \
        [BK_J_R_HIP_PITCH] = BK_R(-1.53589), [BK_J_R_KNEE_PITCH] = BK_R(-0.0923279), \
        [BK_J_R_ANKLE_PITCH] = BK_R(-1.1863), [BK_J_R_ANKLE_ROLL] = BK_R(-0.768992), \
        [BK_J_R_SHOULDER_PITCH] = BK_R(-2.08567), [BK_J_R_SHOULDER_ROLL] = BK_R(-1.32645), \
        [BK_J_R_ELBOW_YAW] = BK_R(-2.08567), [BK_J_R_ELBOW_ROLL] = BK_R(0.0349066), \
        [BK_J_R_WRIST_YAW] = BK_R(-1.82387), [BK_J_L_HAND] = BK_R(0.0), [BK_J_R_HAND] = BK_R(0.0)}

#define BK_NAO_JOINT_MAX \
    .joint_max = { \
        [BK_J_HEAD_YAW] = BK_R(2.08567), [BK_J_HEAD_PITCH] = BK_R(0.514872), \
        [BK_J_L_SHOULDER_PITCH] = BK_R(2.08567), [BK_J_L_SHOULDER_ROLL] = BK_R(1.32645), \
        [BK_J_L_ELBOW_YAW] = BK_R(2.08567), [BK_J_L_ELBOW_ROLL] = BK_R(-0.0349066), \
        [BK_J_L_WRIST_YAW] = BK_R(1.82387), [BK_J_HIP_YAW_PITCH] = BK_R(0.740718), \
        [BK_J_L_HIP_ROLL] = BK_R(0.79046), [BK_J_L_HIP_PITCH] = BK_R(0.48398), \
        [BK_J_L_KNEE_PITCH] = BK_R(2.11255), [BK_J_L_ANKLE_PITCH] = BK_R(0.922581), \
        [BK_J_L_ANKLE_ROLL] = BK_R(0.768992), [BK_J_R_HIP_ROLL] = BK_R(0.379435), \
        [BK_J_R_HIP_PITCH] = BK_R(0.48398), [BK_J_R_KNEE_PITCH] = BK_R(2.11255), \
        [BK_J_R_ANKLE_PITCH] = BK_R(0.932006), [BK_J_R_ANKLE_ROLL] = BK_R(0.397761), \
        [BK_J_R_SHOULDER_PITCH] = BK_R(2.08567), [BK_J_R_SHOULDER_ROLL] = BK_R(0.314159), \
        [BK_J_R_ELBOW_YAW] = BK_R(2.08567), [BK_J_R_ELBOW_ROLL] = BK_R(1.54462), \
        [BK_J_R_WRIST_YAW] = BK_R(1.82387), [BK_J_L_HAND] = BK_R(1.0), [BK_J_R_HAND] = BK_R(1.0)}

/* No-load joint speeds, rad/s [URDF <limit velocity>] (V3 motor data reused for V4/V5). */
#define BK_NAO_JOINT_MAX_SPEED \
    .joint_max_speed = { \
        [BK_J_HEAD_YAW] = BK_R(8.26797), [BK_J_HEAD_PITCH] = BK_R(7.19407), \
        [BK_J_L_SHOULDER_PITCH] = BK_R(8.26797), [BK_J_L_SHOULDER_ROLL] = BK_R(7.19407), \
        [BK_J_L_ELBOW_YAW] = BK_R(8.26797), [BK_J_L_ELBOW_ROLL] = BK_R(7.19407), \
        [BK_J_L_WRIST_YAW] = BK_R(24.6229), [BK_J_HIP_YAW_PITCH] = BK_R(4.16174), \
        [BK_J_L_HIP_ROLL] = BK_R(4.16174), [BK_J_L_HIP_PITCH] = BK_R(6.40239), \
        [BK_J_L_KNEE_PITCH] = BK_R(6.40239), [BK_J_L_ANKLE_PITCH] = BK_R(6.40239), \
        [BK_J_L_ANKLE_ROLL] = BK_R(4.16174), [BK_J_R_HIP_ROLL] = BK_R(4.16174), \
        [BK_J_R_HIP_PITCH] = BK_R(6.40239), [BK_J_R_KNEE_PITCH] = BK_R(6.40239), \
        [BK_J_R_ANKLE_PITCH] = BK_R(6.40239), [BK_J_R_ANKLE_ROLL] = BK_R(4.16174), \
        [BK_J_R_SHOULDER_PITCH] = BK_R(8.26797), [BK_J_R_SHOULDER_ROLL] = BK_R(7.19407), \
        [BK_J_R_ELBOW_YAW] = BK_R(8.26797), [BK_J_R_ELBOW_ROLL] = BK_R(7.19407), \
        [BK_J_R_WRIST_YAW] = BK_R(24.6229), [BK_J_L_HAND] = BK_R(8.33), [BK_J_R_HAND] = BK_R(8.33)}

/* Link COMs of the V5, m, in each link's URDF frame [URDF naoV50]; V4 uses the same (its
 * URDF agrees where checked). */
#define BK_NAO_V5_LINK_COM BK_NAO_LINK_COM_HEAD(BK_R(-0.00112), BK_R(0.0), BK_R(0.05258))
/* The same with another head COM (V6: NAO_FACTS.md "V6: head ... other links as V5"). */
#define BK_NAO_LINK_COM_HEAD(hx, hy, hz) \
    .link_com = { \
        [BK_LINK_TORSO] = {BK_R(-0.00413), BK_R(0.0), BK_R(0.04342)}, \
        [BK_LINK_NECK] = {BK_R(-1e-05), BK_R(0.0), BK_R(-0.02742)}, \
        [BK_LINK_HEAD] = {hx, hy, hz}, \
        [BK_LINK_L_SHOULDER] = {BK_R(-0.00165), BK_R(-0.02663), BK_R(0.00014)}, \
        [BK_LINK_L_BICEP] = {BK_R(0.02455), BK_R(0.00563), BK_R(0.0033)}, \
        [BK_LINK_L_ELBOW] = {BK_R(-0.02744), BK_R(0.0), BK_R(-0.00014)}, \
        [BK_LINK_L_FOREARM] = {BK_R(0.02556), BK_R(0.00281), BK_R(0.00076)}, \
        [BK_LINK_L_HAND] = {BK_R(0.03434), BK_R(-0.00088), BK_R(0.00308)}, \
        [BK_LINK_L_PELVIS] = {BK_R(-0.00781), BK_R(-0.01114), BK_R(0.02661)}, \
        [BK_LINK_L_HIP] = {BK_R(-0.01549), BK_R(0.00029), BK_R(-0.00515)}, \
        [BK_LINK_L_THIGH] = {BK_R(0.00138), BK_R(0.00221), BK_R(-0.05373)}, \
        [BK_LINK_L_TIBIA] = {BK_R(0.00453), BK_R(0.00225), BK_R(-0.04936)}, \
        [BK_LINK_L_ANKLE_PITCH] = {BK_R(0.00045), BK_R(0.00029), BK_R(0.00685)}, \
        [BK_LINK_L_FOOT] = {BK_R(0.02542), BK_R(0.0033), BK_R(-0.03239)}, \
        [BK_LINK_R_PELVIS] = {BK_R(-0.00781), BK_R(0.01114), BK_R(0.02661)}, \
        [BK_LINK_R_HIP] = {BK_R(-0.01549), BK_R(-0.00029), BK_R(-0.00515)}, \
        [BK_LINK_R_THIGH] = {BK_R(0.00138), BK_R(-0.00221), BK_R(-0.05373)}, \
        [BK_LINK_R_TIBIA] = {BK_R(0.00453), BK_R(-0.00225), BK_R(-0.04936)}, \
        [BK_LINK_R_ANKLE_PITCH] = {BK_R(0.00045), BK_R(-0.00029), BK_R(0.00685)}, \
        [BK_LINK_R_FOOT] = {BK_R(0.02542), BK_R(-0.0033), BK_R(-0.03239)}, \
        [BK_LINK_R_SHOULDER] = {BK_R(-0.00165), BK_R(0.02663), BK_R(0.00014)}, \
        [BK_LINK_R_BICEP] = {BK_R(0.02455), BK_R(-0.00563), BK_R(0.0033)}, \
        [BK_LINK_R_ELBOW] = {BK_R(-0.02744), BK_R(0.0), BK_R(-0.00014)}, \
        [BK_LINK_R_FOREARM] = {BK_R(0.02556), BK_R(-0.00281), BK_R(0.00076)}, \
        [BK_LINK_R_HAND] = {BK_R(0.03434), BK_R(0.00088), BK_R(0.00308)} \
    }

#endif /* BK_ROBOT_MODEL_NAO_COMMON_H */
