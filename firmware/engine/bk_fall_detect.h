/* bk_fall_detect.h - is the robot up, falling or down? From the IMU's torso angles.
 *
 * Why: a kick that tips the robot over must not run on (its swing leg flails on the ground)
 * and must not be reported DONE: the caller needs to know the robot fell (issue 19: a fallen
 * robot's kick was reported done at 88 deg torso tilt).
 *
 * The torso tilt is the angle between the torso's z axis and the vertical, from the IMU's roll
 * and pitch: cos(tilt) = cos(roll) cos(pitch). A kick leans the torso by well under 0.2 rad
 * (the COM balancer's tilt and the standing leg's lean; SIL straight and side kicks stay
 * below 0.15 rad, docs/engine.md "Falls"). The Nao's support polygon is lost long before
 * 0.6 rad (34 deg: the COM at about 0.27 m height then lies 0.15 m beyond the sole point,
 * wider than any sole, NAO_FACTS.md), so:
 *  - FALLING: tilt >= BK_FALL_FALLING_TILT_RAD for BK_FALL_CONFIRM_FRAMES frames in a row (one
 *    glitched reading is not a fall);
 *  - DOWN: tilt >= BK_FALL_DOWN_TILT_RAD for BK_FALL_CONFIRM_FRAMES frames (lying: a robot on
 *    its back or front reads about pi/2);
 *  - back UP only after tilt <= BK_FALL_UP_TILT_RAD for BK_FALL_UP_FRAMES frames (picked up and
 *    held upright for a second), never from FALLING/DOWN straight on one good frame.
 * Frames without a usable IMU (IMU_FAULT, no frame) keep the state and reset the counters:
 * a broken IMU neither starts nor ends a fall. Pure, caller-owned state. */
#ifndef BK_FALL_DETECT_H
#define BK_FALL_DETECT_H

#include "bk_real.h"

#define BK_FALL_FALLING_TILT_RAD BK_R(0.6)
#define BK_FALL_DOWN_TILT_RAD BK_R(1.0)
#define BK_FALL_UP_TILT_RAD BK_R(0.3)
#define BK_FALL_CONFIRM_FRAMES 3 /* 60 ms at 50 Hz */
#define BK_FALL_UP_FRAMES 50     /* 1 s at 50 Hz */
/* The protection policy (docs/engine.md "Falls"): stiffness while falling (the joints hold
 * their last command softly: no motion drives the legs while the robot goes over) and once
 * down (the servos are not driven against the ground the robot lies on). */
#define BK_FALL_STIFFNESS_FALLING BK_R(0.4)
#define BK_FALL_STIFFNESS_DOWN BK_R(0.1)

enum bk_fall_state { BK_FALL_UP = 0, BK_FALL_FALLING = 1, BK_FALL_DOWN = 2 };

typedef struct {
    int state;             /* enum bk_fall_state */
    int over_frames;       /* consecutive frames at or beyond the falling tilt */
    int down_frames;       /* consecutive frames at or beyond the down tilt */
    int up_frames;         /* consecutive frames upright (while FALLING or DOWN) */
    bk_real tilt_rad;      /* last usable torso tilt */
    unsigned falls;        /* falls seen since init (UP -> FALLING or DOWN) */
} bk_fall_detect;

void bk_fall_detect_init(bk_fall_detect *f);
/* One frame: imu_ok 0 when the angles are not usable this frame. Returns the state. */
int bk_fall_detect_update(bk_fall_detect *f, int imu_ok, bk_real torso_roll_rad,
                          bk_real torso_pitch_rad);
/* The stiffness factor of the protection policy for a state (1 when up). */
bk_real bk_fall_stiffness(int state);

#endif /* BK_FALL_DETECT_H */
