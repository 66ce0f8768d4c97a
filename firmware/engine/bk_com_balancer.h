/* bk_com_balancer.h - centre-of-mass balancing, paper section 4.1 (equations 7, 8, 9).
 *
 * Reference foot: all COM quantities are expressed in the frame of one sole that is on the
 * ground (the standing foot; in double support the motion's support foot, i.e. the
 * non-kicking one). While that sole is flat on the ground its frame is the ground frame, so
 * the (x, y) of a point in it is the point's ground projection.
 *
 * Desired COM (what we compute, and why): for each of the next n frames (times t + k dt,
 * k = 1..n) the centre of the support area is taken from the trajectory - the standing foot's
 * centre for a one-leg stand case, the midpoint of both foot centres for "both" - and
 * expressed in the reference sole's pose at that same time. The desired COM is the
 * ARITHMETIC mean of these n points. The paper says "harmonic mean"; a harmonic mean of
 * signed coordinates is undefined at 0 and flips sign around it (a foot centre at y = 0.001 m
 * and one at -0.001 m have no finite harmonic mean), so it cannot be what was meant for
 * positions. The arithmetic mean keeps the intended effect: the desired COM starts moving
 * towards the next stand case n frames before the feet do. Past the motion's end the last
 * phase's end pose with both feet standing is used (the engine stands after a motion).
 *
 * Measured COM: equation 7 from the MEASURED joint angles (forward kinematics of the sensor
 * frame), expressed in the measured reference sole frame. The IMU torso orientation is NOT
 * included: the COM relative to the standing sole follows from the joints alone, and with
 * the sole flat on the ground this already is the ground projection. Adding the IMU would
 * count the torso tilt twice. (It would matter only when the sole itself tips over its
 * edge; that disturbance is the gyro balancer's job, section 4.2.)
 *
 * Foot centre: the centroid of the foot's four FSRs (NAO_FACTS.md, ankle frame: x 70.25,
 * 70.25, -30.25, -29.65 mm; left y 29.9, -23.1, 29.9, -19.1 mm), i.e. 20 mm forward of the
 * sole point and 4 mm outwards: the middle of where the robot itself measures its support.
 * (The sole outline's middle, 33 mm forward, would lean a standing Nao - whose COM is about
 * 8 mm ahead of the sole point in the stand pose - forward by ~6 deg for no gain in margin.)
 *
 * Control (eq. 8): error = desired - measured (sole frame, m); two bounded PIDs (gains
 * com_x, com_y of bk_balance_params) give balance_x, balance_y (m). Eq. 9 turns them into
 * angles with the measured COM height above the sole: theta = atan2(balance, com_z).
 *
 * Application (signs): the angles turn each foot's target POSITION about the origin of its
 * leg (its hip joint, y = +/- hip_offset_y) and keep the foot's orientation. With the sole
 * flat on the ground and the torso's orientation unchanged, the leg then leans over the foot
 * and the whole body moves by about hip height * sin(theta) over the sole: turning the feet
 * backwards under the hips moves the body forwards. So a positive theta_x (COM must go
 * forward, +x error) turns the feet by +theta_x about +y (a sole at z = -h moves to
 * x = -h sin theta), and a positive theta_y (COM must go left, +y error) turns them by
 * -theta_y about +x (the sole moves to -y). (Turning the orientations too would instead tilt
 * only the torso about the hips, and move the upper body's COM the other way.) Each foot
 * turns about its own hip, so in double support both soles rise and shift alike and stay on
 * one plane.
 * The closed-loop test (test_balance_com.c) proves the sign.
 *
 * Stance (the capture-point mode only, balance.one_leg "capture_point"): in the one-leg stand
 * cases the target is the foot centre moved by the motion's one_leg_gains stance_x (forward)
 * and stance_y (outwards of the standing foot), m: where over the sole the robot waits for a
 * push is the motion's choice (docs/balance.md, stance), not the FSR centroid's. The offset
 * moves in and out at BK_COM_STANCE_RATE_M_S at a stance change (b->stance), so the target
 * never steps; in the paper's mode ("pid") and in double support it is 0. It goes out its
 * own ramp time plus BK_COM_STANCE_LEAD_S before the one-leg case ends (the trajectory says
 * when), so it is 0 when the other foot lands, and it acts as a feedforward lean (eq. 9 of the offset added to
 * the PID's tilt) as well as in the target: left to the PID's integral (ki 0.2) the lean was
 * still there when the motion ended, and the stand move turned the body back over 20 frames
 * (stand_left: 0.18 rad/s of pitch against 0.09 without the stance, docs/results.md's
 * "frames to compensate" 102 -> 248).
 *
 * End (the capture-point mode only; the paper's mode "pid" is left as the paper has it): the
 * tilt the stage outputs winds out over the BK_COM_END_S before the motion's last one-leg case
 * ends (an ease from 1 to 0 of the time left; 0 from then on to the motion's end), so the other
 * foot lands on an unleaned leg and the stand move after the motion (bk_stand.h) starts from the
 * motion's own pose. Why: in double support the PID holds the COM over the foot centres (20 mm
 * ahead of the sole points; the stand pose puts it ~8 mm ahead), and in one leg over the foot
 * centre plus the stance: stand_left ended with 0.046 rad of pitch and 0.027 of roll held (the
 * soles 10 mm back, 6 mm aside). The stand move turned that back in its shortest time, 0.4 s,
 * at up to 0.22 rad/s, and rocked the robot at 0.08-0.11 rad/s of pitch (SIL, the paper's
 * pendulum, all 10 seeds; seed 4006 crossed the 0.1 rad/s band 17 frames after the end:
 * "frames to compensate" 238 instead of ~90). Wound out over the motion's last 0.6 s instead
 * (with the other foot down) the touchdown's own rocking took the gyro over the band in that
 * phase (seed 4006: 203 frames; over 0.4 s 205; 0.8 s: two other seeds 198-199); wound out
 * over 0.8 s before the foot lands, every seed stays inside it (90.1 frames, the largest late
 * |gyro| 0.095 rad/s; 0.5 s: 187-195, the faster lean back rocked it on one leg). */
