/* bk_engine_state.h - struct bk_engine: every piece of the engine's per-step state, owned by
 * the caller (MuJoCo's mjData side; the bk_motion is the mjModel side). Included by
 * bk_engine.h; treat the fields as read-only outside bk_engine.c (tests and tools may read
 * them). Nothing here points into caller memory except the robot model. */
#ifndef BK_ENGINE_STATE_H
#define BK_ENGINE_STATE_H

#include <stdint.h>

#include "bk_capture_step.h"
#include "bk_com_balancer.h"
#include "bk_fall_detect.h"
#include "bk_gyro_balancer.h"
#include "bk_ik_cache.h"
#include "bk_one_leg_balancer.h"
#include "bk_output_safety.h"
#include "bk_sensor_health.h"
#include "bk_stand.h"
#include "bk_swing_clear.h"
#include "bk_swing_floor.h"

/* Set by bk_engine_init; any other value means "not initialised" (the step then only writes
 * a limp, in-limits command). */
#define BK_ENGINE_MAGIC 0x626b656eu /* "bken" */

typedef struct bk_engine {
    uint32_t magic;
    const bk_robot_model *rm;

    /* The running motion: a copy, mirrored for the requested kicking foot. */
    int state;                 /* enum bk_engine_state (STAND or RUNNING; DONE is reported in
                                  the status of the frame that finishes a motion) */
    const bk_motion *request_motion; /* identity of the accepted request's motion (compared,
                                        never dereferenced after start) */
    bk_motion motion;
    bk_trajectory traj;
    int kicking_foot;          /* enum bk_foot */
    int support_foot;          /* the other one: reference sole and yaw master */
    int com_on, gyro_on;
    int phase;                 /* current phase, 0..num_phases-1 while running */
    bk_real phase_time_s;      /* time into the phase */
    bk_real phase_start_s;     /* sum of the durations of the phases before `phase` */
    /* Dynamic points still to be applied, each at the start of its phase (Algorithm 1):
     * the planned ones, then the request's explicit ones. */
    int num_points;
    bk_dynamic_point points[2 * BK_MAX_DYNAMIC_POINTS];
    bk_real run_free[BK_STAND_NUM_FREE]; /* head, wrist, hand joints held while running */
    uint32_t motion_flags;     /* BK_STATUS_CONTACT_REACH of the running motion's plan */

    /* Balancers. */
    bk_com_balancer com;
    bk_gyro_balancer gyro;
    bk_real com_tilt[2];       /* this frame's eq. 9 angles, rad */
    int preview_reuse;         /* the COM preview window of last frame may be slid on */
    bk_real gyro_offset[2];    /* this frame's eq. 13 offsets, rad */
    /* Beyond section 4: the capture step (bk_capture_step.h), part of balancing. */
    bk_capture_params capture_params;
    bk_capture_step capture;
    /* The swing-floor rule's lift, fading out (bk_swing_floor.h). */
    bk_swing_floor swing_floor;
    /* The swing sole target's shift off the standing foot, fading (bk_swing_clear.h). */
    bk_swing_clear swing_clear;
    /* Falls (bk_fall_detect.h): a fall aborts the motion and lowers the stiffness. */
    bk_fall_detect fall;
    int abort_reason;          /* enum bk_abort_reason of the last motion */
    /* Beyond section 4: the one-leg balance stage (bk_one_leg_balancer.h; its gains are the
     * motion's balance.one_leg_gains). */
    bk_one_leg_balancer one_leg;

    /* Stand behaviour. */
    bk_stand stand;

    /* Sensors, judged per sensor (bk_sensor_health.h). meas_joints: this frame's joint
     * estimates (a copy of sense.joints), meas_gyro the last good gyro. */
    bk_sensor_health sense;
    bk_real meas_joints[BK_NUM_JOINTS];
    bk_vec3 meas_gyro;
    int have_meas;
    /* The last BK_SENSE_CMD_HISTORY commands, newest first (the sensor check's reference). */
    bk_real cmd_hist[BK_SENSE_CMD_HISTORY][BK_NUM_JOINTS];
    int num_cmd_hist;

    /* Output. */
    bk_ik_cache ik_cache;      /* the last standing IK's inputs and result (bk_ik_cache.h) */
    bk_rpy_memo sole_rot_memo[2]; /* the sampled soles' last rotations (bk_ik_cache.h) */
    bk_arm_consts arm_k[2];    /* the arm IK's model constants, per side (bk_kinematics.h) */
    bk_output_safety safety;
    bk_joint_command last_cmd;
    int have_cmd;

    /* Status. */
    uint32_t sticky_flags;     /* BK_STATUS_REQUEST_REJECTED until the next accepted request */
    bk_real yaw_residual_rad;
    uint32_t frames;           /* steps since init */
    uint32_t bad_sensor_frames;
    uint32_t rejected_requests;
    uint32_t rate_limited_joints; /* joint targets held back by the speed limit, total */
    uint32_t clamped_joints;      /* joint targets clamped into the limits, total */
    uint32_t swing_floor_frames;  /* frames the swing sole target was lifted to the floor */
    bk_kick_plan_info plan_info;  /* the planner's report for the last request */
} bk_engine;

#endif /* BK_ENGINE_STATE_H */
