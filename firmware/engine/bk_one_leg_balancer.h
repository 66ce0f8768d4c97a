/* bk_one_leg_balancer.h - the one-leg balance stage: capture-point feedback with an ankle
 * strategy and a hip strategy (beyond the paper's section 4; the paper's PIDs of eq. 7-13
 * stay as they are and remain selectable alone as the baseline: bk_balance_params.one_leg).
 *
 * Why: the paper's COM PID measures the centre of mass from the joints only, so it does not
 * see the whole robot turning about a sole edge after a hit; its gyro PID turns the torso
 * against the fall, which moves little mass by little. A hit from the pendulum gives the
 * one-leg robot an angular momentum that only the centre of pressure (the ankle strategy, the
 * ZMP inside the sole) and a change of the body's own angular momentum (the hip strategy) can
 * take out before the capture point leaves the sole (Pratt et al., "Capture Point: A Step
 * toward Humanoid Push Recovery", Humanoids 2006: the linear inverted pendulum with a
 * flywheel; Stephens, "Humanoid push recovery", Humanoids 2007: ankle and hip strategies).
 *
 * Estimate (standing sole frame S, every frame of a one-leg stand case):
 *   c    = the COM from the joints (eq. 7), h = c.z: where the motion puts it over the sole;
 *   tilt = the sole's own tilt on the floor: IMU torso angles plus the MEASURED sole
 *          orientation relative to the torso; its rate w = gyro + that orientation's rate
 *          (the .c says why not the commanded angles), v = h * (w_y, -w_x);
 *   dc   = c's own velocity over the sole (measured joints, two-frame mean): a hit turns the
 *          body about the compliant ankle first, the sole still flat, which w does not see;
 *   cp   = bk_capture_point(c, tilt, gyro) + dc * Tc (Tc = sqrt(h / g)); the undisturbed
 *          capture point is c itself (a sole flat on the floor, no whole-body rotation, a
 *          still pose), so
 *   e    = cp - c - bias is the push: 0 in an unpushed, still pose (bias: the unpushed pose's
 *          own lean, learned while e is within the deadband, .c); the motion's own COM speed
 *          counts (stand_left holds still; no kick selects the stage).
 * Control, on the part of e beyond deadband_m (sensor noise and the motion's own swing):
 * - ankle strategy: the standing leg leans about its ankle (the foot target turns about the
 *   hip, as the COM balancer's tilt does) by -ankle_gain * e / h, up to ankle_max_rad: the
 *   servo's torque pushes the centre of pressure towards the edge the capture point runs to
 *   and decelerates the body;
 * - hip strategy: the standing hip's roll / pitch turns the upper body INTO the fall by
 *   hip_gain * e / h (rad), up to hip_max_rad: accelerating the torso's rotation that way
 *   turns the legs and the rest of the body back (angular momentum about the sole edge stays,
 *   the centroidal moment pivot moves beyond the centre of pressure);
 * - swing leg: the lifted foot moves against the push by swing_gain * e, up to swing_max_m
 *   (sideways only away from the standing leg): its mass moves the COM back over the sole, and
 *   the leg's turn about the hip is the same sense as the fall, so its reaction also turns the
 *   body back; only while the push is mostly fore / aft (|e_x| >= |e_y|: the .c says why);
 *   a pulse like the hip's (out while the wanted move grows, then back, re-armed in the
 *   deadband): re-driven every frame, its reaction reached e through the servos' lag and
 *   stand_left shook at ~6 Hz (+-1 rad/s of pitch) for 4 s after a hit;
 * all move at most rate_rad_s (the foot: 0.2 m of leg times that) (the leg servos' speed under load, bk_robot_model) and fall
 * back to 0 with release_tau_s once the error is gone, so the robot stands as the motion says.
 * The offsets act only in one-leg stand cases with the gyro and the IMU good (a faulty sensor
 * never makes a move), fade in / out over BK_ONE_LEG_FADE_S at stance changes, and are 0 while
 * the capture step runs. */
#ifndef BK_ONE_LEG_BALANCER_H
#define BK_ONE_LEG_BALANCER_H

#include "bk_balance_params.h"
#include "bk_kinematics.h"
#include "bk_push_lean.h"
#include "bk_robot_model.h"

#define BK_ONE_LEG_FADE_S BK_R(0.3)

/* What balances a one-leg phase (bk_balance_params.one_leg; the motion file's
 * balance.one_leg: "pid" or "capture_point"). */
enum bk_one_leg_mode { BK_ONE_LEG_PID = 0, BK_ONE_LEG_CAPTURE_POINT = 1 };

/* bk_one_leg_params is in bk_balance_params.h (a motion file's balance.one_leg_gains). */

