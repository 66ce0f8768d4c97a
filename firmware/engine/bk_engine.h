/* bk_engine.h - the motion engine: the paper's Algorithm 1 plus the balancers of section 4.
 * All state is in a caller-owned bk_engine (no heap, no globals): several engines can run side
 * by side. One bk_engine_step per 20 ms frame. */
#ifndef BK_ENGINE_H
#define BK_ENGINE_H

#include <stdint.h>

#include "bk_fall_detect.h"
#include "bk_kick_planner.h"
#include "bk_kinematics.h"
#include "bk_sensor_health.h"
#include "bk_trajectory.h"

#define BK_FRAME_DT_S BK_R(0.02)

/* What the robot measured this frame (SI units; the torso frame of bk_limb.h):
 *   time_s; joints[25] rad, LoLA order; gyro rad/s about torso x (roll), y (pitch), z (yaw);
 *   accel m/s^2; torso_roll, torso_pitch rad from the IMU; fsr[8] kg: L FL, FR, RL, RR, then
 *   R FL, FR, RL, RR. Each sensor is judged on its own (bk_sensor_health.h). */
typedef bk_sensor_frame bk_sensors;

typedef struct {
    bk_real position[BK_NUM_JOINTS];  /* rad, inside the joint limits */
    bk_real stiffness[BK_NUM_JOINTS]; /* 0..1 */
} bk_joint_command;

/* A request to start (or update) a motion. */
typedef struct {
    const bk_motion *motion; /* as authored; the engine mirrors it if needed. Must outlive the
                                motion's run (the engine keeps a copy of what it needs). */
    int kicking_foot;        /* enum bk_foot */
    int use_ball;            /* 1: plan dynamic points from ball + direction */
    bk_vec3 ball;            /* robot frame, m */
    bk_real direction_rad;   /* target direction, robot frame, 0 = forward */
    int num_points;          /* explicit dynamic points (applied after planned ones) */
    bk_dynamic_point points[BK_MAX_DYNAMIC_POINTS];
    bk_real distance_m;      /* wanted ball distance, m; 0 = full power (bk_kick_plan) */
    int com_balance;         /* 1: COM PID on (section 4.1) */
    int gyro_balance;        /* 1: gyro PID on (section 4.2) */
} bk_kick_request;

enum bk_engine_state { BK_ENGINE_STAND = 0, BK_ENGINE_RUNNING = 1, BK_ENGINE_DONE = 2 };

enum bk_status_flags {
    BK_STATUS_UNREACHABLE = 1 << 0,    /* an IK target was out of reach and was clamped */
    BK_STATUS_JOINT_LIMIT = 1 << 1,    /* a joint target was clamped to its limit */
    BK_STATUS_BAD_SENSORS = 1 << 2,    /* a sensor value of this frame was not used (any fault
                                          below but JOINT_DEVIATION, or no frame at all) */
    BK_STATUS_CONTACT_REACH = 1 << 3,  /* the leg's reach shortened the planned contact target
                                          (the ball is never moved: a ball outside the
                                          planner's region is refused, BK_START_OUT_OF_REGION) */
    BK_STATUS_REQUEST_REJECTED = 1 << 4,/* the last request was refused (see engine.h docs) */
    BK_STATUS_YAW_RESIDUAL = 1 << 5,   /* shared HipYawPitch left a foot-yaw error */
    /* Output safety (bk_output_safety.h): */
    BK_STATUS_SPEED_LIMITED = 1 << 6,  /* a joint's step was cut to its speed limit */
    BK_STATUS_ACCEL_LIMITED = 1 << 7,  /* a joint's velocity change was cut (or braked) */
    BK_STATUS_SWING_SCALED = 1 << 8,   /* the swing leg was slowed as a whole (motion time too) */
    BK_STATUS_SWING_FLOOR = 1 << 9,    /* the swing sole target, or the command's swing sole
                                          (bk_swing_step_floor.h), was lifted to the floor plane */
    BK_STATUS_SAFE_START = 1 << 10,    /* stiffness ramp of the start running */
    /* Sensor faults (bk_sensor_health.h), one per kind: */
    BK_STATUS_GYRO_FAULT = 1 << 11,    /* gyro NaN / implausible / stuck: gyro PID disabled */
    BK_STATUS_JOINT_FAULT = 1 << 12,   /* an encoder NaN / out of range / jumped: not used */
    BK_STATUS_JOINT_DEVIATION = 1 << 13,/* an encoder far from its commands: out of the COM */
    BK_STATUS_IMU_FAULT = 1 << 14,     /* accelerometer or torso angle NaN / out of range */
    BK_STATUS_FSR_FAULT = 1 << 15,     /* an FSR NaN / out of range */
    /* Beyond the paper (bk_capture_step.h): */
    BK_STATUS_CAPTURE_STEP = 1 << 16,  /* a capture step runs: the motion was given up */
    BK_STATUS_FALLEN = 1 << 17,        /* the IMU says the robot is falling or down
                                          (bk_fall_detect.h): no motion runs, stiffness low */
    /* Output safety, continued: */
    BK_STATUS_SWING_CLEAR = 1 << 18    /* the swing sole's target was moved off the standing
                                          foot and its margin (bk_swing_clear.h) */
};

