/* bk_ik_cache.c - the IK result reused for bit-identical inputs (why: bk_ik_cache.h). */
#include "bk_ik_cache.h"

#include <stddef.h>
#include <string.h>

/* The joints the leg and arm IK write, in the order of bk_ik_cache.q. */
static const unsigned char bk_ik_joints[BK_IK_CACHE_JOINTS] = {
    BK_J_HIP_YAW_PITCH,    BK_J_L_HIP_ROLL,       BK_J_L_HIP_PITCH,     BK_J_L_KNEE_PITCH,
    BK_J_L_ANKLE_PITCH,    BK_J_L_ANKLE_ROLL,     BK_J_R_HIP_ROLL,      BK_J_R_HIP_PITCH,
    BK_J_R_KNEE_PITCH,     BK_J_R_ANKLE_PITCH,    BK_J_R_ANKLE_ROLL,    BK_J_L_SHOULDER_PITCH,
    BK_J_L_SHOULDER_ROLL,  BK_J_L_ELBOW_YAW,      BK_J_L_ELBOW_ROLL,    BK_J_R_SHOULDER_PITCH,
    BK_J_R_SHOULDER_ROLL,  BK_J_R_ELBOW_YAW,      BK_J_R_ELBOW_ROLL};

void bk_ik_cache_reset(bk_ik_cache *c)
{
    if (c != NULL)
        memset(c, 0, sizeof *c);
}

int bk_ik_cache_lookup(const bk_ik_cache *c, const bk_robot_model *rm,
                       const bk_vec3 limbs[BK_NUM_LIMBS], bk_real q[BK_NUM_JOINTS],
                       uint32_t *flags, bk_real *yaw_residual_rad)
{
    int i;
    if (c == NULL || !c->valid || c->rm != rm || memcmp(c->limbs, limbs, sizeof c->limbs) != 0)
        return 0;
    for (i = 0; i < BK_IK_CACHE_JOINTS; ++i)
        q[bk_ik_joints[i]] = c->q[i];
    if (flags != NULL)
        *flags = c->flags;
    if (yaw_residual_rad != NULL)
        *yaw_residual_rad = c->yaw_residual_rad;
    return 1;
}

void bk_ik_cache_store(bk_ik_cache *c, const bk_robot_model *rm,
                       const bk_vec3 limbs[BK_NUM_LIMBS], const bk_real q[BK_NUM_JOINTS],
                       uint32_t flags, bk_real yaw_residual_rad)
{
    int i;
    if (c == NULL)
        return;
    c->rm = rm;
    memcpy(c->limbs, limbs, sizeof c->limbs);
    for (i = 0; i < BK_IK_CACHE_JOINTS; ++i)
        c->q[i] = q[bk_ik_joints[i]];
    c->flags = flags;
    c->yaw_residual_rad = yaw_residual_rad;
    c->valid = 1;
}

bk_mat3 bk_m3_from_rpy_memo(bk_rpy_memo *m, bk_vec3 rpy)
{
    if (m == NULL)
        return bk_m3_from_rpy(rpy);
    if (!m->valid || memcmp(&m->rpy, &rpy, sizeof rpy) != 0) {
        m->rot = bk_m3_from_rpy(rpy);
        m->rpy = rpy;
        m->valid = 1;
    }
    return m->rot;
}
