/* bk_kick_planner.h - ball position and target direction -> dynamic points (paper section
 * 3.2 and Fig. 3: the same motion kicks straight and to the side), with an honest region.
 *
 * Why a turned swing alone does not turn the ball: the sole is a flat box, and a flat face
 * pushes a ball along its own normal whatever way the face moves (friction adds little). A
 * foot swinging at 30 deg with its toe still facing forward kicks the ball forward. So the
 * planner turns the FOOT: the kicking sole's yaw over the ground becomes the target
 * direction, and the swing is turned with it about the kicking hip (the leg's own yaw axis,
 * so the swing stays a hip-pitch/knee swing at full speed instead of a slow hip-roll sweep).
 * The Nao has one HipYawPitch for both legs: the standing foot's yaw relative to the torso
 * (s) fixes it, the torso turns by -s over the standing foot, and the kicking foot's yaw
 * follows from the joint; the planner solves s with the leg IK so that the kicking sole's
 * yaw over the ground equals the target direction at contact (bk_kick_planner.c).
 *
 * The planner states where it can kick to each direction: the kick position b_nom(theta)
 * (the motion's nominal ball turned with the kick about the kicking hip, shifted outward
 * where the turned foot would touch the standing foot) and a box around it in the kick
 * frame (BK_PLAN_REGION_*), shrunk edge by edge until every ball in it passes the
 * ball-dependent rules (on no foot of the stand pose; the contact pose clear of the standing
 * sole). bk_kick_region gives that box; bk_kick_plan accepts exactly the balls in it (one
 * function, plan_region, for both). A ball outside is refused with the reason of the edge it
 * is beyond (BK_PLAN_REFUSED and bk_kick_plan_info.refusal); a ball is never moved.
 * BK_PLAN_CONTACT_REACH and BK_PLAN_SWING_CLAMPED are set only when the leg's reach (or the
 * ball clearance) actually moved a foot target by more than BK_PLAN_CLAMP_REPORT_M, and the
 * info says by how much. */
#ifndef BK_KICK_PLANNER_H
#define BK_KICK_PLANNER_H

#include "bk_robot_model.h"
#include "bk_trajectory.h"

#define BK_MAX_DYNAMIC_POINTS 16

/* The accepted region around b_nom(theta), m, in the kick frame (u along the target
 * direction, v to its left): back / forward along u, either side along v. Back: the ball's
 * rear may not come nearer than about 1 cm to the toe of the standing-pose foot. Forward:
 * beyond it the leg meets the ball at the end of its reach, with a slowing foot (docs/tuning.md:
 * about -1 m of distance per cm). Side: the toe face (inner 38 + outer 48 mm) still meets the
 * ball centre with perception noise of about 1 cm. */
/* (Overridable at build time only for SIL probes of a larger box: tools/exp_region.py --probe.) */
#ifndef BK_PLAN_REGION_BACK_M
#define BK_PLAN_REGION_BACK_M BK_R(0.02)
#endif
#ifndef BK_PLAN_REGION_FORWARD_M
#define BK_PLAN_REGION_FORWARD_M BK_R(0.015)
#endif
#ifndef BK_PLAN_REGION_SIDE_M
#define BK_PLAN_REGION_SIDE_M BK_R(0.02)
#endif
/* A motion file may carry its own box, measured in SIL ("region": bk_motion.h, used within
 * its max_turn_deg of the unturned kick), or boxes measured per direction (interpolated
 * between the measured turns): kick_long's (docs/tuning.md "The straight band with
 * point-following"). */
/* A clamp smaller than this (round-off, a grazing reach limit) changes nothing worth a flag. */
#define BK_PLAN_CLAMP_REPORT_M BK_R(0.001)

