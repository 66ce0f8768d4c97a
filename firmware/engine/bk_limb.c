/* bk_limb.c - names of limbs and stand cases. */
#include "bk_limb.h"

#include <string.h>

static const char *const limb_names[BK_NUM_LIMBS] = {
    "left_foot_pos", "right_foot_pos", "left_foot_rot",
    "right_foot_rot", "left_hand_pos", "right_hand_pos"};
static const char *const stand_names[3] = {"both", "left", "right"};

const char *bk_limb_name(int limb)
{
    return (limb >= 0 && limb < BK_NUM_LIMBS) ? limb_names[limb] : NULL;
}

const char *bk_stand_case_name(int stand)
{
    return (stand >= 0 && stand < 3) ? stand_names[stand] : NULL;
}

int bk_limb_from_name(const char *name)
{
    int i;
    for (i = 0; name != NULL && i < BK_NUM_LIMBS; ++i)
        if (strcmp(name, limb_names[i]) == 0)
            return i;
    return -1;
}

int bk_stand_case_from_name(const char *name)
{
    int i;
    for (i = 0; name != NULL && i < 3; ++i)
        if (strcmp(name, stand_names[i]) == 0)
            return i;
    return -1;
}