#ifndef BK_COM_BALANCER_H
#define BK_COM_BALANCER_H

#include "bk_balance_params.h"
#include "bk_kinematics.h"
#include "bk_trajectory.h"

#define BK_FOOT_CENTRE_X_M BK_R(0.020)     /* forward of the sole point */
#define BK_FOOT_CENTRE_Y_OUT_M BK_R(0.004) /* outwards (left foot +y, right foot -y) */
/* Eq. 9 uses at least this COM height, so a corrupt height cannot turn a small balance into
 * a right-angle tilt. A Nao's COM is about 0.26 m above its soles. */
#define BK_COM_MIN_HEIGHT_M BK_R(0.10)

/* Continuity of the stage (bk_com_balancer_stage), so that no frame's joints step:
 * - the error is low-passed (BK_COM_ERROR_TAU_S) before eq. 8: with a measured COM that echoes
 *   the command at once (no servo lag) the plain PID's loop pole is -kp*G (G ~ 0.9: tilt ->
 *   measured COM), which alternates every frame and with kd/dt = 1 diverges; the filter turns
 *   that into a damped pole pair with a margin that does not rely on the servo's lag;
 * - the applied tilt moves at most BK_COM_SLEW_RAD_S (rad/s) and fades in / out over
 *   BK_COM_FADE_S when the balancer is switched on or off (a stand pose whose COM is 12 mm off
 *   the target no longer jumps the hips at the kick start);
 * - the tilt acts on the standing leg(s) only (the swing foot keeps its commanded pose
 *   relative to the torso), each leg's share moving between 0 and 1 over BK_COM_FADE_S at a
 *   stance change. */
#define BK_COM_ERROR_TAU_S BK_R(0.04)
#define BK_COM_SLEW_RAD_S BK_R(0.15)
#define BK_COM_FADE_S BK_R(0.3)
/* The stance offset's speed (header, "Stance"): as a feedforward lean of the whole body about
 * the ankle (over h = 0.25 m) 0.06 rad/s, below the 0.1 rad/s band of the pendulum experiment's
 * "compensated" (docs/results.md), so going in and out is no disturbance of its own; stand_left's
 * 20 mm take 1.3 s. */
#define BK_COM_STANCE_RATE_M_S BK_R(0.015)
/* ... and it is out before the one-leg case ends: it starts going out this long plus its own
 * ramp time (the applied offset at BK_COM_STANCE_RATE_M_S) before the end, so the ramp is done
 * before the preview blends the target towards the next support (com_preview_frames). */
#define BK_COM_STANCE_LEAD_S BK_R(0.3)
/* The capture-point mode's tilt winds out over this long before its last one-leg case ends
 * (header, "End"; stand_left: its lower_foot, 0.5 s, and the end of its hold). */
#define BK_COM_END_S BK_R(0.8)

/* The preview window of the last frame (bk_com_balancer_desired_cached): the n support centres
 * at t + dt .. t + n dt, a ring starting at head. */
typedef struct {
    bk_vec3 s[BK_MAX_PREVIEW];
    int head, n, ref, valid;
    bk_real t_s, dt_s;
} bk_com_preview;

typedef struct {
    bk_pid_state pid[2]; /* eq. 8, [0] x, [1] y */
    bk_vec3 error;       /* last desired - measured, sole frame, m (z = 0) */
    bk_real balance[2];  /* last eq. 8 output, m */
    bk_real tilt[2];     /* last eq. 9 output, rad (theta_x, theta_y) */
    bk_real error_f[2];  /* low-passed error, m */
    int has_error_f;
    bk_real applied[2];  /* tilt applied (faded, slew-limited), rad */
    bk_real fade;        /* 0..1: share of the balancer in the applied tilt */
    bk_real leg_share[2];/* 0..1 per foot: how much of the tilt turns that leg */
    bk_com_preview preview;
    bk_real stance[2];   /* applied stance offset of the target (x, y; sole frame of ref), m */
    /* This frame's measured COM (sole frame of measured_ref, m; z the height) while on:
     * the capture step's estimate reads it (bk_capture_step.h); has_measured 0 when off. */
    bk_vec3 measured;
    int measured_ref, has_measured;
    /* The model's constants of equation 7 (bk_com_consts_init), for the model of the last
     * stage call (recomputed when it changes; reset clears them). */
    bk_com_consts com_k;
} bk_com_balancer;