enum bk_plan_flags {
    BK_PLAN_CONTACT_REACH = 1 << 0,/* the leg's reach shortened the contact target (the foot
                                      target, not the ball: the foot meets the ball at the end
                                      of its reach) by more than BK_PLAN_CLAMP_REPORT_M
                                      (info.contact_reach_m) */
    BK_PLAN_BAD_INPUT = 1 << 1,    /* NULL or invalid motion (bk_motion_valid), non-finite ball
                                      or direction, more points than BK_MAX_DYNAMIC_POINTS, a
                                      kicking-foot dynamic curve whose last phase is in double
                                      support: no points produced, *count = 0. (A motion with no
                                      kicking-foot dynamic curve plans nothing: 0, *count = 0.) */
    BK_PLAN_SWING_CLAMPED = 1 << 2,/* a wind-up target was shortened (reach) or moved off the
                                      ball (info.swing_clamp_m); the ball is still met */
    BK_PLAN_REFUSED = 1 << 3,      /* the ball or direction is outside the region: no points,
                                      *count = 0, info.refusal says why */
    BK_PLAN_SWING_FLOOR = 1 << 4,  /* step 9: the commanded swing sole goes more than
                                      BK_SWING_CLEARANCE_FLOOR_TOL_M below the standing sole's
                                      plane (info.swing_floor_m) */
    BK_PLAN_FEET_TOUCH = 1 << 5    /* the whole-motion check (step 9, bk_swing_clearance.h):
                                      somewhere in the motion as the engine commands it
                                      (balancers off) the swing foot touches the standing
                                      foot or leg (info.feet_gap_m < 0: by that depth, m).
                                      Both are planned all the same (docs/engine.md "Safety"
                                      3: refusing them would refuse 126 of the 160 direction x
                                      corner kicks of d873ad0's motions; make check-feet fails
                                      while any region kick has either flag) */
};

enum bk_plan_refusal {
    BK_PLAN_OK = 0,
    BK_PLAN_REFUSE_BEHIND = 1,     /* nearer than the region's back edge and behind the hip
                                      line (x < 0) */
    BK_PLAN_REFUSE_TOO_CLOSE = 2,  /* ball under or against the kicking foot: nearer than the
                                      region's back edge */
    BK_PLAN_REFUSE_TOO_FAR = 3,    /* beyond the region's forward edge */
    BK_PLAN_REFUSE_SIDEWAYS = 4,   /* too far to either side of the kick line */
    BK_PLAN_REFUSE_DIRECTION = 5,  /* the shared HipYawPitch cannot turn the foot that far
                                      (or the motion has no turnable kick; or, for a side
                                      kick, the foot would turn out more than
                                      BK_PLAN_SIDE_MAX_TURN_RAD) */
    BK_PLAN_REFUSE_STANDING_FOOT = 6 /* a side (inside-of-foot) kick whose sweep the standing
                                      foot blocks: the kick would have to move outward by more
                                      than BK_PLAN_SIDE_MAX_SHIFT_M, which eats its run-up */
};

/* Side kicks (the striking face is the foot's inner or outer side, kick_inside.json): the
 * measured limits of the inside-of-foot kick (docs/tuning.md "Inward kicks"). Turned out more
 * than this over the ground, the strike-out swings the foot across the ball (SIL, right foot:
 * 40 deg inward kicked within 1 deg, 30-35 deg sent the ball outward); moved outward more than
 * SHIFT to clear the standing foot (near-sideways inward kicks), the sweep starts at the leg's
 * sideways lean limit with no run-up left (65 deg within 1 deg at 15 mm, 70-90 deg 18-77 deg
 * off at 25-45 mm). */
/* 73.5 deg (16.5 deg inward), not 72.5: kick_long's region ends at 16.5 deg inward (its toe
 * would touch the standing foot beyond), so at 72.5 the directions 16.6-17.5 had no motion.
 * SIL, right foot, no perception noise, balls at and around the region's centre: 17 and
 * 17.5 deg kicked to 20.4-21.1 deg (4 of 4 each, 0.55-0.64 m). */
