/* bk_test_kicks.c - see bk_test_kicks.h. */
#include "bk_test_kicks.h"

#include <stdio.h>
#include <string.h>

#include "bk_kick_planner.h"
#include "bk_motion_loader.h"

const char *const bk_test_kick_names[BK_TEST_KICKS] = {"kick_forward", "kick_long", "kick_inside",
                                                        "kick_cross", "kick_side", "kick_diag",
                                                        "kick_wide"};

int bk_test_kicks_load(bk_test_kicks *k, char *err, size_t err_size)
{
    char path[128];
    int i;
    for (i = 0; i < BK_TEST_KICKS; ++i) {
        bk_motion m;
        int f;
        snprintf(path, sizeof path, "motions/%s.json", bk_test_kick_names[i]);
        if (bk_motion_load_file(path, &m, err, err_size) != 0)
            return -1;
        k->authored_foot[i] = m.kicking_foot;
        for (f = 0; f < 2; ++f) {
            k->m[i][f] = m;
            if (m.kicking_foot != f)
                bk_motion_mirror(&k->m[i][f], &m);
        }
    }
    return 0;
}

int bk_test_kicks_index(const char *name)
{
    int i;
    if (name == NULL)
        return -1;
    for (i = 0; i < BK_TEST_KICKS; ++i)
        if (strcmp(name, bk_test_kick_names[i]) == 0)
            return i;
    return -1;
}

int bk_test_kicks_choice(int foot, double direction_rad)
{
    /* NULL (BK_KICK_CHOICE_OTHER_FOOT: the other foot kicks this direction) is -1 too */
    return bk_test_kicks_index(bk_kick_choice_name(bk_kick_choose_motion_foot((bk_real)direction_rad, 0.0f, foot)));
}
