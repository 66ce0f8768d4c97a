/* bk_test_feet.h - one kick in the engine, the feet measured every frame (test code): the
 * engine with servos that lag (bk_test_servo), balancers on or off, the ball at a point of the
 * direction's region; each frame the soles from forward kinematics of the COMMANDED joints,
 * measured by the check's own definition (bk_swing_clearance_pose); beside it the planner-side
 * whole-motion check (bk_swing_clearance_check) of the same kick from the same start pose.
 * Used by make report-feet (bench/feet_clearance.c), test_swing_clearance, test_swing_step_floor
 * and test_swing_clear. */
#ifndef BK_TEST_FEET_H
#define BK_TEST_FEET_H

#include "bk_swing_clearance.h"
#include "bk_test_kicks.h"

typedef struct {
    double touch;          /* -gap: the feet's depth into each other at the worst frame, m
                              (< 0: the smallest gap) */
    double overlap;        /* -(outline gap) at that frame (> 0: the outlines overlap), m */
    double overlap_height; /* the swing sole's lowest corner then, m */
    double floor_depth;    /* the swing sole's depth below the standing sole's plane over the
                              one-leg frames, m (< 0: its smallest height) */
    int overlap_phase, floor_phase;
    int refusal;           /* 0 ran; else the planner's refusal (enum bk_plan_refusal) */
    bk_swing_clearance pred; /* the planner-side check of the same run */
} bk_test_feet_result;

/* Runs motion m (as authored; the engine mirrors it) for foot at direction th_rad, the ball
 * at (da, db) of the region's box (-1 back / right edge .. +1 forward / left edge, 0 the
 * centre), balancing on or off. A refused kick: res->refusal set, nothing measured. */
void bk_test_feet_run(const bk_motion *m, int foot, double th_rad, double da, double db,
                      int balance, bk_test_feet_result *res);

/* The region kicks the feet are measured over (make report-feet, test_swing_step_floor,
 * test_swing_clear): both feet, 16 directions -90..+90 deg (right foot; the left mirrored), the
 * region's centre and its four corners, balancers off and on. */
#define BK_TEST_FEET_REGION_KICKS (2 * 16 * 5 * 2)

typedef struct {
    int foot, family, balance; /* family: the planner's choice (bk_test_kicks_choice; -1 none:
                                  the other foot kicks that direction, skip it) */
    double th_rad, da, db;     /* direction; the ball's place in the box as bk_test_feet_run's */
} bk_test_feet_kick;

/* The i-th region kick, 0 .. BK_TEST_FEET_REGION_KICKS - 1 (foot, then direction, corner,
 * balancers). */
void bk_test_feet_region_kick(int i, bk_test_feet_kick *k);

/* Runs region kick k with its family's motion of ks (bk_test_feet_run). */
void bk_test_feet_run_kick(const bk_test_kicks *ks, const bk_test_feet_kick *k, bk_test_feet_result *res);

#endif