typedef struct {
    bk_vec3 cp;          /* last capture point, standing sole frame, m */
    bk_real err[2];      /* last e = cp - c - bias (x, y), m */
    bk_real bias[2];     /* the unpushed robot's cp - c (learned while not pushed), m */
    int has_bias;
    bk_real ankle[2];    /* applied lean (theta_x: COM forward +, theta_y: COM left +), rad */
    bk_real hip[2];      /* applied hip offset (roll, pitch) on the standing hip, rad */
    bk_real sole_prev[2];/* last measured sole orientation relative to the torso (roll, pitch) */
    bk_real sole_rate[2];/* its last rate, rad/s */
    int has_sole;
    bk_real com_prev[2]; /* last measured COM over the standing sole (x, y), m */
    bk_real com_last[2]; /* its last one-frame rate, m/s */
    bk_real com_rate[2]; /* the two-frame mean of that rate, m/s (.c) */
    bk_real motion_com[2];/* the motion's own COM offset over the standing sole this frame
                            (bk_one_leg_balancer_motion_com), m */
    int motion_moving;   /* 1: it changed since the last frame (the swing leg starts no pulse) */
    int has_com, com_foot;
    int pulse[2];        /* per axis: 1 once the hip's pulse passed its peak (.c) */
    bk_real swing[2];    /* applied move of the lifted foot (x, y, robot frame), m */
    int swing_pulse[2];  /* per axis: 1 once the swing foot's pulse passed its peak (.c) */
    bk_push_lean push;   /* the push-aware stance (bk_push_lean.h) */
    bk_real push_lean[2];/* its lean this frame (theta_x, theta_y), rad */
    bk_real fade;        /* 0..1 */
    int stand_foot;      /* the foot the offsets belong to */
    int active;          /* 1 while |e| is beyond the deadband (this frame) */
    unsigned long frames_active;
} bk_one_leg_balancer;

void bk_one_leg_balancer_reset(bk_one_leg_balancer *b);

/* Before the stage each frame: where the motion itself moves the COM over the standing sole
 * this frame (x, y, m; the COM balancer's stance offset, bk_com_balancer.h "Stance"). It is the
 * motion's undisturbed reference, not a push: (1) the COM's velocity the estimate adds (dc
 * above) is taken relative to it; (2) while it moves, the swing leg starts no pulse (one
 * already out goes back as usual). Why: stand_left's stance goes out at 15 mm/s from ~2.2 s
 * after the hit, ~1.6 s before its foot comes down. Read as a push, the ramp's COM speed moved
 * the capture point ~2.4 mm; with (1) alone the ramp's start still rocked the body at
 * 0.14-0.18 rad/s of pitch (the servos' compliance), 7 mm of capture point. Either way e left
 * the deadband, the swing leg pulsed 0.04 rad in a frame, and the robot rocked again (SIL, the
 * rig at 0.5 kg: from 45 deg with the right foot lifted it settled in 2.58 s instead of 2.36,
 * from 315 deg with the left foot lifted in 2.56 s). A push is what the swing leg is for; the
 * hip strategy still acts during the ramp. NULL: 0. */
void bk_one_leg_balancer_motion_com(bk_one_leg_balancer *b, const bk_real offset_m[2]);

/* Stage part 1 (before IK): estimate e and move the offsets. on: the motion selects the
 * capture-point controller and balancing is on; sensors_ok: gyro and IMU good; stand: this
 * frame's stand case; q_meas: the measured joints (the command standing in for implausible
 * ones: bk_sensor_health com_joints) for eq. 7 and the sole's orientation; IMU angles and gyro.
 * Turns the standing foot's target in soles (the ankle lean). */
void bk_one_leg_balancer_stage(bk_one_leg_balancer *b, const bk_one_leg_params *p,
                               const bk_robot_model *rm, int on, int sensors_ok, int stand,
                               const bk_real q_meas[BK_NUM_JOINTS], bk_real imu_roll,
                               bk_real imu_pitch, bk_vec3 gyro, bk_real dt_s, bk_pose soles[2]);
/* Stage part 2 (after IK): the hip offsets into q (the standing leg's HipRoll, HipPitch). */
void bk_one_leg_balancer_apply_joints(const bk_one_leg_balancer *b, bk_real q[BK_NUM_JOINTS]);

/* 1 when the stage has nothing to fade out and no output (fade, ankle, hip and swing all 0):
 * while it stays off, stepping it changes nothing that is used. */
static inline int bk_one_leg_balancer_idle(const bk_one_leg_balancer *b)
{
    return b->fade == BK_R(0.0) && b->ankle[0] == BK_R(0.0) && b->ankle[1] == BK_R(0.0) &&
           b->hip[0] == BK_R(0.0) && b->hip[1] == BK_R(0.0) && b->swing[0] == BK_R(0.0) &&
           b->swing[1] == BK_R(0.0) && bk_push_lean_idle(&b->push);
}

#endif /* BK_ONE_LEG_BALANCER_H */