/* Why the engine ended a motion before its end (bk_engine_status.abort_reason, set in the
 * status of the frame it happened and kept until the next accepted request). */
enum bk_abort_reason {
    BK_ABORT_NONE = 0,
    BK_ABORT_FELL = 1,      /* the robot fell (bk_fall_detect.h) */
    BK_ABORT_CAPTURE = 2,   /* a capture step gave the motion up (bk_capture_step.h) */
    BK_ABORT_CALLER = 3     /* bk_engine_abort */
};

typedef struct {
    int state;            /* enum bk_engine_state */
    int phase;            /* current phase index, -1 when standing */
    bk_real phase_time_s; /* time into the phase */
    bk_real motion_time_s;
    uint32_t flags;       /* enum bk_status_flags, for this frame */
    bk_vec3 com_error;    /* desired - measured COM in the standing sole frame, m */
    bk_real com_tilt[2];  /* equation 9 angles (x, y), rad */
    bk_real gyro_offset[2]; /* equation 13 offsets (hip roll, hip pitch), rad */
    bk_real yaw_residual_rad;
    uint32_t bad_sensor_frames; /* counter */
    /* Counters since init: joint-frames cut by the speed / acceleration limit, frames the
     * swing leg was slowed / lifted to the floor, frames with each sensor fault kind. */
    uint32_t speed_limited_joints, accel_limited_joints, swing_scaled_frames, swing_floor_frames;
    uint32_t gyro_fault_frames, joint_fault_frames, joint_deviation_frames;
    uint32_t capture_steps; /* capture steps begun since init (bk_capture_step.h) */
    int fall_state;         /* enum bk_fall_state: up, falling, down (bk_fall_detect.h) */
    int abort_reason;       /* enum bk_abort_reason of the last motion (NONE if it ran out) */
    uint32_t falls;         /* falls seen since init */
} bk_engine_status;

/* Return codes of bk_engine_start. */
enum bk_start_result {
    BK_START_OK = 0,
    BK_START_UPDATED = 1,      /* same motion running: dynamic points of later phases updated */
    BK_START_BUSY = -1,        /* another motion is running: refused */
    BK_START_INVALID = -2,     /* bad request (NULL motion, bad foot, non-finite values) */
    BK_START_OUT_OF_REGION = -3,/* the kick planner refused the ball or direction: the reason
                                  is in e->plan_info (bk_engine_plan_info) */
    BK_START_FALLEN = -4       /* the robot is falling or down: no motion starts until it has
                                  been upright for BK_FALL_UP_FRAMES (bk_fall_detect.h) */
};

#include "bk_engine_state.h" /* the struct bk_engine itself */

void bk_engine_init(bk_engine *e, const bk_robot_model *rm);
int bk_engine_start(bk_engine *e, const bk_kick_request *req);
void bk_engine_abort(bk_engine *e);
/* The kick planner's report for the last request (refusal reason, clamp amounts, kick
 * position); zeroed before the first. NULL for a NULL or uninitialised engine. */
const bk_kick_plan_info *bk_engine_plan_info(const bk_engine *e);
/* One frame: sensors in, command and status out. dt_s is the frame length (normally 0.02). */
void bk_engine_step(bk_engine *e, const bk_sensors *s, bk_real dt_s, bk_joint_command *cmd,
                    bk_engine_status *st);

#endif /* BK_ENGINE_H */
