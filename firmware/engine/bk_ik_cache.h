/* bk_ik_cache.h - reuse of the last IK result when its inputs are bit-identical.
 *
 * Standing, the stand behaviour holds one pose: the six limb targets, and so the leg and arm
 * IK's inputs, repeat frame after frame (issue 25: 288 of 330 standing frames of a SIL run
 * sent identical commands), and the IK was half of a standing frame's cost. Standing, the IK
 * (left foot as yaw master) is a pure function of the robot model and the six limb targets
 * (the sole poses are formed from them): when both are bit for bit those of the last call,
 * its joints, flags and yaw residual are too, so they are copied instead of recomputed (the
 * result is bit-identical, by construction). Bits, not values, are compared (memcmp): -0 and
 * +0 or two NaNs only cost a recomputation. Not used while a motion runs (the COM balancer
 * turns the soles every frame: the inputs never repeat).
 * Caller-owned state, no heap. */
#ifndef BK_IK_CACHE_H
#define BK_IK_CACHE_H

#include <stdint.h>

#include "bk_kinematics.h"
#include "bk_limb.h"

/* The joints the IK writes: HipYawPitch, both legs, both arms (not head, wrists, hands). */
#define BK_IK_CACHE_JOINTS 19

typedef struct {
    int valid;
    /* inputs */
    const bk_robot_model *rm;
    bk_vec3 limbs[BK_NUM_LIMBS]; /* bk_limb.h */
    /* outputs */
    bk_real q[BK_IK_CACHE_JOINTS];
    uint32_t flags;
    bk_real yaw_residual_rad;
} bk_ik_cache;

void bk_ik_cache_reset(bk_ik_cache *c);

/* A sole's rotation matrix from its roll-pitch-yaw target (bk_m3_from_rpy, 3 sin/cos pairs),
 * kept for the next frame: a sole's orientation is often held (the standing sole's through
 * whole phases), and then the same angles come again. */
typedef struct {
    int valid;
    bk_vec3 rpy;
    bk_mat3 rot;
} bk_rpy_memo;

/* bk_m3_from_rpy(rpy), bit for bit; m (may be NULL) remembers the last one. */
bk_mat3 bk_m3_from_rpy_memo(bk_rpy_memo *m, bk_vec3 rpy);

/* 1 when the inputs are those of the last bk_ik_cache_store: q's IK joints, *flags and
 * *yaw_residual_rad (may be NULL) are then set to the stored result. 0 otherwise (nothing
 * written). */
int bk_ik_cache_lookup(const bk_ik_cache *c, const bk_robot_model *rm,
                       const bk_vec3 limbs[BK_NUM_LIMBS], bk_real q[BK_NUM_JOINTS],
                       uint32_t *flags, bk_real *yaw_residual_rad);

/* Remember the inputs and the result (q after the IK). */
void bk_ik_cache_store(bk_ik_cache *c, const bk_robot_model *rm,
                       const bk_vec3 limbs[BK_NUM_LIMBS], const bk_real q[BK_NUM_JOINTS],
                       uint32_t flags, bk_real yaw_residual_rad);

#endif /* BK_IK_CACHE_H */
