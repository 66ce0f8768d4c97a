/* bk_fall_detect.c - fall detection from the torso angles (bk_fall_detect.h). */
#include "bk_fall_detect.h"

#include <stddef.h>

void bk_fall_detect_init(bk_fall_detect *f)
{
    if (f == NULL)
        return;
    f->state = BK_FALL_UP;
    f->over_frames = f->down_frames = f->up_frames = 0;
    f->tilt_rad = BK_R(0.0);
    f->falls = 0;
}

/* cos(tilt) = cos(roll) cos(pitch): the torso z axis against the vertical. */
static bk_real tilt_of(bk_real roll, bk_real pitch)
{
    return bk_acos(bk_mul(bk_cos(roll), bk_cos(pitch)));
}

int bk_fall_detect_update(bk_fall_detect *f, int imu_ok, bk_real torso_roll_rad,
                          bk_real torso_pitch_rad)
{
    bk_real tilt;
    if (f == NULL)
        return BK_FALL_UP;
    if (!imu_ok || !bk_is_sane(torso_roll_rad) || !bk_is_sane(torso_pitch_rad)) {
        f->over_frames = f->down_frames = f->up_frames = 0;
        return f->state;
    }
    tilt = tilt_of(torso_roll_rad, torso_pitch_rad);
    f->tilt_rad = tilt;
    f->over_frames = tilt >= BK_FALL_FALLING_TILT_RAD ? f->over_frames + 1 : 0;
    f->down_frames = tilt >= BK_FALL_DOWN_TILT_RAD ? f->down_frames + 1 : 0;
    f->up_frames = tilt <= BK_FALL_UP_TILT_RAD ? f->up_frames + 1 : 0;
    if (f->over_frames > BK_FALL_CONFIRM_FRAMES)
        f->over_frames = BK_FALL_CONFIRM_FRAMES; /* saturate: no overflow on a lying robot */
    if (f->down_frames > BK_FALL_CONFIRM_FRAMES)
        f->down_frames = BK_FALL_CONFIRM_FRAMES;
    if (f->up_frames > BK_FALL_UP_FRAMES)
        f->up_frames = BK_FALL_UP_FRAMES;
    switch (f->state) {
    case BK_FALL_UP:
        if (f->down_frames >= BK_FALL_CONFIRM_FRAMES || f->over_frames >= BK_FALL_CONFIRM_FRAMES) {
            f->state = f->down_frames >= BK_FALL_CONFIRM_FRAMES ? BK_FALL_DOWN : BK_FALL_FALLING;
            f->falls++;
            f->up_frames = 0;
        }
        break;
    case BK_FALL_FALLING:
        if (f->down_frames >= BK_FALL_CONFIRM_FRAMES)
            f->state = BK_FALL_DOWN;
        else if (f->up_frames >= BK_FALL_UP_FRAMES)
            f->state = BK_FALL_UP;
        break;
    default:
        if (f->up_frames >= BK_FALL_UP_FRAMES)
            f->state = BK_FALL_UP;
        break;
    }
    return f->state;
}

bk_real bk_fall_stiffness(int state)
{
    return state == BK_FALL_DOWN ? BK_FALL_STIFFNESS_DOWN
           : state == BK_FALL_FALLING ? BK_FALL_STIFFNESS_FALLING : BK_R(1.0);
}
