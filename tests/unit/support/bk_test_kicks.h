/* bk_test_kicks.h - the kick family files of motions/ for the planner tests and the feet
 * report: loaded once, as authored and mirrored, and the one the planner picks (test code). */
#ifndef BK_TEST_KICKS_H
#define BK_TEST_KICKS_H

#include <stddef.h>

#include "bk_motion.h"

#define BK_TEST_KICKS 7

/* The files the planner chooses between (bk_kick_choice_name), in this order. */
extern const char *const bk_test_kick_names[BK_TEST_KICKS];

typedef struct {
    bk_motion m[BK_TEST_KICKS][2]; /* [motion][foot]: m[i][f] kicks with foot f */
    int authored_foot[BK_TEST_KICKS]; /* the file's own kicking foot */
} bk_test_kicks;

/* Load motions/NAME.json for every name (run from the project's root); 0, or -1 with the
 * loader's message in err. */
int bk_test_kicks_load(bk_test_kicks *k, char *err, size_t err_size);

/* Index of the motion file name in bk_test_kick_names, -1 if it is none of them. */
int bk_test_kicks_index(const char *name);

/* Index of the motion the planner picks for foot and direction_rad, -1 if it names none. */
int bk_test_kicks_choice(int foot, double direction_rad);

#endif
