/* bk_rt_request.c - see bk_rt_request.h. Every check names the field it refuses, so the
 * sender reads in status.last_error what to fix. */
#include "bk_rt_request.h"

#include <stdio.h>
#include <string.h>

#include "bezkick_engine_status_t.h"

#define RT_PI 3.14159265358979f

static int in_range(float v, float lim) { return v >= -lim && v <= lim; }

static int name_ok(const int8_t raw[32], char name[BK_NAME_LEN])
{
    int i;
    for (i = 0; i < 32; ++i) {
        char c = (char)raw[i];
        if (c == '\0')
            break;
        if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
              c == '_' || c == '-'))
            return 0;
        name[i] = c;
    }
    if (i == 0 || i >= 32 || i >= BK_NAME_LEN)
        return 0;
    name[i] = '\0';
    return 1;
}

int bk_rt_request_convert(const bezkick_kick_request_t *in, const bk_motion_set *set,
                          bk_kick_request *out, char *err, size_t errlen)
{
    const int INVALID = BEZKICK_ENGINE_STATUS_T_REQUEST_INVALID;
    char name[BK_NAME_LEN];
    const bk_motion_file *mf;
    bk_kick_request r;
    int i, k;

    if (!name_ok(in->motion, name)) {
        snprintf(err, errlen, "request %lld: motion: empty, unterminated or not [A-Za-z0-9_-]",
                 (long long)in->request_id);
        return INVALID;
    }
    if (in->kicking_foot != 0 && in->kicking_foot != 1) {
        snprintf(err, errlen, "request %lld: kicking_foot %d: must be 0 (left), 1 (right) or 2 (either)",
                 (long long)in->request_id, in->kicking_foot);
        return INVALID;
    }
    if ((in->use_ball != 0 && in->use_ball != 1) || (in->com_balance != 0 && in->com_balance != 1) ||
        (in->gyro_balance != 0 && in->gyro_balance != 1)) {
        snprintf(err, errlen, "request %lld: use_ball/com_balance/gyro_balance: must be 0 or 1",
                 (long long)in->request_id);
        return INVALID;
    }
    if (!in_range(in->ball_position[0], BK_RT_BALL_MAX_XY_M) ||
        !in_range(in->ball_position[1], BK_RT_BALL_MAX_XY_M) ||
        !in_range(in->ball_position[2], BK_RT_BALL_MAX_Z_M)) {
        snprintf(err, errlen, "request %lld: ball_position (%.3f, %.3f, %.3f) m: outside |x|,|y| <= 1, |z| <= 0.5",
                 (long long)in->request_id, (double)in->ball_position[0],
                 (double)in->ball_position[1], (double)in->ball_position[2]);
        return INVALID;
    }
    if (!in_range(in->target_direction, RT_PI)) {
        snprintf(err, errlen, "request %lld: target_direction %.3f rad: outside [-pi, pi]",
                 (long long)in->request_id, (double)in->target_direction);
        return INVALID;
    }
    if (!(in->target_distance >= 0.0f && in->target_distance <= 20.0f)) {
        snprintf(err, errlen, "request %lld: target_distance %.3f m: outside [0, 20] (0 = full power)",
                 (long long)in->request_id, (double)in->target_distance);
        return INVALID;
    }
    if (in->num_points < 0 || in->num_points > BK_MAX_DYNAMIC_POINTS) {
        snprintf(err, errlen, "request %lld: num_points %d: must be 0..%d",
                 (long long)in->request_id, in->num_points, BK_MAX_DYNAMIC_POINTS);
        return INVALID;
    }
    if (strcmp(name, BK_RT_AUTO_MOTION) == 0) {
        /* The planner chooses the motion from the target (docs/engine.md "Which motion"). */
        /* bk_real_from_float: in the Q16.16 build (bezkickd-fixed) a float is no bk_real */
        const int choice = bk_kick_choose_motion_foot(bk_real_from_float(in->target_direction),
                                                      bk_real_from_float(in->target_distance),
                                                      in->kicking_foot);
        if (choice == BK_KICK_CHOICE_OTHER_FOOT) {
            const int other = in->kicking_foot == BK_FOOT_RIGHT ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
            snprintf(err, errlen,
                     "request %lld: target_direction %.1f deg: the %s foot kicks it (%s); the %s "
                     "foot's outward toe kicks beyond 30 deg touch the standing foot",
                     (long long)in->request_id, (double)in->target_direction * 57.29577951308232,
                     other == BK_FOOT_LEFT ? "left" : "right",
                     bk_kick_choice_name(bk_kick_choose_motion_foot(bk_real_from_float(in->target_direction),
                                                                    bk_real_from_float(in->target_distance), other)),
                     in->kicking_foot == BK_FOOT_RIGHT ? "right" : "left");
            return BEZKICK_ENGINE_STATUS_T_REQUEST_OUT_OF_REGION;
        }
        snprintf(name, sizeof name, "%s", bk_kick_choice_name(choice));
    }
    mf = bk_motion_set_find(set, name);
    if (!mf) {
        snprintf(err, errlen, "request %lld: unknown motion '%s'", (long long)in->request_id, name);
        return BEZKICK_ENGINE_STATUS_T_REQUEST_UNKNOWN_MOTION;
    }
    memset(&r, 0, sizeof r);
    r.motion = &mf->motion;
    r.kicking_foot = in->kicking_foot;
    r.use_ball = in->use_ball;
    r.ball = bk_v3(bk_real_from_float(in->ball_position[0]), bk_real_from_float(in->ball_position[1]),
                   bk_real_from_float(in->ball_position[2]));
    r.direction_rad = bk_real_from_float(in->target_direction);
    r.distance_m = bk_real_from_float(in->target_distance);
    r.com_balance = in->com_balance;
    r.gyro_balance = in->gyro_balance;
    r.num_points = in->num_points;
    for (i = 0; i < in->num_points; ++i) {
        int limb = in->point_limb[i];
        int rot = limb == BK_LIMB_LEFT_FOOT_ROT || limb == BK_LIMB_RIGHT_FOOT_ROT;
        if (in->point_phase[i] < 0 || in->point_phase[i] >= mf->motion.num_phases) {
            snprintf(err, errlen, "request %lld: point_phase[%d] %d: motion '%s' has phases 0..%d",
                     (long long)in->request_id, i, in->point_phase[i], name,
                     mf->motion.num_phases - 1);
            return INVALID;
        }
        if (limb < 0 || limb >= BK_NUM_LIMBS) {
            snprintf(err, errlen, "request %lld: point_limb[%d] %d: must be 0..%d",
                     (long long)in->request_id, i, limb, BK_NUM_LIMBS - 1);
            return INVALID;
        }
        for (k = 0; k < 3; ++k)
            if (!in_range(in->point_target[i][k], rot ? RT_PI : BK_RT_POINT_MAX_M)) {
                snprintf(err, errlen, "request %lld: point_target[%d][%d] %.3f: outside +-%s",
                         (long long)in->request_id, i, k, (double)in->point_target[i][k],
                         rot ? "pi rad" : "1 m");
                return INVALID;
            }
        if (!in_range(in->point_direction[i], RT_PI)) {
            snprintf(err, errlen, "request %lld: point_direction[%d] %.3f: outside [-pi, pi]",
                     (long long)in->request_id, i, (double)in->point_direction[i]);
            return INVALID;
        }
        r.points[i].phase = in->point_phase[i];
        r.points[i].limb = limb;
        r.points[i].target = bk_v3(bk_real_from_float(in->point_target[i][0]),
                                   bk_real_from_float(in->point_target[i][1]),
                                   bk_real_from_float(in->point_target[i][2]));
        r.points[i].direction_rad = bk_real_from_float(in->point_direction[i]);
    }
    *out = r;
    return 0;
}