#define BK_PLAN_SIDE_MAX_TURN_RAD BK_R(1.2829) /* 73.5 deg */
/* 35 mm since the run-on is checked too (bk_kick_planner.c step 4): the inside kick at 42-50
 * deg moves 25-30 mm out to keep its run-on off the standing toe; SIL, right foot, no noise,
 * the centre and 4 offsets: 1.8-2.6 m at 40-45 deg, 1.35-2.4 at 50, within 4 deg (the old
 * 15.1 mm limit came from kick_inside at 65-90 deg, which kick_cross serves now). */
#ifndef BK_PLAN_SIDE_MAX_SHIFT_M
#define BK_PLAN_SIDE_MAX_SHIFT_M BK_R(0.035)
#endif
/* The outside-of-foot kick (kick_side.json) moves ball, wind-up and contact outward together:
 * 40 mm lets it turn toes-in to 15.5 deg (outward 74.5 deg, BK_KICK_SIDE_MIN_DIRECTION_RAD);
 * at 73 deg it needs more and is refused. SIL, right foot, no noise (issue 19, h19w): at 74,
 * 75, 76 and 78 deg balls -20..+0 mm along and -80..+40 mm across the centre kicked within
 * 10.5 deg, 0.1-0.9 m, no fall; at 72 and 73 deg the centre row fell (docs/tuning.md
 * "kick_side down to 74.5 deg"). 30 mm (79 deg) before. */
#ifndef BK_PLAN_OUTSIDE_MAX_SHIFT_M /* a probe build may widen it (docs/tuning.md) */
#define BK_PLAN_OUTSIDE_MAX_SHIFT_M BK_R(0.040)
#endif

typedef struct {
    int refusal;             /* enum bk_plan_refusal */
    bk_real stand_yaw_rad;   /* s: standing sole yaw relative to the torso at contact */
    bk_real foot_yaw_rad;    /* kicking sole yaw over the ground at contact (= direction) */
    bk_vec3 kick_position;   /* the region's centre (where to aim), robot frame, m */
    bk_real centre_shift_m;  /* kick_position lies this far beyond the kick's reference ball
                                b_nom(theta) along u (bk_kick_planner.c step 5b; 0 but for
                                kick_long's measured boxes): the points follow the ball's
                                offset from the reference, m */
    bk_real along_m, side_m; /* the ball's offset from it in the kick frame (u, v), m */
    bk_real back_m;          /* the region's box for this direction, from its centre along
                                -u (back), +u (forward), +v (left), -v (right), m */
    bk_real forward_m, left_m, right_m;
    bk_real swing_fraction;  /* wind-up length used, of the authored one (kick power), 0..1 */
    bk_real contact_reach_m; /* how far the reach limit moved the contact target (0 = not) */
    bk_real swing_clamp_m;   /* largest move of a wind-up target (0 = not) */
    bk_real feet_gap_m;      /* step 9: the feet's smallest gap over the whole motion as the
                                engine commands it (bk_swing_clearance.h; < 0: they touch by
                                that depth), m; 1 when not checked */
    bk_real swing_floor_m;   /* step 9: the commanded swing sole's lowest corner above the
                                standing sole's plane over the one-leg frames (< 0: below),
                                m; 1 when not checked */
} bk_kick_plan_info;

/* rm: robot model (legs, sole outline, joint limits); m: the motion as it will run (already
 * mirrored for the kicking foot); ball: ball centre in the robot frame of the reference pose
 * (m); direction_rad: where the ball should go, 0 = straight ahead (+x), +pi/2 = to the
 * robot's left. Writes up to BK_MAX_DYNAMIC_POINTS points (positions of the kicking foot,
 * yaw of both feet), sets *count, fills *info (may be NULL), returns the bk_plan_flags. */
int bk_kick_plan(const bk_robot_model *rm, const bk_motion *m, bk_vec3 ball, bk_real direction_rad,
                 bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count, bk_kick_plan_info *info);

