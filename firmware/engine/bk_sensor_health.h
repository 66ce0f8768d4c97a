/* bk_sensor_health.h - sensor faults judged per sensor, not per frame (Algorithm 1's input).
 *
 * Why per sensor: a frame-level reject (one NaN gyro value throws away 25 good encoders) lets
 * one faulty sensor blind the whole engine; the rule here keeps every sensor that is good and
 * replaces only the bad one, with a flag per fault kind.
 *
 * Joint encoders, per joint, each frame:
 * - JOINT_FAULT: not finite, or outside the joint range by more than BK_SENSE_JOINT_MARGIN_RAD,
 *   or a jump from the last reading faster than BK_SENSE_JUMP_SPEED_FACTOR times the joint's
 *   no-load speed over the frames since that reading (no servo moves 1 rad in 20 ms); frames
 *   lost on the way count by the robot clock (time_s), up to BK_SENSE_JUMP_MAX_GAP_S, so a
 *   joint that moved fast across a lost frame is not an encoder fault. The reading is not used; the joint's
 *   estimate is the last command (the servo follows it), or the last good value before any
 *   command.
 * - JOINT_DEVIATION: the reading is plausible on its own but farther than
 *   BK_SENSE_DEVIATION_RAD from every command of the last BK_SENSE_CMD_HISTORY frames (the
 *   servo is somewhere between its recent commands unless it is blocked, held, or its encoder
 *   is off). It is kept as the measured value (the kick start and the stand see it, filtered)
 *   but left out of the COM estimate: the command stands in there. There is no resync counter:
 *   the rule holds every frame the deviation lasts, and ends the frame it ends.
 * Gyro (x, y): GYRO_FAULT when a value is not finite, beyond BK_SENSE_GYRO_MAX_RAD_S, jumps more
 * than BK_SENSE_GYRO_JUMP_RAD_S in one frame, or all three axes repeat bit for bit for
 * BK_SENSE_GYRO_STUCK_FRAMES frames (a live MEMS gyro always has noise; an exact (0, 0, 0) is
 * what noise-free sources - tests, a sim without noise - send, and is not taken as stuck). While faulty and for
 * BK_SENSE_GYRO_RECOVER_FRAMES plausible frames after, the gyro is not used (the gyro PID is
 * disabled and its output fades out); the last good value is kept.
 * IMU (accelerometer, torso angles): an impact is not a fault. A hit on the torso (the paper's
 * pendulum) makes the accelerometer read far beyond gravity for one frame (nao_sim: 170 m/s^2
 * from the 0.5 kg bob, 800 m/s^2 from a 5 kg one; a real Nao's +/-2 g sensor clips there), and
 * then gravity again. So IMU_FAULT is raised for what no working sensor on a robot reads:
 * - a value that is not finite, beyond BK_SENSE_ACCEL_ABSURD_M_S2 (200 g), or a torso angle
 *   beyond BK_SENSE_TILT_MAX_RAD;
 * - an axis beyond BK_SENSE_ACCEL_MAX_M_S2 for more than BK_SENSE_IMPACT_FRAMES frames in a row
 *   (an impact's spike lasts one contact; shorter ones set BK_SENSE_IMPACT, no fault);
 * - a magnitude outside [BK_SENSE_ACCEL_LOW_M_S2, BK_SENSE_ACCEL_HIGH_M_S2] (0.25 g .. 2.5 g)
 *   for BK_SENSE_ACCEL_ODD_FRAMES frames in a row: a robot touching the floor always feels
 *   gravity (0.2 s of free fall is a 20 cm drop), and cannot accelerate at 1.5 g for 0.2 s
 *   (3 m/s gained); an accelerometer reading zeros (issue 22's accel:zero) is caught by this,
 *   0.2 s after it starts. The flag stays while the magnitude stays out of the band.
 * FSRs: FSR_FAULT when not finite or out of range. The engine uses neither IMU nor FSR values
 * except the capture step, which makes no step while IMU_FAULT is set.
 * A NULL frame or a non-finite time: nothing is used (BK_STATUS_BAD_SENSORS).
 * The filtered pose: an exponential filter of the accepted joint readings (time constant
 * BK_SENSE_FILTER_TAU_S), the start pose of a kick where the robot does not follow the command
 * (bk_sensor_health_start_pose). */
#ifndef BK_SENSOR_HEALTH_H
#define BK_SENSOR_HEALTH_H

#include <stdint.h>

#include "bk_robot_model.h"
#include "bk_vec3.h"

#define BK_SENSE_JOINT_MARGIN_RAD BK_R(0.2)  /* encoder offset, gear play past the limit */
#define BK_SENSE_JUMP_SPEED_FACTOR BK_R(2.0)
#define BK_SENSE_JUMP_MIN_RAD BK_R(0.1)      /* below this a jump is never a fault (noise) */
#define BK_SENSE_DEVIATION_RAD BK_R(0.15)    /* servo tracking error under load is < 0.1 rad */
#define BK_SENSE_CMD_HISTORY 5               /* frames: command delay + servo response */
#define BK_SENSE_GYRO_MAX_RAD_S BK_R(10.0)   /* the V5 gyro saturates near 8.7 rad/s */
#define BK_SENSE_GYRO_JUMP_RAD_S BK_R(4.0)   /* a 200 rad/s^2 change in one frame: garbage */
#define BK_SENSE_GYRO_STUCK_FRAMES 25        /* 0.5 s of identical readings */
#define BK_SENSE_GYRO_RECOVER_FRAMES 10
#define BK_SENSE_ACCEL_MAX_M_S2 BK_R(100.0)  /* 2 g sensor; beyond: an impact, if brief */
#define BK_SENSE_ACCEL_ABSURD_M_S2 BK_R(2000.0) /* 200 g: no collision of a Nao reads this */
#define BK_SENSE_IMPACT_FRAMES 3             /* frames in a row beyond ACCEL_MAX: an impact */
#define BK_SENSE_ACCEL_LOW_M_S2 2.45        /* 0.25 g: below for a while, no gravity felt */
#define BK_SENSE_ACCEL_HIGH_M_S2 24.5        /* 2.5 g: above for a while, not a robot's motion
                                               (both plain numbers: the .c squares them) */
