/* bk_lola_output.h - what bezkick-lola sends to the joints each 12 ms LoLA cycle: the newest
 * firmware command (held or interpolated), inside the joint limits, slew-limited, and the
 * silence policy when the firmware stops answering. Pure logic: no I/O, caller-owned state.
 *
 * Time is counted in LoLA cycles (12 ms each on the robot): the caller says how many cycles
 * each step covers (the valid LoLA frames since the last step; garbage never counts), so
 * lockstep SIL and the robot behave alike and the timers run on the robot's clock. Each step is
 * one answer to LoLA, and its changes are bounded by ONE cycle's limits however many cycles it
 * covers, so at most one answer per 12 ms frame means the limits hold per wall-clock time.
 * Policy (docs/robot.md "Safety"):
 *   WAITING  no firmware command yet: hold the pose measured in the first valid frame at the
 *            stiffness measured then (a limp robot stays limp); nothing before that frame;
 *   ACTIVE   follow the firmware;
 *   HOLD     no new command for silence_cycles: freeze the last output pose, keep stiffness;
 *   CROUCH   after hold_cycles more (sit_down on): move to the crouch pose at crouch_speed,
 *            stiffness kept: first the lifted leg (if one is lifted) to the standing leg's
 *            angles, so both feet are down, then every joint together to crouch_pose;
 *   LOWER    then (or after HOLD without sit_down): stiffness falls by stiffness_rate per
 *            second to crouch_stiffness after a crouch (the crouch rests on the knee and ankle
 *            stops and needs little torque, but none at all lets it fold: docs/robot.md), else
 *            to stiffness_floor; positions frozen;
 *   a command in HOLD/CROUCH/LOWER returns to ACTIVE; positions and stiffness slew there.
 * Always: every position inside [joint_min, joint_max], every per-step position change at most
 * joint_max_speed * cycle * speed_scale, stiffness inside [0, 1] and changing by at most
 * stiffness_rate * cycle per step. */
#ifndef BK_LOLA_OUTPUT_H
#define BK_LOLA_OUTPUT_H

#include <stdint.h>

#define BK_LOLA_OUT_JOINTS 25

enum bk_lola_out_state {
    BK_LOLA_OUT_WAITING = 0,
    BK_LOLA_OUT_ACTIVE = 1,
    BK_LOLA_OUT_HOLD = 2,
    BK_LOLA_OUT_LOWER = 3,
    BK_LOLA_OUT_CROUCH = 4
};

enum bk_lola_between { BK_LOLA_HOLD_COMMAND = 0, BK_LOLA_INTERPOLATE = 1 };

typedef struct {
    double cycle_s;         /* 0.012 */
    int between;            /* bk_lola_between: what to send on cycles between commands */
    int silence_cycles;     /* no new command for more than this: HOLD */
    int hold_cycles;        /* HOLD this long, then LOWER */
    double stiffness_rate;  /* 1/s: largest stiffness change per second (both ways) */
    double stiffness_floor; /* LOWER ends here (0: limp) */
    double stiffness_max;   /* never more than this (1; lower for first trials on a robot) */
    double speed_scale;     /* per-cycle step limit = joint_max_speed * cycle_s * speed_scale */
    float joint_min[BK_LOLA_OUT_JOINTS], joint_max[BK_LOLA_OUT_JOINTS];
    float joint_max_speed[BK_LOLA_OUT_JOINTS]; /* rad/s */
    int sit_down;           /* 1: HOLD -> CROUCH -> LOWER; 0: HOLD -> LOWER where it stands */
    double crouch_speed;    /* rad/s of the joint that moves most (all move in step) */
    double crouch_settle_s; /* stay stiff this long in the crouch before LOWER */
    double crouch_stiffness; /* LOWER after the crouch ends here, not at stiffness_floor */
    float crouch_pose[BK_LOLA_OUT_JOINTS]; /* rad, LoLA order */
} bk_lola_output_cfg;

typedef struct {
    bk_lola_output_cfg cfg;
    int state;
    int started;                  /* the first cycle has latched the measured pose */
    int64_t cycle;                /* cycles stepped */
    float out_pos[BK_LOLA_OUT_JOINTS], out_stiff[BK_LOLA_OUT_JOINTS]; /* sent last cycle */
    float cmd_pos[BK_LOLA_OUT_JOINTS], cmd_stiff[BK_LOLA_OUT_JOINTS]; /* newest command */
    float prev_pos[BK_LOLA_OUT_JOINTS];                             /* the one before */
    int have_cmd, have_prev;
    int64_t cmd_cycle, prev_cycle; /* cycles at which they arrived */
    int64_t silent_since;          /* cycle HOLD began */
    /* CROUCH: phase 0 lifted leg down, 1 to the crouch pose, 2 settle; each phase a straight
     * line in joint space from from[] to to[] over [t0, t0 + dur] cycles. */
    int crouch_phase;
    int64_t crouch_t0, crouch_done;
    double crouch_dur;
    float crouch_from[BK_LOLA_OUT_JOINTS], crouch_to[BK_LOLA_OUT_JOINTS];
    /* Figures. */
    int64_t limited_steps;    /* joint-cycles where the step limit cut the change */
    int64_t silences;         /* ACTIVE -> HOLD transitions */
    float max_step;           /* largest |position change| in one cycle, rad */
    float max_step_ratio;     /* largest step / its limit (<= 1 by construction) */
    float max_stiff_step;     /* largest |stiffness change| in one cycle */
} bk_lola_output;

/* Defaults: interpolate, silence 96 ms, hold 504 ms, sit down at 0.5 rad/s and settle 0.5 s,
 * 0.5 /s, floor 0, speed scale 1, the Nao's limits and no-load speeds from the engine's robot
 * model (V5 table; the V6 joints are the same). */
void bk_lola_output_default_cfg(bk_lola_output_cfg *cfg);
void bk_lola_output_init(bk_lola_output *o, const bk_lola_output_cfg *cfg);
/* Forget the robot (a LoLA reconnect): the next step latches the measured pose again. The
 * newest firmware command is kept. */
void bk_lola_output_restart(bk_lola_output *o);
/* A firmware command arrived during the current cycle (before bk_lola_output_step). */
void bk_lola_output_command(bk_lola_output *o, const float pos[BK_LOLA_OUT_JOINTS],
                            const float stiff[BK_LOLA_OUT_JOINTS]);
/* One answer to LoLA covering `cycles` LoLA cycles (>= 1: the valid frames since the last
 * answer). scale in (0, 1] shrinks this answer's step limits (position and stiffness): the
 * bridge's wall-clock guard gives the wall time since the last answer / 12 ms, so frames that
 * arrive faster than LoLA's cycle cannot speed anything up; 1 is one full cycle. measured_* are the newest frame's joints (NULL: none). Writes the positions and
 * stiffness to send and returns 0; returns -1 and writes nothing while no measured pose was
 * ever given (nothing may be sent before the robot's pose is known). */
int bk_lola_output_step(bk_lola_output *o, const float *measured_pos, const float *measured_stiff,
                        int cycles, double scale, float pos[BK_LOLA_OUT_JOINTS], float stiff[BK_LOLA_OUT_JOINTS]);
/* Stop following the firmware and lower the stiffness to 0 from the next cycle on, positions
 * frozen (the bridge's exit). */
void bk_lola_output_lower_now(bk_lola_output *o);
/* The largest stiffness sent last cycle. */
float bk_lola_output_max_stiffness(const bk_lola_output *o);
const char *bk_lola_output_state_name(int state);

#endif /* BK_LOLA_OUTPUT_H */