/* The region alone (what bezkick-motion region prints): for direction_rad and distance_m,
 * info gets the refusal (DIRECTION / STANDING_FOOT: no ball can be kicked so) or the centre
 * (kick_position) and the box (back_m, forward_m, left_m, right_m). Returns 0, BK_PLAN_REFUSED
 * or BK_PLAN_BAD_INPUT (also for a motion without a kick to plan). A ball is accepted by
 * bk_kick_plan_distance with the same direction and distance exactly when it lies in the box. */
int bk_kick_region(const bk_robot_model *rm, const bk_motion *m, bk_real direction_rad,
                   bk_real distance_m, bk_kick_plan_info *info);

/* The same with kick power: distance_m > 0 asks for a ball that rolls that far; the wind-up
 * is shortened to bk_kick_swing_fraction(distance_m) of its length (0 = full power). A
 * negative or non-finite distance is BK_PLAN_BAD_INPUT. */
int bk_kick_plan_distance(const bk_robot_model *rm, const bk_motion *m, bk_vec3 ball,
                          bk_real direction_rad, bk_real distance_m,
                          bk_dynamic_point out[BK_MAX_DYNAMIC_POINTS], int *count,
                          bk_kick_plan_info *info);
/* The distance model: wind-up fraction for a wanted distance, m (1 for 0 = full power). */
bk_real bk_kick_swing_fraction(bk_real distance_m);

/* The planner's motion choice from the target: the long straight kick for directions within
 * BK_KICK_LONG_MAX_DIRECTION_RAD of straight ahead, the turnable kick otherwise (the long
 * kick's 8 cm run-up misses strongly turned balls). Distance does not change the choice
 * (kick power shortens either kick's wind-up). */
enum bk_kick_choice {
    BK_KICK_CHOICE_TURN = 0,
    BK_KICK_CHOICE_LONG = 1,
    BK_KICK_CHOICE_INSIDE = 2,
    BK_KICK_CHOICE_CROSS = 3,
    BK_KICK_CHOICE_SIDE = 4,
    BK_KICK_CHOICE_DIAG = 5,
    BK_KICK_CHOICE_WIDE = 6,
    BK_KICK_CHOICE_OTHER_FOOT = 7 /* this foot has no clean kick there: the other foot's
                                     inward kick serves the direction (bk_kick_choose_motion_foot) */
};
#define BK_KICK_LONG_MAX_DIRECTION_RAD BK_R(0.5236) /* 30 deg */
int bk_kick_choose_motion(bk_real direction_rad, bk_real distance_m);
/* The same knowing the kicking foot (BK_FOOT_LEFT / BK_FOOT_RIGHT): directions inward (across
 * the body, toward the standing foot: + for the right foot, - for the left) beyond
 * BK_KICK_INSIDE_MIN_DIRECTION_RAD take the inside-of-foot kick (kick_inside.json): a toe
 * turned inward beyond 16.5 deg would hit the standing foot (the shared HipYawPitch turns
 * the standing toe toward it), the foot's inner side turned toward the target does not.
 * Inward beyond BK_KICK_CROSS_MIN_DIRECTION_RAD (near sideways) the cross-body pass
 * (kick_cross.json): kick_inside's low sweep would have to pass the standing toe there (the
 * planner refuses it from 52 deg), kick_cross sweeps 4.1 cm up, over the standing foot.
 * Outward and near-straight directions as bk_kick_choose_motion. */
#define BK_KICK_INSIDE_MIN_DIRECTION_RAD BK_R(0.2880) /* 16.5 deg */
/* 50 deg: kick_inside's faster sweep (issue 19: 0.15 s, ending 6.8 cm further inward than
 * it starts) is refused beyond 52 deg (its end pose meets the standing foot); kick_cross rolls
 * the ball 1.4-1.8 m at 55-60 deg over its whole region in SIL, kick_inside 2.0-2.7 m at 30-50
 * deg (docs/tuning.md "Inward kicks after issue 19"). */