#define BK_SENSE_ACCEL_ODD_FRAMES 10         /* 0.2 s out of the band: implausible */
#define BK_SENSE_FSR_MIN_KG BK_R(-0.5)
#define BK_SENSE_FSR_MAX_KG BK_R(10.0)
#define BK_SENSE_TILT_MAX_RAD BK_PI
#define BK_SENSE_FILTER_TAU_S BK_R(0.06)
#define BK_SENSE_FOLLOW_RAD BK_R(0.1)        /* filtered reading this close: "follows" */
/* Lost frames (issue 22): the jump test's time since the last reading includes the robot-clock
 * time beyond this step's dt (frames that never arrived), at most this much: the 60 ms
 * watchdog plus one frame. A longer gap is a stall the watchdog handled. */
#define BK_SENSE_JUMP_MAX_GAP_S BK_R(0.08)

/* Fault kinds (bits of bk_sensor_health_update's result). */
enum bk_sensor_fault {
    BK_SENSE_NO_FRAME = 1 << 0,
    BK_SENSE_JOINT_FAULT = 1 << 1,
    BK_SENSE_JOINT_DEVIATION = 1 << 2,
    BK_SENSE_GYRO_FAULT = 1 << 3,
    BK_SENSE_IMU_FAULT = 1 << 4,
    BK_SENSE_FSR_FAULT = 1 << 5,
    BK_SENSE_GYRO_RECOVERING = 1 << 6, /* plausible again, not yet trusted (not a bad value) */
    BK_SENSE_IMPACT = 1 << 7 /* the accelerometer saw a brief impact (not a fault) */
};

/* What a frame carries (bk_engine.h's bk_sensors has the same fields). */
typedef struct {
    bk_real time_s;
    bk_real joints[BK_NUM_JOINTS];
    bk_vec3 gyro, accel;
    bk_real torso_roll, torso_pitch;
    bk_real fsr[8];
} bk_sensor_frame;

typedef struct {
    bk_real joints[BK_NUM_JOINTS];     /* every joint's estimate (measured, or the stand-in) */
    bk_real com_joints[BK_NUM_JOINTS]; /* for the COM estimate: command for deviating joints */
    bk_real filtered[BK_NUM_JOINTS];   /* exponential filter of accepted readings */
    bk_real last_raw[BK_NUM_JOINTS];   /* last plausible reading, for the jump test */
    int raw_age[BK_NUM_JOINTS];        /* frames since last_raw (the jump bound grows) */
    uint32_t joint_known;              /* bit j: joint j has had a plausible reading */
    uint32_t joint_bad;                /* bit j: this frame's joint j fault or deviation */
    bk_vec3 gyro;                      /* last good gyro, rad/s */
    bk_vec3 gyro_prev_raw;
    int gyro_have_prev, gyro_same_frames, gyro_bad_frames_left;
    int gyro_ok;                       /* 1: the gyro may be used this frame */
    int have_frame;                    /* a frame with joints arrived */
    int accel_over_frames;             /* frames in a row with an axis beyond ACCEL_MAX */
    int accel_odd_frames;              /* frames in a row with |accel| out of the band */
    bk_real last_frame_time_s;         /* time_s of that frame (the lost-frame allowance) */
    /* Counters of frames with each fault kind. */
    uint32_t joint_fault_frames, joint_deviation_frames, gyro_fault_frames, imu_fault_frames,
        fsr_fault_frames, no_frame_frames, impact_frames;
} bk_sensor_health;

/* Start with the estimate q0 (the stand pose until a frame arrives); gyro unknown (not ok). */
void bk_sensor_health_init(bk_sensor_health *h, const bk_real q0[BK_NUM_JOINTS]);

/* One frame. cmd_hist: the last n commands, newest first (n 0..BK_SENSE_CMD_HISTORY; 0 before
 * the first command). Returns the enum bk_sensor_fault bits of this frame. */
uint32_t bk_sensor_health_update(bk_sensor_health *h, const bk_robot_model *rm,
                                 const bk_sensor_frame *s,
                                 const bk_real cmd_hist[][BK_NUM_JOINTS], int n, bk_real dt_s);

/* The pose a motion starts from: per joint the last command where the filtered reading
 * follows it (within BK_SENSE_FOLLOW_RAD) or the joint's reading is not trusted, else the
 * filtered reading (the robot was moved). last_cmd NULL: the filtered readings. */
void bk_sensor_health_start_pose(const bk_sensor_health *h, const bk_real *last_cmd,
                                 bk_real q[BK_NUM_JOINTS]);

#endif /* BK_SENSOR_HEALTH_H */