void bk_com_balancer_reset(bk_com_balancer *b);

/* Centre of one foot (robot frame) from its sole pose; foot is enum bk_foot. */
bk_vec3 bk_com_foot_centre(const bk_pose *sole, int foot);
/* Centre of the support area for a stand case (enum bk_stand_case) from both sole poses,
 * expressed in the reference sole's frame (ref_foot, enum bk_foot). */
bk_vec3 bk_com_support_centre(int stand, const bk_pose soles[2], int ref_foot);

/* Desired COM (sole frame of ref_foot, m; z = 0): mean support centre over the next n frames
 * of the trajectory from motion time t_s (see the header comment). n is clamped into
 * 1..BK_MAX_PREVIEW; a bad dt or t gives the support centre at t_s. */
bk_vec3 bk_com_balancer_desired(const bk_trajectory *tr, bk_real t_s, int n, bk_real dt_s,
                                int ref_foot);
/* The same, reusing last frame's window (b->preview) when reuse is set and the time moved by
 * exactly dt with the same n and reference foot: one new sample per frame instead of n. The
 * caller clears reuse when the trajectory changed (a phase start applies dynamic points, a
 * request re-plans) or the motion's clock did not advance by dt. Same result as
 * bk_com_balancer_desired, except for a sample that falls on a phase boundary: the plain
 * preview's t + k dt rounds to either side, so its mean moved by 0 or 2 samples in some frames;
 * the window's sample times come one per frame, so the mean moves one sample per frame. */
bk_vec3 bk_com_balancer_desired_cached(bk_com_balancer *b, const bk_trajectory *tr, bk_real t_s,
                                       int n, bk_real dt_s, int ref_foot, int reuse);
/* Measured COM (equation 7 via bk_fk of the measured joints) in ref_foot's measured sole
 * frame, m; z is the COM height above the sole. */
bk_vec3 bk_com_balancer_measured(const bk_fk_result *fk_measured, int ref_foot);

/* Equation 8: PIDs on the (x, y) error, writes balance (m). */
void bk_com_balancer_eq8(bk_com_balancer *b, const bk_balance_params *p, bk_vec3 error,
                         bk_real dt_s, bk_real balance[2]);
/* Equation 9: theta = atan2(balance, com_z), com_z clamped to >= BK_COM_MIN_HEIGHT_M. */
void bk_com_balancer_eq9(const bk_real balance[2], bk_real com_z_m, bk_real tilt[2]);
/* Turn both sole target positions about their hip joints (0, +/-hip_offset_y_m, 0) by
 * R = Ry(theta_x) Rx(-theta_y); orientations unchanged (header). */
void bk_com_balancer_apply_tilt(const bk_real tilt[2], bk_real hip_offset_y_m, bk_pose soles[2]);

/* One frame: error = desired - measured, eq. 8, eq. 9 with measured.z as the height. Writes
 * tilt and returns 0; for bad input (NULL, non-finite, dt <= 0) returns -1, leaves b
 * untouched and writes the last tilt. */
int bk_com_balancer_update(bk_com_balancer *b, const bk_balance_params *p, bk_vec3 desired,
                           bk_vec3 measured, bk_real dt_s, bk_real tilt[2]);

/* Turn each sole target position about its hip joint by share[f] times the tilt (share 1 for
 * both: bk_com_balancer_apply_tilt). */
void bk_com_balancer_apply_tilt_shares(const bk_real tilt[2], const bk_real share[2],
                                       bk_real hip_offset_y_m, bk_pose soles[2]);

/* The COM balancing stage of one frame of Algorithm 1 (see "Continuity" above): with on, the
 * desired COM from the trajectory at motion time t_s, the measured COM from q_com (the joint
 * estimates with the command standing in for implausible joints), eq. 8-9; the applied tilt
 * fades towards that (or towards 0 when off) and turns the standing legs (stand: enum
 * bk_stand_case; ref: the reference foot) of soles; reuse: see bk_com_balancer_desired_cached.
 * Writes the applied tilt. */
void bk_com_balancer_stage(bk_com_balancer *b, const bk_balance_params *p,
                           const bk_robot_model *rm, const bk_trajectory *tr, bk_real t_s,
                           int stand, int ref, int on, int reuse,
                           const bk_real q_com[BK_NUM_JOINTS], bk_real dt_s, bk_pose soles[2],
                           bk_real tilt_out[2]);

#endif /* BK_COM_BALANCER_H */