#define BK_KICK_CROSS_MIN_DIRECTION_RAD BK_R(0.8727)  /* 50 deg */
/* Outward (away from the standing foot: - for the right foot, + for the left) beyond
 * BK_KICK_SIDE_MIN_DIRECTION_RAD the outside-of-foot side kick (kick_side.json): the toe kick
 * turned that far out meets the ball behind the hip (its region's centre at (-0.10, -0.21) m
 * for 90 deg), the side kick in front of it and inside the approach box ((0.155, -0.146) at
 * 90 deg, (0.193, -0.133) at 75; kick_wide's (0.070, -0.229) at 75 lies outside it). Turned
 * toes-in up to 15.5 deg (outward 74.5 deg) its wind-up beside the standing toe moves outward
 * within BK_PLAN_OUTSIDE_MAX_SHIFT_M; in SIL (no noise) it kicked within 10.5 deg at 74-78
 * deg without a fall and fell at 72-73 with the ball at the centre (docs/tuning.md "kick_side
 * down to 74.5 deg"; 79 deg before, where an older tree fell at 75 with 80 mm allowed). */
#ifndef BK_KICK_SIDE_MIN_DIRECTION_RAD /* a probe build may move it (docs/tuning.md) */
#define BK_KICK_SIDE_MIN_DIRECTION_RAD BK_R(1.3003) /* 74.5 deg */
#endif
/* Outward from BK_KICK_DIAG_MIN_DIRECTION_RAD up to BK_KICK_SIDE_MIN_DIRECTION_RAD (30-74.5
 * deg: - for the right foot, + for the left) the kicking foot gets no motion:
 * BK_KICK_CHOICE_OTHER_FOOT, the other foot's inward kick serves the direction (kick_inside to
 * 50 deg, kick_cross beyond). Why (issue 27 item 2): the toe kicks authored for that band,
 * kick_diag (30-64 deg) and kick_wide (64-74.5), turn the kicking foot about 1 rad toes-out
 * against the standing foot's 17-39 deg, so the heels meet in the lift and the swing passes the
 * standing ankle: the whole-motion check (bk_swing_clearance.h) finds every kick of their
 * regions touching, kick_diag 3.4-5.9 mm (16.3 with the balancers on), kick_wide 18-39 mm, and
 * nao_sim's foot boxes collide in every SIL kick of both (2.6-2.9 mm); some 30 variants of both
 * files and of kick_side further in did not clear them without falls (docs/tuning.md "kick_diag:
 * the feet with the balancers off and on", "Issue 27 item 2 at 64-90 deg outward"). The other
 * foot's kicks there are clear of the standing foot and their boxes are larger from 55 deg on
 * (kick_cross 44.6-65.4 cm^2 at 55-74 deg against kick_diag's 28 and kick_wide's 3.8-7.9;
 * kick_inside 27-37 at 30-45 against kick_diag's 42): docs/engine.md "Which motion". The two
 * files stay loadable by name (the planner flags their kicks BK_PLAN_FEET_TOUCH). */
#define BK_KICK_DIAG_MIN_DIRECTION_RAD BK_R(0.5236) /* 30 deg */
/* The band's files, requested by name: kick_diag up to 64 deg, kick_wide beyond. */
#define BK_KICK_DIAG_MAX_DIRECTION_RAD BK_R(1.1171) /* 64 deg (64.005) */
int bk_kick_choose_motion_foot(bk_real direction_rad, bk_real distance_m, int kicking_foot);
/* The motion file name of a choice ("kick_long", "kick_forward", "kick_inside", "kick_cross",
 * "kick_side", "kick_diag", "kick_wide"); NULL for BK_KICK_CHOICE_OTHER_FOOT (no motion). */
const char *bk_kick_choice_name(int choice);

/* Human-readable reason for a refusal ("ball behind the robot", ...); "ok" for BK_PLAN_OK. */
const char *bk_kick_plan_refusal_text(int refusal);

#endif /* BK_KICK_PLANNER_H */
