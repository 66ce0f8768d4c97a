/* bk_rt_foot.c - see bk_rt_foot.h. */
#include "bk_rt_foot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bk_kick_planner.h"
#include "bk_rt_request.h"

#define RT_RAD_TO_DEG 57.29577951308232
#define RT_BOX_EPS_M 5e-5 /* the planner's box tolerance (BK_PLAN_REGION_EPS_M) */

/* The ball's margin inside foot's region for the request (m, < 0 outside), or -1e9 with the
 * reason in why when the foot has no region there. */
static double foot_margin(const bk_robot_model *rm, const bk_motion_set *set,
                          const bezkick_kick_request_t *in, const char *name, int foot,
                          char *why, size_t whylen)
{
    const double th = (double)in->target_direction;
    const char *motion = name;
    const bk_motion_file *mf;
    bk_motion m;
    bk_kick_plan_info r;
    double dx, dy, a, b, margin;
    if (strcmp(name, BK_RT_AUTO_MOTION) == 0) {
        const int other = foot == BK_FOOT_LEFT ? BK_FOOT_RIGHT : BK_FOOT_LEFT;
        motion = bk_kick_choice_name(bk_kick_choose_motion_foot(bk_real_from_float(in->target_direction),
                                                                bk_real_from_float(in->target_distance), foot));
        if (motion == NULL) {
            snprintf(why, whylen, "the %s foot kicks %.1f deg",
                     other == BK_FOOT_LEFT ? "left" : "right", th * RT_RAD_TO_DEG);
            return -1e9;
        }
    }
    mf = bk_motion_set_find(set, motion);
    if (mf == NULL) {
        snprintf(why, whylen, "no motion '%s'", motion);
        return -1e9;
    }
    m = mf->motion;
    if (m.kicking_foot != foot)
        bk_motion_mirror(&m, &m);
    if (bk_kick_region(rm, &m, bk_real_from_float(in->target_direction),
                       bk_real_from_float(in->target_distance), &r) != 0) {
        snprintf(why, whylen, "%s: %s", motion, bk_kick_plan_refusal_text(r.refusal));
        return -1e9;
    }
    dx = (double)in->ball_position[0] - (double)bk_real_to_float(r.kick_position.x);
    dy = (double)in->ball_position[1] - (double)bk_real_to_float(r.kick_position.y);
    a = dx * cos(th) + dy * sin(th);  /* along the kick line */
    b = -dx * sin(th) + dy * cos(th); /* across it, + left */
    margin = fmin(fmin(a + (double)bk_real_to_float(r.back_m), (double)bk_real_to_float(r.forward_m) - a),
                  fmin(b + (double)bk_real_to_float(r.right_m), (double)bk_real_to_float(r.left_m) - b));
    snprintf(why, whylen, "%s: the ball %.0f mm %s its box", motion, 1000.0 * fabs(margin),
             margin >= 0.0 ? "inside" : "beyond");
    return margin;
}

int bk_rt_choose_foot(const bk_robot_model *rm, const bk_motion_set *set,
                      const bezkick_kick_request_t *in, char *err, size_t errlen)
{
    char name[33], why_r[128], why_l[128];
    double mr, ml;
    memcpy(name, in->motion, 32);
    name[32] = '\0';
    if (!in->use_ball || rm == NULL || set == NULL)
        return BK_FOOT_RIGHT; /* no ball to choose by: the request's own check says the rest */
    if (bk_motion_set_find(set, name) == NULL && strcmp(name, BK_RT_AUTO_MOTION) != 0)
        return BK_FOOT_RIGHT; /* unknown motion: refused by the request's own check */
    mr = foot_margin(rm, set, in, name, BK_FOOT_RIGHT, why_r, sizeof why_r);
    ml = foot_margin(rm, set, in, name, BK_FOOT_LEFT, why_l, sizeof why_l);
    if (mr >= -RT_BOX_EPS_M || ml >= -RT_BOX_EPS_M)
        return ml > mr ? BK_FOOT_LEFT : BK_FOOT_RIGHT;
    snprintf(err, errlen,
             "request %lld: kicking_foot either: ball (%.3f, %.3f) in neither foot's region for "
             "%.1f deg (right foot: %s; left foot: %s)",
             (long long)in->request_id, (double)in->ball_position[0], (double)in->ball_position[1],
             (double)in->target_direction * RT_RAD_TO_DEG, why_r, why_l);
    return -1;
}
